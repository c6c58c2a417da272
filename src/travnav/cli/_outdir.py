"""Result folders that are never half-written: ``--out`` is checked before any work, results
go to a staging folder beside it, and the finished set replaces the folder in one step.

- :func:`check_out` refuses, before the simulation starts, an ``--out`` that is a file, lies
  inside a file, cannot be written, or is a non-empty folder travnav did not write (its files
  would be deleted when the new set replaces it).
- :class:`OutputFolder` holds an ``O_EXCL`` lock file beside the folder (a second run into the
  same folder is refused; a lock whose process is gone is taken over), stages into
  ``.NAME.tmp-PID-XXXX`` beside it and on :meth:`OutputFolder.commit` swaps the staging folder
  with the old one (``renameat2(RENAME_EXCHANGE)`` on Linux, so a kill at any moment leaves the
  old complete set or the new one at ``--out``; elsewhere two renames with a window of one
  syscall). Old results in a reused folder therefore never sit beside new ones.
- A staging folder left by a killed run is removed by the next run into the same folder.
"""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import errno
import os
import shutil
import stat
import tempfile
from pathlib import Path
from types import TracebackType

from travnav.errors import InputError

#: Written into every result folder; a folder with it may be replaced by a later run.
MARKER = ".travnav-results"
#: What ``demo``/``run`` write (results of travnav versions before the marker look so).
_RESULT_NAMES = ("report.json", "*.png", "static_map.pgm", "static_map.yaml")


def _looks_like_results(folder: Path, depth: int = 0) -> bool:
    """True when ``folder`` holds the marker, or only files travnav's demo/run write (one
    level of per-scenario subfolders for ``--all``)."""
    if (folder / MARKER).exists():
        return True
    for p in folder.iterdir():
        if p.is_dir() and not p.is_symlink():
            if depth > 0 or not _looks_like_results(p, depth + 1):
                return False
        elif not any(p.match(pattern) for pattern in _RESULT_NAMES):
            return False
    return True


def _pid_alive(pid: int) -> bool:
    """Whether ``pid`` runs. A killed process that its parent has not reaped yet (a zombie:
    ``kill -9`` of a run started in the background) answers signal 0 but holds nothing, so
    on Linux its state in /proc counts too."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            state = fh.read().rsplit(b")", 1)[1].split()[0]
        return state not in (b"Z", b"X")
    except (OSError, IndexError):
        return True


def check_folder_path(out: Path, option: str = "--out") -> Path:
    """``out`` made absolute after checking it is, or can be made as, a folder: not a file,
    not inside a file, and when it does not exist yet, its nearest existing folder writable;
    InputError naming ``option`` and the path otherwise. Nothing is created."""
    out = Path(os.path.abspath(out))
    if out.is_symlink():  # the folder it points at, not the link
        out = out.resolve()
    shown = str(out)
    for parent in [out, *out.parents]:
        try:
            st = parent.stat()
        except (FileNotFoundError, NotADirectoryError):
            continue  # a parent further up says which (a file or nothing)
        except (OSError, ValueError) as exc:
            raise InputError(f"{option}: cannot use {shown!r}: {exc}") from None
        if not stat.S_ISDIR(st.st_mode):
            where = "is" if parent == out else f"lies inside {str(parent)!r}, which is"
            raise InputError(f"{option}: {shown!r} {where} a file, not a folder")
        if parent != out and not os.access(parent, os.W_OK | os.X_OK):
            raise InputError(f"{option}: cannot create {shown!r}: {str(parent)!r} is not "
                             "writable")
        break
    return out


def check_file_path(path: Path, option: str) -> Path:
    """``path`` made absolute after checking a file can be written there: not a folder, its
    nearest existing folder a folder (missing ones are made, as ``--out``'s are) and
    writable; InputError naming ``option`` and the path otherwise. Nothing is created."""
    path = Path(os.path.abspath(path))
    shown = str(path)
    if path.is_dir():
        raise InputError(f"{option}: {shown!r} is a folder; name a file")
    for parent in path.parents:
        try:
            st = parent.stat()
        except (FileNotFoundError, NotADirectoryError):
            continue  # made when the file is written
        except (OSError, ValueError) as exc:
            raise InputError(f"{option}: cannot use {shown!r}: {exc}") from None
        if not stat.S_ISDIR(st.st_mode):
            raise InputError(f"{option}: {shown!r} lies inside {str(parent)!r}, which is a "
                             "file, not a folder")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise InputError(f"{option}: cannot write {shown!r}: {str(parent)!r} is not "
                             "writable")
        break
    return path


def write_atomic(path: Path, data: str | bytes, option: str) -> None:
    """Write ``data`` (text as UTF-8) to a temporary file beside ``path`` and rename it into
    place, so a kill or a full disk never leaves a half-written file; InputError naming
    ``option``."""
    tmp: str | None = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".partial", dir=path.parent)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data.encode("utf-8") if isinstance(data, str) else data)
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        raise InputError(f"{option}: cannot write {str(path)!r}: {exc.strerror or exc}") from None
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)


def check_out(out: Path) -> Path:
    """``out`` made absolute after checking it can become a result folder (see
    :func:`check_folder_path`; an existing folder must hold only travnav's results, which
    are replaced); InputError naming ``--out`` and the path otherwise. Nothing is created."""
    out = check_folder_path(out)
    shown = str(out)
    if out.is_dir():
        if out.parent == out:
            raise InputError(f"--out: {shown!r} is a file system root; name a folder in it")
        if not os.access(out.parent, os.W_OK | os.X_OK):
            raise InputError(f"--out: cannot replace {shown!r}: its parent is not writable")
        try:
            ours = _looks_like_results(out)
        except OSError as exc:
            raise InputError(f"--out: cannot list {shown!r}: {exc.strerror or exc}") from None
        if not ours:
            raise InputError(f"--out: {shown!r} holds files travnav did not write; name a new "
                             "or empty folder (the results replace the folder's contents)")
    return out


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap two paths (Linux renameat2 RENAME_EXCHANGE); False if unsupported."""
    name = ctypes.util.find_library("c")
    if name is None:
        return False
    try:
        libc = ctypes.CDLL(name, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    rc = fn(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange)
    if rc == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.EINVAL, errno.ENOSYS, errno.EOPNOTSUPP):
        return False
    raise OSError(err, os.strerror(err), str(a))


class OutputFolder:
    """Context manager: lock, stage, and on :meth:`commit` move the finished set into place;
    on an exception (or without a commit) the staging folder is removed and ``out`` is left
    as it was."""

    def __init__(self, out: Path) -> None:
        self.out = check_out(out)
        self.lock = self.out.parent / f".{self.out.name}.lock"
        self.staging: Path | None = None
        self._locked = False

    def __enter__(self) -> OutputFolder:
        try:
            self.out.parent.mkdir(parents=True, exist_ok=True)
            self._acquire()
            self._remove_stale_staging()
            self.staging = Path(tempfile.mkdtemp(prefix=f".{self.out.name}.tmp-{os.getpid()}-",
                                                 dir=self.out.parent))
            umask = os.umask(0o022)
            os.umask(umask)
            self.staging.chmod(0o777 & ~umask)  # mkdtemp's 0700 would hide results
            (self.staging / MARKER).write_text("results of a travnav run; a later run into "
                                               "this folder replaces it\n")
        except OSError as exc:
            self._cleanup()
            raise InputError(f"--out: cannot write beside {str(self.out)!r}: "
                             f"{exc.strerror or exc}") from None
        return self

    def _acquire(self) -> None:
        for _ in range(2):
            try:
                fd = os.open(self.lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                try:
                    pid = int(self.lock.read_text().strip() or "0")
                except (OSError, ValueError):
                    pid = -1
                if pid == -1 or _pid_alive(pid):
                    raise InputError(f"--out: another travnav run (pid {pid}) is writing "
                                     f"{str(self.out)!r}; wait for it or remove "
                                     f"{str(self.lock)!r} if it is gone") from None
                with contextlib.suppress(FileNotFoundError):
                    self.lock.unlink()  # the process that held it is gone
                continue
            with os.fdopen(fd, "w") as fh:
                fh.write(f"{os.getpid()}\n")
            self._locked = True
            return
        raise InputError(f"--out: cannot lock {str(self.out)!r} ({str(self.lock)!r})")

    def _remove_stale_staging(self) -> None:
        for p in self.out.parent.glob(f".{self.out.name}.tmp-*"):
            parts = p.name[len(f".{self.out.name}.tmp-"):].split("-", 1)
            if parts[0].isdigit() and not _pid_alive(int(parts[0])):
                shutil.rmtree(p, ignore_errors=True)

    def commit(self) -> None:
        """Move the staged set to ``out`` (replacing the old set in one step where possible)."""
        assert self.staging is not None
        try:
            if self.out.exists():
                if not _exchange(self.staging, self.out):
                    old = self.staging.with_name(self.staging.name + "-old")
                    os.rename(self.out, old)
                    os.rename(self.staging, self.out)
                    self.staging = old
                # self.staging now holds the old set
                shutil.rmtree(self.staging, ignore_errors=True)
            else:
                os.rename(self.staging, self.out)
            self.staging = None
        except OSError as exc:
            raise InputError(f"--out: cannot move the results into {str(self.out)!r}: "
                             f"{exc.strerror or exc}") from None

    def _cleanup(self) -> None:
        if self.staging is not None:
            shutil.rmtree(self.staging, ignore_errors=True)
            self.staging = None
        if self._locked:
            with contextlib.suppress(OSError):
                self.lock.unlink()
            self._locked = False

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self._cleanup()
