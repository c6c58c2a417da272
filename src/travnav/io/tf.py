"""A tf2-style transform buffer for replaying ``/tf`` and ``/tf_static`` without ROS.

:class:`TransformBuffer` follows tf2's ``BufferCore`` / ``TimeCache`` / ``StaticCache``
(ros2/geometry2) wherever a replayed run can notice the difference:

* every child frame has one link to a parent: a *static* link (time-independent, a new one
  overwrites the old) or a *dynamic* one (samples sorted by stamp, kept while they are no older
  than ``cache_time_ns`` before the newest; a sample that old on arrival is ignored and
  ``set_transform`` returns False, tf2's ``TF_OLD_DATA``). Publishing a static transform for a
  child that had a dynamic link, or the reverse, replaces the link (tf2 reallocates the cache).
* a child may change parent over time (tf2 stores the parent per sample); at time ``t`` the
  link uses the sample at or before ``t``, and interpolates only when both bracketing samples
  name the same parent (otherwise the older sample is used as is, as tf2 does).
* between two samples: linear translation, shortest-path slerp of rotation. *Exactly* at a
  sample's stamp the stored matrix itself is used (tf2 would run slerp with ratio 0); a live
  run and its recorded replay therefore give bit-identical transforms.
* no extrapolation: before the first kept sample is ``too_old``, after the last ``in_future``;
  a link with one sample works only at that stamp (tf2: "only time ... is in the buffer").
* ``stamp_ns == 0`` asks for the latest common time: the oldest of the newest stamps of the
  dynamic links on the path (static links do not count; all static gives time 0, where every
  link answers with its newest data).
* ``lookup(f, f, t)`` is the identity even for a frame never seen (tf2 skips validation there).
* a leading ``/`` is stripped from frame ids in set *and* lookup (tf2 strips in
  ``setTransform`` but raises ``InvalidArgumentException`` in ``lookupTransform``; ROS 1 bags
  and configs carry ``/base_link``, so we accept it in both places).
* duplicate stamp: the newer sample replaces the older one (ROS 2 tf2 keeps both but its
  lookups at that stamp return the one inserted last, except at the oldest stamp; ROS 1 tf2
  ignored the newer one).
* tf2 logs and ignores bad input (NaN, denormalised quaternion, self-transform, empty ids); we
  raise :class:`TransformError` with ``reason='invalid'`` instead, so a replay can count it.

The chain is evaluated only up to the common ancestor of the two frames (tf2 walks to the root
and lets the common part cancel, which needs the same links to have data but rounds
differently).
"""

from __future__ import annotations

from bisect import bisect_left
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from travnav.errors import InputError, MessageError, TransformError
from travnav.geometry import check_transform, invert_transform
from travnav.io import msgs

__all__ = ["DEFAULT_CACHE_TIME_NS", "TransformBuffer"]

#: tf2's default cache length, 10 s.
DEFAULT_CACHE_TIME_NS = 10_000_000_000
_NS_PER_S = 1_000_000_000


def _fmt_time(stamp_ns: int) -> str:
    """``stamp_ns`` as seconds with nine decimals, exactly (no float rounding)."""
    sign = "-" if stamp_ns < 0 else ""
    s, ns = divmod(abs(stamp_ns), _NS_PER_S)
    return f"{sign}{s}.{ns:09d}"


def _frame_id(value: object, what: str) -> str:
    """A frame id with one leading '/' stripped; TransformError('invalid') if not usable."""
    if not isinstance(value, str):
        raise TransformError(f"{what} must be a frame id string, got {value!r}",
                             reason="invalid")
    frame = value[1:] if value.startswith("/") else value
    if not frame:
        raise TransformError(f"{what} must be a non-empty frame id, got {value!r}",
                             reason="invalid")
    return frame


def _stamp(value: object, what: str = "stamp_ns") -> int:
    """A stamp in integer nanoseconds (>= 0); TransformError('invalid') otherwise."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise TransformError(f"{what} must be an integer number of nanoseconds, got {value!r}",
                             reason="invalid")
    stamp = int(value)
    if stamp < 0:
        raise TransformError(f"{what} must be >= 0, got {stamp}", reason="invalid")
    return stamp


def _msg_stamp_ns(stamp: Any) -> int:
    """``builtin_interfaces/Time`` as integer nanoseconds (travnav.io.msgs' conversion)."""
    try:
        return _stamp(msgs.stamp_to_ns(stamp), "header.stamp")
    except MessageError as exc:
        raise TransformError(str(exc), reason="invalid") from None


def _msg_transform_to_matrix(transform: Any) -> np.ndarray:
    """A ``geometry_msgs/Transform`` as a 4x4 matrix through travnav.io.msgs (the one
    conversion per message type): a quaternion is normalised when its norm is within 1e-3 of
    1 and refused otherwise (tf2's ``TF_DENORMALIZED_QUATERNION``)."""
    try:
        return msgs.transform_to_matrix(transform)
    except MessageError as exc:
        raise TransformError(str(exc), reason="invalid") from None


def _slerp(q0: np.ndarray, q1: np.ndarray, ratio: float) -> np.ndarray:
    """Shortest-path spherical interpolation of unit quaternions (x, y, z, w)."""
    if float(q0 @ q1) < 0.0:
        q1 = -q1
    # Half the rotation angle between them, computed stably for small angles.
    theta = 2.0 * np.arctan2(np.linalg.norm(q1 - q0), np.linalg.norm(q1 + q0))
    if theta < 1e-9:
        q = q0 + ratio * (q1 - q0)
    else:
        s = np.sin(theta)
        q = (np.sin((1.0 - ratio) * theta) / s) * q0 + (np.sin(ratio * theta) / s) * q1
    return q / np.linalg.norm(q)


class _GapError(Exception):
    """A link has no data at the asked time (internal; becomes a TransformError)."""

    def __init__(self, reason: str, text: str) -> None:
        super().__init__(text)
        self.reason = reason
        self.text = text


@dataclass
class _StaticLink:
    parent: str
    matrix: np.ndarray


@dataclass
class _DynamicLink:
    """Samples of one child's link, sorted by stamp, unique stamps."""

    stamps: list[int] = field(default_factory=list)
    parents: list[str] = field(default_factory=list)
    matrices: list[np.ndarray] = field(default_factory=list)
    quats: list[np.ndarray | None] = field(default_factory=list)  # filled lazily

    def quat(self, i: int) -> np.ndarray:
        q = self.quats[i]
        if q is None:
            q = Rotation.from_matrix(self.matrices[i][:3, :3]).as_quat()
            self.quats[i] = q
        return q


#: How a link answers at a time: (parent, i, j); i == j == -1 static, i == j one sample,
#: j == i + 1 interpolate between samples i and j.
_Resolved = tuple[str, int, int]


class TransformBuffer:
    """Transforms between frames over time, looked up like tf2's ``BufferCore``.

    ``T_parent_child`` maps points in ``child`` into ``parent``; ``lookup(target, source, t)``
    returns ``T_target_source``. See the module docstring for the tf2 behaviours matched.
    """

    def __init__(self, cache_time_ns: int = DEFAULT_CACHE_TIME_NS) -> None:
        if isinstance(cache_time_ns, bool) or not isinstance(cache_time_ns, int | np.integer) \
                or cache_time_ns < 0:
            raise InputError(f"cache_time_ns must be an integer >= 0, got {cache_time_ns!r}")
        self.cache_time_ns = int(cache_time_ns)
        self._static: dict[str, _StaticLink] = {}
        self._dynamic: dict[str, _DynamicLink] = {}
        self._frames: set[str] = set()

    # ----------------------------------------------------------------------------- input

    def set_transform(self, T_parent_child: np.ndarray, stamp_ns: int, parent: str, child: str,
                      *, static: bool = False) -> bool:
        """Store ``T_parent_child`` at ``stamp_ns``; False if ignored as older than the cache.

        Raises TransformError('invalid') for a non-rigid or non-finite matrix, a bad stamp, an
        empty id or ``parent == child``. ``static`` links ignore ``stamp_ns`` (still checked).
        """
        parent = _frame_id(parent, "parent frame")
        child = _frame_id(child, "child frame")
        stamp = _stamp(stamp_ns)
        if parent == child:
            raise TransformError(f"transform from {parent!r} to itself refused (parent and child "
                                 "frame are the same)", reason="invalid")
        try:
            M = check_transform(T_parent_child, f"T_{parent}_{child}")
        except InputError as exc:
            raise TransformError(f"transform {parent} -> {child} at {_fmt_time(stamp)}: {exc}",
                                 reason="invalid") from exc
        M = M.copy()
        M.setflags(write=False)
        self._frames.add(parent)
        self._frames.add(child)
        if static:
            self._dynamic.pop(child, None)
            self._static[child] = _StaticLink(parent, M)
            return True
        self._static.pop(child, None)
        link = self._dynamic.setdefault(child, _DynamicLink())
        stamps = link.stamps
        if stamps and stamp < stamps[-1] - self.cache_time_ns:
            return False
        i = bisect_left(stamps, stamp)
        if i < len(stamps) and stamps[i] == stamp:
            link.parents[i], link.matrices[i], link.quats[i] = parent, M, None
            return True
        stamps.insert(i, stamp)
        link.parents.insert(i, parent)
        link.matrices.insert(i, M)
        link.quats.insert(i, None)
        k = bisect_left(stamps, stamps[-1] - self.cache_time_ns)
        if k:
            del stamps[:k], link.parents[:k], link.matrices[:k], link.quats[:k]
        return True

    def add_tf_message(self, msg: Any, *, static: bool) -> int:
        """Store every transform of a ``tf2_msgs/TFMessage``-like ``msg``; returns how many.

        Valid transforms are stored even when others in the message are bad; then a
        TransformError('invalid') naming the bad ones is raised after storing the rest.
        """
        try:
            transforms = list(msg.transforms)
        except (AttributeError, TypeError) as exc:
            raise TransformError(f"not a TFMessage: {type(msg).__name__} has no list "
                                 "'transforms'", reason="invalid") from exc
        stored, bad = 0, []
        for i, ts in enumerate(transforms):
            try:
                try:
                    stamp = _msg_stamp_ns(ts.header.stamp)
                    parent, child = ts.header.frame_id, ts.child_frame_id
                    T = _msg_transform_to_matrix(ts.transform)
                except AttributeError as exc:
                    raise TransformError(f"not a TransformStamped: {exc}",
                                         reason="invalid") from exc
                stored += self.set_transform(T, stamp, parent, child, static=static)
            except TransformError as exc:
                bad.append(f"transforms[{i}]: {exc}")
        if bad:
            raise TransformError(f"{len(bad)} of {len(transforms)} transforms skipped "
                                 f"({stored} stored): " + "; ".join(bad), reason="invalid")
        return stored

    # ---------------------------------------------------------------------------- queries

    def frames(self) -> set[str]:
        """Every frame id seen, as parent or child."""
        return set(self._frames)

    def latest_stamp(self, frame: str) -> int | None:
        """Newest stamp of ``frame``'s dynamic link to its parent; None if static or a root."""
        frame = _frame_id(frame, "frame")
        if frame not in self._frames:
            raise self._unknown(frame, "frame")
        link = self._dynamic.get(frame)
        return link.stamps[-1] if link is not None else None

    def can_transform(self, target: str, source: str, stamp_ns: int) -> bool:
        """Whether :meth:`lookup` would succeed (False for invalid arguments too, like tf2)."""
        try:
            self.lookup(target, source, stamp_ns)
        except TransformError:
            return False
        return True

    def latest_common_time(self, target: str, source: str) -> int:
        """The time ``lookup(target, source, 0)`` uses: the oldest newest-stamp of the dynamic
        links on the path (0 when all are static or ``target == source``)."""
        target = _frame_id(target, "target frame")
        source = _frame_id(source, "source frame")
        if target == source:
            return 0
        self._check_known(target, source)
        return self._latest_common_time(target, source)

    def lookup(self, target: str, source: str, stamp_ns: int) -> np.ndarray:
        """``T_target_source`` (4x4, maps points in ``source`` into ``target``) at ``stamp_ns``;
        0 means the latest common time. Raises TransformError (see ``reason``)."""
        target = _frame_id(target, "target frame")
        source = _frame_id(source, "source frame")
        t = _stamp(stamp_ns)
        if target == source:
            return np.eye(4)
        self._check_known(target, source)
        if t == 0:
            t = self._latest_common_time(target, source)
        return self._lookup_at(target, source, t)

    # ---------------------------------------------------------------------------- internals

    def _unknown(self, frame: str, what: str) -> TransformError:
        known = ", ".join(sorted(self._frames)) or "none"
        return TransformError(f'"{frame}" passed as {what} does not exist (known frames: '
                              f"{known})", reason="unknown_frame")

    def _check_known(self, target: str, source: str) -> None:
        if target not in self._frames:
            raise self._unknown(target, "target frame")
        if source not in self._frames:
            raise self._unknown(source, "source frame")

    def _newest_parent(self, frame: str) -> tuple[str, int] | None:
        """(parent, newest stamp or 0 if static) of ``frame``'s link; None for a root."""
        link = self._static.get(frame)
        if link is not None:
            return link.parent, 0
        dyn = self._dynamic.get(frame)
        if dyn is not None:
            return dyn.parents[-1], dyn.stamps[-1]
        return None

    def _loop_error(self, frame: str) -> TransformError:
        return TransformError(f"the tf tree is invalid: it contains a loop through {frame!r}",
                              reason="invalid")

    def _latest_common_time(self, target: str, source: str) -> int:
        # Path by each link's newest parent, as tf2's getLatestCommonTime walks it.
        src_frames, src_stamps = [source], []
        cur = source
        while (up := self._newest_parent(cur)) is not None:
            cur = up[0]
            if cur in src_frames:
                raise self._loop_error(cur)
            src_frames.append(cur)
            src_stamps.append(up[1])
        position = {f: k for k, f in enumerate(src_frames)}
        tgt_stamps: list[int] = []
        seen = {target}
        cur = target
        while cur not in position:
            up = self._newest_parent(cur)
            if up is None:
                raise self._not_connected(target, source)
            cur = up[0]
            if cur in seen:
                raise self._loop_error(cur)
            seen.add(cur)
            tgt_stamps.append(up[1])
        stamps = [s for s in src_stamps[:position[cur]] + tgt_stamps if s != 0]
        return min(stamps) if stamps else 0

    def _not_connected(self, target: str, source: str) -> TransformError:
        return TransformError(f"Could not find a connection between '{target}' and '{source}' "
                              "because they are not part of the same tree (tf has two or more "
                              "unconnected trees)", reason="not_connected")

    def _has_link(self, frame: str) -> bool:
        return frame in self._static or frame in self._dynamic

    def _resolve(self, child: str, t: int) -> _Resolved:
        """Which sample(s) of ``child``'s link answer at ``t``; raises _GapError if none do."""
        link = self._static.get(child)
        if link is not None:
            return link.parent, -1, -1
        dyn = self._dynamic[child]
        stamps = dyn.stamps
        n = len(stamps)
        if t == 0:
            return dyn.parents[-1], n - 1, n - 1
        i = bisect_left(stamps, t)
        if i < n and stamps[i] == t:
            return dyn.parents[i], i, i
        if n == 1:
            raise _GapError("too_old" if t < stamps[0] else "in_future",
                       f"Lookup would require extrapolation at time {_fmt_time(t)}, but only "
                       f"time {_fmt_time(stamps[0])} is in the buffer")
        if i == n:
            raise _GapError("in_future", "Lookup would require extrapolation into the future. "
                       f"Requested time {_fmt_time(t)} but the latest data is at time "
                       f"{_fmt_time(stamps[-1])}")
        if i == 0:
            raise _GapError("too_old", "Lookup would require extrapolation into the past. "
                       f"Requested time {_fmt_time(t)} but the earliest data is at time "
                       f"{_fmt_time(stamps[0])}")
        older, newer = i - 1, i
        if dyn.parents[older] != dyn.parents[newer]:
            return dyn.parents[older], older, older
        return dyn.parents[older], older, newer

    def _matrix(self, child: str, res: _Resolved, t: int) -> np.ndarray:
        """The link's matrix for a resolved time; the stored one when a sample answers."""
        _, i, j = res
        if i < 0:
            return self._static[child].matrix
        dyn = self._dynamic[child]
        if i == j:
            return dyn.matrices[i]
        s0, s1 = dyn.stamps[i], dyn.stamps[j]
        ratio = (t - s0) / (s1 - s0)
        q = _slerp(dyn.quat(i), dyn.quat(j), ratio)
        p0, p1 = dyn.matrices[i][:3, 3], dyn.matrices[j][:3, 3]
        out = np.eye(4)
        out[:3, :3] = Rotation.from_quat(q).as_matrix()
        out[:3, 3] = p0 + (p1 - p0) * ratio
        return out

    def _gap_error(self, gap: _GapError, child: str, target: str, source: str) -> TransformError:
        dyn = self._dynamic[child]
        parents = sorted(set(dyn.parents))
        return TransformError(
            f"{gap.text} (link {'/'.join(parents)} -> {child} has {len(dyn.stamps)} samples "
            f"from {_fmt_time(dyn.stamps[0])} to {_fmt_time(dyn.stamps[-1])}), when looking "
            f"up transform from frame [{source}] to frame [{target}]", reason=gap.reason)

    def _lookup_at(self, target: str, source: str, t: int) -> np.ndarray:
        # Source side: walk to the root (or to the first link without data at t).
        src_frames, src_links = [source], []
        src_gap: TransformError | None = None
        cur = source
        while self._has_link(cur):
            try:
                res = self._resolve(cur, t)
            except _GapError as gap:
                src_gap = self._gap_error(gap, cur, target, source)
                break
            src_links.append((cur, res))
            cur = res[0]
            if cur in src_frames:
                raise self._loop_error(cur)
            src_frames.append(cur)
        position = {f: k for k, f in enumerate(src_frames)}
        # Target side: walk up until the source chain is met (tf2 reports this side's gap).
        tgt_links = []
        seen = {target}
        cur = target
        while cur not in position:
            if not self._has_link(cur):
                if src_gap is not None:
                    raise src_gap
                raise self._not_connected(target, source)
            try:
                res = self._resolve(cur, t)
            except _GapError as gap:
                raise self._gap_error(gap, cur, target, source) from None
            tgt_links.append((cur, res))
            cur = res[0]
            if cur in seen:
                raise self._loop_error(cur)
            seen.add(cur)
        common = position[cur]
        T_common_source = self._chain(src_links[:common], t)
        T_common_target = self._chain(tgt_links, t)
        if T_common_target is None:
            assert T_common_source is not None  # target == source was handled by the caller
            return T_common_source.copy()
        T_target_common = invert_transform(T_common_target)
        if T_common_source is None:
            return T_target_common
        return T_target_common @ T_common_source

    def _chain(self, links: list[tuple[str, _Resolved]], t: int) -> np.ndarray | None:
        """``T_top_bottom`` for links listed bottom-up; None when there are none. A single
        link is returned as stored (no arithmetic)."""
        if not links:
            return None
        out = self._matrix(*links[-1], t)
        for child, res in reversed(links[:-1]):
            out = out @ self._matrix(child, res, t)
        return out
