"""ROS 2 MCAP output that Foxglove Studio, rviz2 and ``ros2 bag play`` open as is.

:class:`McapSink` writes rosbags message objects to one ``.mcap`` file the way rosbag2's own
MCAP storage plugin does, so no ROS install is needed on either side:

* profile ``ros2``; one schema per message type with encoding ``ros2msg`` whose data is the
  complete definition from ``typestore().generate_msgdef(typename, ros_version=2)``: the type's
  own fields first, then every dependency after a line of 80 ``=`` and a ``MSG: pkg/Type`` line
  (the form rosbag2's ``LocalMessageDefinitionSource`` writes; Foxglove, ``mcap_ros2`` and
  rosbags parse it). A ROS 2 header's stamp is ``builtin_interfaces/Time``;
* one channel per topic with message encoding ``cdr`` and the metadata rosbag2 writes:
  ``offered_qos_profiles`` (YAML) and ``topic_type_hash`` (RIHS01);
* CDR payloads from ``typestore().serialize_cdr``, in chunks compressed with zstd (default)
  or lz4, both of which the ``mcap`` package depends on, or uncompressed.

The QoS YAML uses rosbag2's integer enum form (metadata version 8, as Humble writes it): Humble
only parses that form, Jazzy and later detect either, and rosbag2 reads a bare ``.mcap`` that
carries no ``rosbag2`` metadata record as version 8. A latched topic (``latched=True``, e.g.
``/tf_static`` or ``/map``) offers transient-local durability, so a player re-offers it latched
and late subscribers still get the last message; every other topic offers volatile.

Output is atomic: messages go to a hidden partial file next to the target
(``.<name>.partial-<pid>-<token>``) that a clean :meth:`McapSink.close` renames over the target;
an exception inside the ``with`` block or :meth:`McapSink.abort` deletes it and leaves any
earlier file at the target untouched.
"""

from __future__ import annotations

import contextlib
import numbers
import os
import secrets
import weakref
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import IO, TYPE_CHECKING, Literal

from mcap.writer import CompressionType, Writer

from travnav.errors import InputError, MessageError, TravnavError
from travnav.io.typestore import typestore

if TYPE_CHECKING:
    from types import TracebackType
    from typing import Self

__all__ = ["COMPRESSIONS", "Compression", "McapSink", "qos_profiles_yaml"]

#: The ``compression`` argument of :class:`McapSink`.
Compression = Literal["zstd", "lz4", "none"]

#: Accepted ``compression`` arguments and the mcap chunk compression each selects.
COMPRESSIONS: dict[str, CompressionType] = {
    "zstd": CompressionType.ZSTD,
    "lz4": CompressionType.LZ4,
    "none": CompressionType.NONE,
}

#: Largest log time we write: rosbag2 keeps timestamps in a signed 64-bit integer.
MAX_STAMP_NS = 2**63 - 1

#: rmw's RMW_DURATION_INFINITE as (sec, nsec), what rosbag2 records for "no deadline" etc.
_INFINITE = (9223372036, 854775807)

# rmw enum values as rosbag2 serialises them in metadata version 8 (integer form).
_KEEP_LAST = 1
_RELIABLE = 1
_TRANSIENT_LOCAL = 1
_VOLATILE = 2
_AUTOMATIC = 1


def _library() -> str:
    """The MCAP header's library string: travnav plus the mcap writer underneath."""
    try:
        own = version("travnav")
    except PackageNotFoundError:  # pragma: no cover - running from a bare source tree
        own = "0+unknown"
    return f"travnav/{own}; mcap-python/{version('mcap')}"


def qos_profiles_yaml(*, latched: bool) -> str:
    """The ``offered_qos_profiles`` channel metadata for one publisher, in rosbag2's YAML form.

    Reliable, keep-last, automatic liveliness, infinite deadline/lifespan/lease; durability
    transient-local (depth 1) when ``latched`` and volatile (depth 10) otherwise.
    """
    durability = _TRANSIENT_LOCAL if latched else _VOLATILE
    depth = 1 if latched else 10
    sec, nsec = _INFINITE
    duration = f"\n    sec: {sec}\n    nsec: {nsec}"
    return (
        f"- history: {_KEEP_LAST}\n"
        f"  depth: {depth}\n"
        f"  reliability: {_RELIABLE}\n"
        f"  durability: {durability}\n"
        f"  deadline:{duration}\n"
        f"  lifespan:{duration}\n"
        f"  liveliness: {_AUTOMATIC}\n"
        f"  liveliness_lease_duration:{duration}\n"
        "  avoid_ros_namespace_conventions: false"
    )


def _discard(fh: IO[bytes], tmp: Path) -> None:
    """Close ``fh`` and delete ``tmp``; never raises (used by abort and the GC finaliser)."""
    with contextlib.suppress(Exception):
        fh.close()
    with contextlib.suppress(FileNotFoundError):
        tmp.unlink()


@dataclass(slots=True)
class _Channel:
    """One registered topic: its mcap channel id, type, latched flag and messages written."""

    id: int
    typename: str
    latched: bool
    count: int = 0


class McapSink:
    """Write ROS 2 messages to an MCAP file atomically; use as a context manager.

    ``McapSink(path, compression="zstd"|"lz4"|"none")`` creates the partial file at once;
    :meth:`write` registers a topic's schema and channel on its first message. Messages may
    arrive slightly out of time order (MCAP indexes them; readers sort by log time).
    """

    def __init__(self, path: str | os.PathLike[str], *,
                 compression: Compression = "zstd",
                 chunk_size: int = 1 << 20) -> None:
        self.path = Path(path)
        if compression not in COMPRESSIONS:
            raise InputError(f"McapSink: compression must be one of {sorted(COMPRESSIONS)}, "
                             f"got {compression!r}")
        if self.path.is_dir():
            raise InputError(f"McapSink: {self.path} is a directory, expected a file path")
        if not self.path.parent.is_dir():
            raise InputError(f"McapSink: output directory {self.path.parent} does not exist")
        self.compression = compression
        token = secrets.token_hex(4)
        self._tmp = self.path.with_name(f".{self.path.name}.partial-{os.getpid()}-{token}")
        self._fh: IO[bytes] = self._tmp.open("xb")
        self._finalizer = weakref.finalize(self, _discard, self._fh, self._tmp)
        try:
            self._writer = Writer(self._fh, chunk_size=chunk_size,
                                  compression=COMPRESSIONS[compression])
            self._writer.start(profile="ros2", library=_library())
        except BaseException:
            self._finalizer()
            raise
        self._closed = False
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, _Channel] = {}

    # -- context manager -------------------------------------------------------------------

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()

    # -- public API ------------------------------------------------------------------------

    @property
    def closed(self) -> bool:
        """True once :meth:`close` or :meth:`abort` has run."""
        return self._closed

    @property
    def topics(self) -> dict[str, tuple[str, int]]:
        """Topics written so far: topic -> (typename, message count)."""
        return {topic: (ch.typename, ch.count) for topic, ch in self._channels.items()}

    def write(self, topic: str, msg: object, stamp_ns: int, *, typename: str | None = None,
              latched: bool = False) -> None:
        """Append ``msg`` on ``topic`` with log time ``stamp_ns`` (ns since the epoch).

        ``typename`` defaults to the message's ``__msgtype__``; a topic's first message fixes
        its type and ``latched`` flag, and a later message that disagrees is a MessageError,
        as are bad stamps (not an int, negative, beyond int64) and unserialisable messages.
        """
        self._check_open()
        if not isinstance(topic, str) or not topic:
            raise MessageError(f"McapSink: topic must be a non-empty string, got {topic!r}")
        stamp = self._check_stamp(topic, stamp_ns)
        own = getattr(msg, "__msgtype__", None)
        if typename is None:
            if own is None:
                raise MessageError(f"McapSink: topic {topic!r}: {type(msg).__name__} has no "
                                   "__msgtype__; pass typename=")
            typename = own
        elif own is not None and own != typename:
            raise MessageError(f"McapSink: topic {topic!r}: typename {typename!r} does not "
                               f"match the message's own type {own!r}")
        channel = self._channels.get(topic)
        if channel is not None and channel.typename != typename:
            raise MessageError(f"McapSink: topic {topic!r} carries {channel.typename}, "
                               f"cannot write a {typename} to it (stamp {stamp})")
        if channel is not None and channel.latched != bool(latched):
            raise MessageError(f"McapSink: topic {topic!r} was registered with "
                               f"latched={channel.latched}, got latched={bool(latched)}")
        store = typestore()
        if typename not in store.fielddefs:
            raise MessageError(f"McapSink: topic {topic!r}: unknown message type {typename!r}")
        try:
            data = bytes(store.serialize_cdr(msg, typename))
        except Exception as err:  # rosbags raises assorted errors for malformed fields
            raise MessageError(f"McapSink: topic {topic!r} stamp {stamp}: cannot serialise "
                               f"{typename}: {err}") from err
        if channel is None:
            channel = self._register(topic, typename, latched=bool(latched))
        self._writer.add_message(channel_id=channel.id, log_time=stamp, publish_time=stamp,
                                 data=data, sequence=channel.count)
        channel.count += 1

    def close(self) -> None:
        """Finish the file (summary, indexes) and move it to :attr:`path`; idempotent.

        If finishing fails, the partial file is deleted and the error re-raised.
        """
        if self._closed:
            return
        self._closed = True
        try:
            self._writer.finish()
            self._fh.flush()
            os.fsync(self._fh.fileno())
            self._fh.close()
            os.replace(self._tmp, self.path)
        except BaseException:
            self._finalizer()
            raise
        self._finalizer.detach()
        self._fsync_dir()

    def abort(self) -> None:
        """Drop everything written: delete the partial file, keep any earlier file; idempotent."""
        self._closed = True
        self._finalizer()

    # -- internals -------------------------------------------------------------------------

    def _check_open(self) -> None:
        if self._closed:
            raise TravnavError(f"McapSink for {self.path} is closed")

    @staticmethod
    def _check_stamp(topic: str, stamp_ns: object) -> int:
        if isinstance(stamp_ns, bool) or not isinstance(stamp_ns, numbers.Integral):
            raise MessageError(f"McapSink: topic {topic!r}: stamp_ns must be an int of "
                               f"nanoseconds, got {type(stamp_ns).__name__} {stamp_ns!r}")
        stamp = int(stamp_ns)
        if not 0 <= stamp <= MAX_STAMP_NS:
            raise MessageError(f"McapSink: topic {topic!r}: stamp_ns must be in "
                               f"[0, 2**63 - 1], got {stamp}")
        return stamp

    def _register(self, topic: str, typename: str, *, latched: bool) -> _Channel:
        store = typestore()
        schema_id = self._schemas.get(typename)
        if schema_id is None:
            text, _ = store.generate_msgdef(typename, ros_version=2)
            schema_id = self._writer.register_schema(name=typename, encoding="ros2msg",
                                                     data=text.encode())
            self._schemas[typename] = schema_id
        channel_id = self._writer.register_channel(
            topic=topic, message_encoding="cdr", schema_id=schema_id,
            metadata={"offered_qos_profiles": qos_profiles_yaml(latched=latched),
                      "topic_type_hash": store.hash_rihs01(typename)})
        channel = _Channel(channel_id, typename, latched)
        self._channels[topic] = channel
        return channel

    def _fsync_dir(self) -> None:
        """Make the rename durable where the platform allows fsync on a directory."""
        with contextlib.suppress(OSError):
            fd = os.open(self.path.parent, os.O_RDONLY)
            try:
                os.fsync(fd)
            finally:
                os.close(fd)
