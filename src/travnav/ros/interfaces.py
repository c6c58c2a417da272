"""Build the ROS 2 interface packages the PyPI ros-* wheels lack: tf2_msgs, vision_msgs and
map_msgs (its OccupancyGridUpdate only).

The ``ros-*`` wheels install a complete ament prefix into the Python environment
(``sys.prefix``: ``share/`` with the cmake configs and the ament index, ``lib/`` with the
libraries, which the wheels' bootstrapper puts on ``LD_LIBRARY_PATH``), so plain cmake with
``ament_cmake`` + ``rosidl_generate_interfaces`` builds the missing packages from their
upstream .msg definitions and installs them beside the wheels' own. The generated types carry
the same RIHS01 type hashes as upstream Jazzy (``tests/test_ros_interfaces.py`` checks them
against rosbags' store), so they interoperate with a robot's real packages.

Pitfalls the build works around (found when this was first tried):

* the wheels' ``export_*__rosidl_generator_pyExport.cmake`` files hard-code the wheel
  builder's ``/opt/python/cp311-cp311/...`` Python and numpy include directories; the
  generated CMakeLists rewrites those paths on every imported target to this interpreter's
  include directory and numpy's (nothing in the environment is edited);
* ``AMENT_PREFIX_PATH`` must name the prefix while configuring;
* the package.xml needs ``<member_of_group>rosidl_interface_packages</member_of_group>``.

The build is cached: a stamp file in the install prefix records a hash of the definitions,
the interpreter and the rosidl version, and :func:`build_interfaces` is a no-op while it
matches and the packages import. On a robot with a system ROS 2 install the system's packages
are found first and nothing is built.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
import sysconfig
from collections.abc import Callable
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

from travnav.errors import TravnavError
from travnav.io.typestore import VISION_MSGS

#: tf2_msgs's message (upstream ros2/geometry2, Jazzy): only TFMessage is used on /tf.
TF2_MSGS: dict[str, str] = {
    "tf2_msgs/msg/TFMessage": "geometry_msgs/TransformStamped[] transforms\n",
}

#: map_msgs's incremental map update (upstream ros-planning/navigation_msgs, ROS 2), what
#: nav2's StaticLayer reads with ``subscribe_to_updates: true``.
MAP_MSGS: dict[str, str] = {
    "map_msgs/msg/OccupancyGridUpdate": (
        "std_msgs/Header header\nint32 x\nint32 y\nuint32 width\nuint32 height\nint8[] data\n"),
}

#: package -> (definitions, dependencies)
PACKAGES: dict[str, tuple[dict[str, str], tuple[str, ...]]] = {
    "tf2_msgs": (TF2_MSGS, ("geometry_msgs",)),
    "vision_msgs": (VISION_MSGS, ("std_msgs", "geometry_msgs")),
    "map_msgs": (MAP_MSGS, ("std_msgs",)),
}


def register_types() -> None:
    """Add the definitions rosbags' Jazzy store lacks (map_msgs) to the shared typestore, so
    the node serialises them as it does every other message (idempotent)."""
    from rosbags.typesys import get_types_from_msg

    from travnav.io.typestore import typestore

    store = typestore()
    missing = {k: v for k, v in MAP_MSGS.items() if k not in store.types}
    if missing:
        types = {}
        for name, text in missing.items():
            types.update(get_types_from_msg(text, name))
        store.register(types)

_STAMP = "travnav_ros_interfaces.json"


class InterfaceBuildError(TravnavError, RuntimeError):
    """The local build of the interface packages failed; the text names the step and the log."""


@dataclass(frozen=True)
class BuildResult:
    """What :func:`build_interfaces` did: ``built`` False when the cache was valid."""

    prefix: Path
    packages: tuple[str, ...]
    built: bool
    seconds: float
    log: Path | None = None


def _rosidl_version() -> str:
    for dist in ("ros-rosidl-generator-py", "ros-rclpy"):
        try:
            return f"{dist}={metadata.version(dist)}"
        except metadata.PackageNotFoundError:
            continue
    return "unknown"


def definitions_hash() -> str:
    """Hash of everything the build depends on (definitions, interpreter, rosidl)."""
    h = hashlib.sha256()
    h.update(json.dumps({k: v[0] for k, v in PACKAGES.items()}, sort_keys=True).encode())
    h.update(sys.version.encode())
    h.update(_rosidl_version().encode())
    return h.hexdigest()[:16]


def default_prefix() -> Path:
    """The ament prefix the wheels installed into (the running interpreter's environment)."""
    return Path(sys.prefix)


def default_build_dir() -> Path:
    """Where the cmake build trees are kept (``$XDG_CACHE_HOME/travnav/ros-interfaces``)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "travnav" / "ros-interfaces"


def _package_xml(name: str, deps: tuple[str, ...]) -> str:
    dep_lines = "".join(f"  <depend>{d}</depend>\n" for d in deps)
    return f"""<?xml version="1.0"?>
<package format="3">
  <name>{name}</name>
  <version>0.0.0</version>
  <description>{name} built locally by travnav from the upstream definitions</description>
  <maintainer email="travnav@example.com">travnav</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
{dep_lines}  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export><build_type>ament_cmake</build_type></export>
</package>
"""


def _cmakelists(name: str, files: list[str], deps: tuple[str, ...], py_include: str,
                np_include: str) -> str:
    finds = "".join(f"find_package({d} REQUIRED)\n" for d in deps)
    msgs = " ".join(f'"{f}"' for f in files)
    return f"""cmake_minimum_required(VERSION 3.20)
project({name})
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
{finds}rosidl_generate_interfaces(${{PROJECT_NAME}} {msgs} DEPENDENCIES {' '.join(deps)})
ament_export_dependencies(rosidl_default_runtime)
ament_package()
# The wheels' exported Python targets name the wheel builder's include directories
# (/opt/python/cp311-cp311/...): point every imported target at this interpreter's.
get_property(_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
foreach(_t IN LISTS _imported)
  get_target_property(_inc ${{_t}} INTERFACE_INCLUDE_DIRECTORIES)
  if(_inc AND "${{_inc}}" MATCHES "/opt/python/")
    set(_new "")
    foreach(_d IN LISTS _inc)
      if(_d MATCHES "/opt/python/.*numpy")
        list(APPEND _new "{np_include}")
      elseif(_d MATCHES "/opt/python/")
        list(APPEND _new "{py_include}")
      else()
        list(APPEND _new "${{_d}}")
      endif()
    endforeach()
    set_target_properties(${{_t}} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${{_new}}")
  endif()
endforeach()
"""


def write_sources(root: Path) -> list[Path]:
    """Write the package sources (package.xml, CMakeLists.txt, msg/*.msg) under ``root``."""
    import numpy

    py_include = sysconfig.get_paths()["include"]
    np_include = numpy.get_include()
    out = []
    for name, (defs, deps) in PACKAGES.items():
        pkg = root / name
        (pkg / "msg").mkdir(parents=True, exist_ok=True)
        files = []
        for typename, text in defs.items():
            short = typename.rsplit("/", 1)[-1]
            (pkg / "msg" / f"{short}.msg").write_text(text)
            files.append(f"msg/{short}.msg")
        (pkg / "package.xml").write_text(_package_xml(name, deps))
        (pkg / "CMakeLists.txt").write_text(_cmakelists(name, files, deps, py_include,
                                                        np_include))
        out.append(pkg)
    return out


def _stamp_path(prefix: Path) -> Path:
    return prefix / "share" / _STAMP


def installed(prefix: Path | None = None) -> bool:
    """True when this prefix holds a build of the current definitions (the cache is valid)."""
    path = _stamp_path(prefix or default_prefix())
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return False
    return bool(data.get("hash") == definitions_hash())


def importable() -> dict[str, bool]:
    """Which of the packages import in a fresh interpreter (a build in this process's
    lifetime is not visible to its import caches)."""
    out = {}
    for name in PACKAGES:
        code = f"import {name}.msg"
        res = subprocess.run([sys.executable, "-c", code], capture_output=True, timeout=60,
                             check=False)
        out[name] = res.returncode == 0
    return out


def build_interfaces(prefix: Path | None = None, build_dir: Path | None = None, *,
                     force: bool = False,
                     progress: Callable[[str], None] | None = None) -> BuildResult:
    """Build and install tf2_msgs, vision_msgs and map_msgs into ``prefix`` (default: this
    environment). A no-op while the cache stamp matches, unless ``force``."""
    import time

    t0 = time.perf_counter()
    prefix = prefix or default_prefix()
    build_dir = build_dir or default_build_dir()
    names = tuple(PACKAGES)
    if not force and installed(prefix):
        return BuildResult(prefix, names, False, time.perf_counter() - t0)
    if not (prefix / "share" / "rosidl_default_generators").is_dir():
        raise InterfaceBuildError(
            f"{prefix}: no rosidl_default_generators in this environment; install the ros "
            f"extra first: pip install -e '.[ros]'")
    cmake = shutil.which("cmake")
    if cmake is None:
        raise InterfaceBuildError("cmake is not on PATH (apt-get install cmake g++)")
    build_dir.mkdir(parents=True, exist_ok=True)
    log = build_dir / "build.log"
    env = dict(os.environ)
    env["AMENT_PREFIX_PATH"] = os.pathsep.join(
        [str(prefix), *[p for p in env.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]])
    env["CMAKE_PREFIX_PATH"] = os.pathsep.join(
        [str(prefix), *[p for p in env.get("CMAKE_PREFIX_PATH", "").split(os.pathsep) if p]])
    # The generators are Python scripts run by cmake: they must see this environment.
    bin_dir = str(Path(sys.executable).parent)
    env["PATH"] = os.pathsep.join([bin_dir, env.get("PATH", "")])
    src = build_dir / "src"
    shutil.rmtree(src, ignore_errors=True)
    with log.open("w") as fh:
        for pkg in write_sources(src):
            bdir = build_dir / pkg.name
            shutil.rmtree(bdir, ignore_errors=True)
            steps = [
                [cmake, "-S", str(pkg), "-B", str(bdir), f"-DCMAKE_INSTALL_PREFIX={prefix}",
                 f"-DPython3_EXECUTABLE={sys.executable}", "-DBUILD_TESTING=OFF",
                 "-DCMAKE_BUILD_TYPE=Release"],
                [cmake, "--build", str(bdir), "-j", str(max(1, min(4, os.cpu_count() or 1)))],
                [cmake, "--install", str(bdir)],
            ]
            for step in steps:
                if progress is not None:
                    progress(f"{pkg.name}: {' '.join(step[1:3])}")
                fh.write(f"\n$ {' '.join(step)}\n")
                fh.flush()
                res = subprocess.run(step, stdout=fh, stderr=subprocess.STDOUT, env=env,
                                     check=False, timeout=1200)
                if res.returncode != 0:
                    raise InterfaceBuildError(
                        f"building {pkg.name} failed at `{' '.join(step[:3])}` (exit "
                        f"{res.returncode}); the log is {log}")
    _stamp_path(prefix).write_text(json.dumps({"hash": definitions_hash(),
                                               "packages": list(names)}) + "\n")
    return BuildResult(prefix, names, True, time.perf_counter() - t0, log)
