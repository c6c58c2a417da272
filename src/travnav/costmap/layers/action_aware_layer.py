"""Action-aware layer, the paper's contribution: traversable points set their cells FREE.

nav2 combines layers by maximum, and a 0 can never lower a 254, so this layer *overwrites*:
it runs after the static and obstacle layers and before inflation, and sets every cell it
holds cleared to FREE_SPACE in the master grid, even a cell the static (SLAM) map marks
occupied, like the curtain Cartographer saw as a wall.

**Evidence over time.** Each cell keeps a traversability score ``L`` (log-odds style, as
occupancy mapping accumulates hits and misses): an update with a traversable hit in the cell
adds ``evidence_traversable_hit`` (a hit on a cell the SLAM map marks occupied only once its
depth walk shows the object's far side, see "Thick objects"), an update with an
untraversable hit subtracts ``evidence_untraversable_hit`` when a detection condemned it (a
box to avoid, the depth gate) and ``evidence_undetected_hit`` when no detection holds it
(:attr:`travnav.segmentation.Segmentation.undetected`: the environment, a landmark the
detector missed in this frame, the rim of a box that ended short), a cell gets one vote per
update (untraversable evidence wins within an update, a condemnation over an undetected
hit), and ``L`` is clamped to ``[evidence_min, evidence_max]``. A cell becomes cleared when
``L >= evidence_clear`` and stays cleared while ``L > evidence_keep`` (hysteresis). With the
defaults one jittered box reaching over a solid edge clears nothing (it needs two net votes),
and a condemned cell needs two traversable frames per condemnation. An undetected hit weighs
a quarter of a condemnation (chosen on ``travnav eval``'s suite, docs/eval.md: weighed as a
condemnation, box jitter and misses stranded the robot before half of the curtains under
detector noise), so a curtain the detector misses, or boxes short of its edge, in one frame
of three still clears (+1, +1, -0.5; a frame in which no traversable detection survives
abstains, 0). The price is safety margin: an unmapped solid edge that boxes cover in more
than a third of the frames (before: two thirds) drifts towards clearing, in a run of
covering frames it clears, and a wrongly cleared cell at ``evidence_max`` takes 8 uncovered
frames (before: 2) to re-block; the suite's figures in docs/eval.md count what that costs.
:meth:`ActionAwareLayer.paper` is the paper's rule: a cell is cleared by one traversable hit
and un-cleared by one untraversable hit.

**Agreement with the static map.** A detection's box also holds whatever stands beside the
soft object at its depth (a trolley just behind a shower curtain, a cabinet beside it). The
SLAM map separates them: the soft object is one connected occupied blob, the trolley
another. Per detection, its traversable points clear mapped free space away from any blob
(an object added after mapping, a curtain moved) and the cells of the mapped blob most of
them fall in (a cell next to a blob counts as the blob's), unless most fall in mapped free
space: then the object is not in the map, and its few points on a blob are the blob's (the
wall end an unmapped curtain hangs before). Points of the detection in or at another mapped
blob are no evidence either way.

**Thick objects.** The LiDAR sees only a soft object's front face, but the SLAM map marks
its whole depth occupied. ``traversable_depth_m`` carries a traversable hit's vote on into
the object, cell by cell along the dominant axis of the surface normal that the nearest
traversable hits a cell or more away on either side give, through the cells the static
map marks lethal, but only when the walk comes out into mapped free space within that depth:
it stops at the first free cell (never past it), and a walk that runs on into a wall or into
unknown carries nothing; only from a hit cell the map marks occupied and that is cleared (after this
update's vote: with the default evidence a stray frame clears nothing, so it lends nothing),
with lateral support (beside the hit and beside every hidden cell: cleared, mapped free, on
a walk or voted traversable in this update), and only as deep as the object shows itself:
per detection and update,
a walk longer than the shortest walk that reached free space by more than one cell ran on
into something the map joins to the object (the wall a drape hangs before) and carries
nothing. The layer also remembers, per landmark and mapped blob, the shortest such walk any
frame has shown (``Observation.landmarks``): a walk deeper than that plus one cell passes
its deeper cells only where each has cleared or mapped free cells across the walk (another
walk of the same view is no support there). A frame that sees only the end of a curtain
hung against a wall's end, or a strip door's last strip detected alone before the wall
beside the doorway, shows curtain and wall as one object of the wall's depth; the wall's
cells there have wall beside them. Lateral support trims the edge of what a wall joined to
the object shows: a wall's end behind two or more protruding rows of a tilted panel still
clears all but its outer row (each row's walk supports the next; a known limit, pinned by
an xfail test). Cells with untraversable evidence resist through their own score.

**Hits before another mapped object.** A box also reaches down over whatever stands before
the soft object (a trolley before a curtain, the camera seeing the curtain above it). A
traversable hit whose beam, continued past it for ``OCCLUSION_CHECK_M``, meets another mapped
blob may be such a thing: it is no evidence either way (the static layer keeps its cells).

A 2D scan cannot tell a thick curtain from a curtain hung against a solid panel: anything
the SLAM map joins to the curtain within that depth is cleared too (``docs/scenarios.md``
shows what the robot does when its bumper then finds the panel; the contact layer keeps it
lethal).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from scipy import ndimage

from travnav.costmap.cost_values import FREE_SPACE, LETHAL_OBSTACLE
from travnav.costmap.grid import world_to_cells
from travnav.costmap.layers.base import Bounds, Layer, Observation
from travnav.costmap.layers.obstacle_layer import _touch, point_cell
from travnav.errors import InputError

OCCLUSION_CHECK_M = 1.0  # how far past a traversable hit another mapped blob makes it suspect


@njit(cache=True, inline="always")
def _vote(flags: np.ndarray, stamp: np.ndarray, touched: np.ndarray, n: int, x: int, y: int,
          update: int, bit: int) -> int:
    """Record that cell (x, y) got evidence ``bit`` (1 traversable, 2 condemned, 8 undetected;
    4 marks the depth walks' cells) in this update; returns the new length of ``touched``."""
    if stamp[y, x] != update:
        stamp[y, x] = update
        flags[y, x] = 0
        touched[n, 0] = x
        touched[n, 1] = y
        n += 1
    flags[y, x] |= bit
    return n


@njit(cache=True)
def _baseline_end(points: np.ndarray, clear: np.ndarray, i: int, step: int, res: float,
                  near: float) -> int:
    """The first traversable hit, stepping from ``i`` in scan order over traversable hits,
    that is a cell or more away from it; the last one before the run ends (a hit that is
    not traversable, one beyond ``near``, or a range step of more than half a cell between
    two consecutive hits: the surface folds there); -1 if the very next hit is not
    traversable or lies beyond ``near``. Dense beams hit a few millimetres apart, so their
    neighbours' range noise alone would turn the surface's tangent."""
    best = -1
    j = i + step
    half = 0.25 * res * res
    while 0 <= j < points.shape[0] and clear[j]:
        d2 = (points[j, 0] - points[i, 0]) ** 2 + (points[j, 1] - points[i, 1]) ** 2
        if d2 > near * near:
            break
        if best >= 0 and ((points[j, 0] - points[best, 0]) ** 2
                          + (points[j, 1] - points[best, 1]) ** 2) > half:
            break  # a range step (a fold, an occlusion edge): the surface ends here
        best = j
        if d2 >= res * res:
            break
        j += step
    return best


@njit(cache=True)
def _apply_evidence(cleared: np.ndarray, score: np.ndarray, depth_only: np.ndarray,
                    no_depth: np.ndarray, static: np.ndarray, origin: np.ndarray,
                    points: np.ndarray, clear: np.ndarray, mark: np.ndarray,
                    undetected: np.ndarray, map_ox: float,
                    map_oy: float, res: float, min_range: float, max_range: float,
                    depth: float, bb: np.ndarray, flags: np.ndarray, stamp: np.ndarray,
                    update: int, gain: float, loss: float, weak_loss: float, lo: float,
                    hi: float, on: float, keep: float, groups: np.ndarray,
                    slack: int, seen: np.ndarray, walk_k: np.ndarray) -> tuple[int, int]:
    size_y, size_x = cleared.shape
    max_sq = max_range * max_range
    min_sq = min_range * min_range
    # cells behind the surface within the depth, plus the free cell that must follow
    cells = int(math.floor(depth / res + 1e-9)) + 1 if depth > 0.0 else 0
    touched = np.empty((points.shape[0] + 1, 2), dtype=np.int64)
    walks = np.empty((points.shape[0] * cells + 1, 2), dtype=np.int64)
    fronts = np.empty((points.shape[0] + 1, 8), dtype=np.int64)  # x, y, end, sx, sy, k, g, i
    pend = np.empty((points.shape[0] + 1, 4), dtype=np.int64)  # x, y, k, g: deferred votes
    npend = 0
    walk = np.empty((cells + 1, 2), dtype=np.int64)
    n = 0
    nw = 0
    nf = 0
    for i in range(points.shape[0]):
        if not (clear[i] or mark[i]):
            continue
        mx, my, ok = point_cell(points, i, origin, min_sq, max_sq, map_ox, map_oy, res, size_x,
                                size_y)
        if not ok:
            continue
        if mark[i]:
            n = _vote(flags, stamp, touched, n, mx, my, update, 8 if undetected[i] else 2)
            continue
        if cells == 0 or no_depth[my, mx] or static[my, mx] != LETHAL_OBSTACLE:
            # only a mapped surface has a mapped depth (a free front cell could belong to an
            # unmapped curtain before a thin wall): the hit votes as it is
            n = _vote(flags, stamp, touched, n, mx, my, update, 1)
            continue
        # A hit on a cell the SLAM map marks occupied votes only once the walk below shows
        # the object's far side within its depth (decided after the loop): a wall's end in
        # the box (a doorway's jamb before a strip door) has the whole wall behind it.
        px = points[i, 0]
        py = points[i, 1]
        # Walk along the surface normal, from the neighbouring beams' hits a cell or more
        # away on either side (points come in scan order): a beam grazing the surface would
        # otherwise run on into whatever the surface meets (the wall a doorway curtain hangs
        # in). No traversable neighbours within three cells on both sides: no surface to
        # trust, no walk.
        near = 3.0 * res
        a = _baseline_end(points, clear, i, -1, res, near)
        b = _baseline_end(points, clear, i, 1, res, near)
        if a < 0 or b < 0:
            continue
        tx = points[b, 0] - points[a, 0]
        ty = points[b, 1] - points[a, 1]
        norm = math.sqrt(tx * tx + ty * ty)
        if norm == 0.0:
            continue
        dx = ty / norm
        dy = -tx / norm
        if dx * (px - origin[0]) + dy * (py - origin[1]) < 0.0:
            dx = -dx  # face away from the sensor: into the object
            dy = -dy
        # Step cell by cell along the normal's dominant axis: a tilted walk from the last
        # cell of a doorway curtain would cut diagonally into the wall beside it.
        sx = 0
        sy = 0
        if abs(dx) >= abs(dy):
            sx = 1 if dx > 0 else -1
        else:
            sy = 1 if dy > 0 else -1
        # Walk on through the cells behind the hit that the SLAM map marks occupied; they
        # are the object's hidden depth only if free space follows within the depth (a walk
        # running on into a wall, or into unknown, carries nothing).
        k = 0
        through = False
        for c in range(1, cells + 1):
            cx = mx + c * sx
            cy = my + c * sy
            if not (0 <= cx < size_x and 0 <= cy < size_y) or no_depth[cy, cx]:
                break
            if static[cy, cx] == FREE_SPACE:
                through = True
                break
            if static[cy, cx] != LETHAL_OBSTACLE:
                break  # unknown or uncertain behind: not known to be the far side
            walk[k, 0] = cx
            walk[k, 1] = cy
            k += 1
        if not through:
            continue
        walk_k[i] = k
        pend[npend, 0] = mx
        pend[npend, 1] = my
        pend[npend, 2] = k
        pend[npend, 3] = groups[i] + 1
        npend += 1
        if k > 0:
            for j in range(k):
                walks[nw, 0] = walk[j, 0]
                walks[nw, 1] = walk[j, 1]
                nw += 1
            fronts[nf, 0] = mx
            fronts[nf, 1] = my
            fronts[nf, 2] = nw
            fronts[nf, 3] = sx
            fronts[nf, 4] = sy
            fronts[nf, 5] = k
            fronts[nf, 6] = groups[i] + 1  # 0: no group
            fronts[nf, 7] = i
            nf += 1
    # The object's own depth is what it shows where free space follows it: per detection,
    # the shortest walk of this update. A walk deeper than that by more than ``slack`` cells
    # ran on into something the SLAM map joins to it (the wall a drape hangs in front of, the
    # jamb beside a strip door): it lends no depth, and its hit no vote.
    n_groups = 1
    for f in range(npend):
        n_groups = max(n_groups, pend[f, 3] + 1)
    shortest = np.full(n_groups, cells + 1, dtype=np.int64)
    for f in range(npend):
        g = pend[f, 3]
        shortest[g] = min(shortest[g], pend[f, 2])
    for f in range(npend):
        if pend[f, 2] <= shortest[pend[f, 3]] + slack:
            n = _vote(flags, stamp, touched, n, pend[f, 0], pend[f, 1], update, 1)
    n_cleared = 0
    n_uncleared = 0
    for k in range(n):
        x = touched[k, 0]
        y = touched[k, 1]
        f = flags[y, x]
        if f & 2:
            score[y, x] = max(score[y, x] - loss, lo)
        elif f & 8:  # only undetected untraversable hits (and maybe traversable ones)
            score[y, x] = max(score[y, x] - weak_loss, lo)
        else:
            score[y, x] = min(score[y, x] + gain, hi)
            depth_only[y, x] = False  # seen directly: a surface cell
        was = cleared[y, x]
        now = score[y, x] >= on or (was and score[y, x] > keep)
        if now:
            n_cleared += 1
        if now != was:
            cleared[y, x] = now
            _touch(bb, x, y)
            if not now:
                n_uncleared += 1
    # Cells some walk of this update passes through (its lateral support, below).
    for j in range(nw):
        x = walks[j, 0]
        y = walks[j, 1]
        if stamp[y, x] != update:
            stamp[y, x] = update
            flags[y, x] = 0
        flags[y, x] |= 4
    # The hidden depth follows a cleared surface cell's score (not its votes: a curtain seen
    # for two frames opens whole, not two frames later), unless the depth cell itself got
    # untraversable evidence in this update or is a surface cell of its own. A surface cell
    # lends its depth only with lateral support: each neighbour across the walk is cleared,
    # mapped free, or on a walk of its own, so the last cell of a curtain that meets a wall
    # does not walk into the wall's end.
    lends = np.zeros(nf + 1, dtype=np.bool_)
    start = 0
    for f in range(nf):
        fx = fronts[f, 0]
        fy = fronts[f, 1]
        end = fronts[f, 2]
        ok = bool(cleared[fy, fx]) and fronts[f, 5] <= shortest[fronts[f, 6]] + slack
        for side in (-1, 1):
            lx = fx + side * fronts[f, 4]  # perpendicular to (sx, sy)
            ly = fy + side * fronts[f, 3]
            if not (0 <= lx < size_x and 0 <= ly < size_y):
                ok = False
                continue
            if not (cleared[ly, lx] or static[ly, lx] == FREE_SPACE
                    or (stamp[ly, lx] == update and flags[ly, lx] & 4)):
                ok = False
        # Every hidden cell needs support across the walk too: cleared, mapped free, on a
        # walk or voted traversable in this update (a wall's end that a tilted panel's first
        # cell stands before has unexplained wall beside it, episode 105). A walk deeper than
        # the object has ever shown itself (``seen``: the shortest walk of its landmark into
        # this mapped blob in any frame so far) passes its deeper cells only where each has
        # cleared or mapped free cells across the walk: a view of only the end of a curtain
        # hung against a wall's end shows curtain and wall as one deep object, but the wall's
        # cells have wall beside them. Other walks of the same view are no support there:
        # three walks side by side into the wall would vouch for each other.
        limit = min(seen[fronts[f, 7]], shortest[fronts[f, 6]]) + slack
        for j in range(start, end):
            if not ok:
                break
            for side in (-1, 1):
                lx = walks[j, 0] + side * fronts[f, 4]
                ly = walks[j, 1] + side * fronts[f, 3]
                if not (0 <= lx < size_x and 0 <= ly < size_y):
                    ok = False
                    break
                if cleared[ly, lx] or static[ly, lx] == FREE_SPACE:
                    continue
                g = flags[ly, lx] if stamp[ly, lx] == update else 0
                if j < start + limit and (g & 4 or (g & 1 and not g & 10)):
                    continue
                ok = False
                break
        lends[f] = ok
        start = end
    # Lend after every walk is judged: a walk cleared earlier in this update is no support
    # for another (the order of the hits would decide).
    start = 0
    for f in range(nf):
        fx = fronts[f, 0]
        fy = fronts[f, 1]
        end = fronts[f, 2]
        if lends[f]:
            for j in range(start, end):
                x = walks[j, 0]
                y = walks[j, 1]
                if (stamp[y, x] == update and flags[y, x] & 11) or score[y, x] < 0.0:
                    continue  # its own evidence this update, or untraversable before
                if score[y, x] < score[fy, fx]:
                    score[y, x] = score[fy, fx]
                    if not cleared[y, x]:
                        cleared[y, x] = True
                        depth_only[y, x] = True
                        _touch(bb, x, y)
                        n_cleared += 1
        start = end
    return n_cleared, n_uncleared


class ActionAwareLayer(Layer):
    """Holds the cells traversable evidence cleared, and overwrites them FREE in the master.

    Defaults are the safe evidence model above; :meth:`paper` builds the paper's rule.
    """

    name = "action_aware_layer"

    def __init__(self, static: np.ndarray, resolution: float, origin_x: float, origin_y: float,
                 *, obstacle_min_range: float = 0.0, obstacle_max_range: float = 2.5,
                 traversable_depth_m: float = 0.0, evidence_traversable_hit: float = 1.0,
                 evidence_untraversable_hit: float = 2.0,
                 evidence_undetected_hit: float = 0.5, evidence_clear: float = 2.0,
                 evidence_keep: float = 0.0, evidence_min: float = -4.0,
                 evidence_max: float = 4.0, static_map_agreement: bool = True) -> None:
        values = {"evidence_traversable_hit": evidence_traversable_hit,
                  "evidence_untraversable_hit": evidence_untraversable_hit,
                  "evidence_undetected_hit": evidence_undetected_hit,
                  "evidence_clear": evidence_clear, "evidence_keep": evidence_keep,
                  "evidence_min": evidence_min, "evidence_max": evidence_max}
        for key, v in values.items():
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                raise InputError(f"action-aware layer: {key} must be a finite number, got {v!r}")
        for key in ("evidence_traversable_hit", "evidence_untraversable_hit",
                    "evidence_undetected_hit"):
            if values[key] <= 0:
                raise InputError(f"action-aware layer: {key} must be > 0, got {values[key]!r}")
        if not evidence_min <= evidence_keep < evidence_clear <= evidence_max:
            raise InputError(
                "action-aware layer: need evidence_min <= evidence_keep < evidence_clear <= "
                f"evidence_max, got {evidence_min!r} <= {evidence_keep!r} < "
                f"{evidence_clear!r} <= {evidence_max!r}")
        if evidence_undetected_hit > evidence_untraversable_hit:
            raise InputError(f"action-aware layer: evidence_undetected_hit "
                             f"({evidence_undetected_hit!r}) must be <= "
                             f"evidence_untraversable_hit ({evidence_untraversable_hit!r})")
        if evidence_min > 0:
            raise InputError(f"action-aware layer: evidence_min must be <= 0 (a cell starts "
                             f"at 0), got {evidence_min!r}")
        self.static = static
        self.static_map_agreement = bool(static_map_agreement)
        # connected occupied blobs of the SLAM map (8-connected); a free cell next to a blob
        # belongs to it too (a face seen half a cell before its mapped cells); 0 elsewhere
        blobs, _ = ndimage.label(static == LETHAL_OBSTACLE, structure=np.ones((3, 3)))
        self.mapped = blobs  # the blob of each occupied cell, 0 elsewhere
        self.blobs = np.where(blobs > 0, blobs, ndimage.grey_dilation(blobs, size=(3, 3)))
        self.cleared: np.ndarray = np.zeros(static.shape, dtype=np.bool_)
        self.score = np.zeros(static.shape, dtype=np.float64)
        self.depth_only = np.zeros(static.shape, dtype=np.bool_)  # cleared as hidden depth
        self.no_depth = np.zeros(static.shape, dtype=np.bool_)  # depth distrusted (a bump)
        self._pending = Bounds.empty()
        self._flags = np.zeros(static.shape, dtype=np.uint8)
        self._stamp = np.zeros(static.shape, dtype=np.int64)
        self._update = 0
        self.resolution = resolution
        self.origin_x = origin_x
        self.origin_y = origin_y
        self.obstacle_min_range = obstacle_min_range
        self.obstacle_max_range = obstacle_max_range
        self.traversable_depth_m = traversable_depth_m
        self.evidence = (float(evidence_traversable_hit), float(evidence_untraversable_hit),
                         float(evidence_min), float(evidence_max), float(evidence_clear),
                         float(evidence_keep))
        self.evidence_undetected_hit = float(evidence_undetected_hit)
        self.depth_slack_cells = 1
        self._depth_seen: dict[tuple[int, int], int] = {}  # (landmark, blob) -> shortest walk
        self.last_cleared = 0
        self.last_uncleared = 0

    @classmethod
    def paper(cls, static: np.ndarray, resolution: float, origin_x: float, origin_y: float,
              **kwargs: float) -> ActionAwareLayer:
        """The paper's rule: one traversable hit clears a cell, one untraversable hit
        re-marks it (no memory beyond the last verdict)."""
        return cls(static, resolution, origin_x, origin_y, evidence_traversable_hit=1.0,
                   evidence_untraversable_hit=1.0, evidence_undetected_hit=1.0,
                   evidence_clear=1.0, evidence_keep=0.0,
                   evidence_min=0.0, evidence_max=1.0, static_map_agreement=False, **kwargs)

    def update_bounds(self, observation: Observation | None, bounds: Bounds) -> Bounds:
        if not self.enabled:
            return bounds
        bounds = bounds.union(self._pending)
        self._pending = Bounds.empty()
        if observation is None:
            return bounds
        bb = np.array([2**62, 2**62, -(2**62), -(2**62)], dtype=np.int64)
        clear = observation.hit & observation.traversable
        mark = observation.hit & ~observation.traversable
        if observation.uncertain is not None:
            mark &= ~observation.uncertain  # abstentions are no evidence either way
        if self.static_map_agreement and observation.groups is not None and clear.any():
            clear = clear & self._agrees(observation.points, clear, observation.groups)
        if self.static_map_agreement and clear.any():
            clear = clear & ~self._before_mapped(observation.origin, observation.points, clear)
        self._update += 1
        gain, loss, lo, hi, on, keep = self.evidence
        if observation.groups is None:
            groups = np.full(observation.points.shape[0], -1, dtype=np.int64)
        else:  # compact ids, -1 kept as "none": the kernel sizes a table by the largest
            ids, inverse = np.unique(np.asarray(observation.groups), return_inverse=True)
            groups = inverse.astype(np.int64) - (1 if ids.size and ids[0] == -1 else 0)
        keys, seen = self._depth_seen_at(observation.points, observation.landmarks)
        walk_k = np.full(observation.points.shape[0], -1, dtype=np.int64)
        undetected = (mark & observation.undetected if observation.undetected is not None
                      else np.zeros(observation.points.shape[0], dtype=np.bool_))
        self.last_cleared, self.last_uncleared = _apply_evidence(
            self.cleared, self.score, self.depth_only, self.no_depth, self.static,
            observation.origin, observation.points,
            clear, mark, undetected, self.origin_x, self.origin_y, self.resolution,
            self.obstacle_min_range, self.obstacle_max_range, self.traversable_depth_m, bb,
            self._flags, self._stamp, self._update, gain, loss, self.evidence_undetected_hit,
            lo, hi, on, keep, groups, self.depth_slack_cells, seen, walk_k)
        if keys is not None:
            lm, blob = keys
            sel = (walk_k >= 0) & (lm >= 0) & (blob > 0)
            if sel.any():
                pairs, inv = np.unique(np.stack([lm[sel], blob[sel]], axis=1), axis=0,
                                       return_inverse=True)
                mins = np.full(len(pairs), np.iinfo(np.int64).max, dtype=np.int64)
                np.minimum.at(mins, inv.reshape(-1), walk_k[sel])
                for (a, b), k in zip(pairs.tolist(), mins.tolist(), strict=True):
                    self._depth_seen[(a, b)] = min(k, self._depth_seen.get((a, b), k))
        return bounds.union(Bounds(int(bb[0]), int(bb[1]), int(bb[2]), int(bb[3])))

    def _depth_cells(self) -> int:
        """The most cells a walk may pass behind a hit (the kernel's ``cells``)."""
        d = self.traversable_depth_m
        return int(math.floor(d / self.resolution + 1e-9)) + 1 if d > 0.0 else 0

    def _depth_seen_at(self, points: np.ndarray, landmarks: np.ndarray | None
                       ) -> tuple[tuple[np.ndarray, np.ndarray] | None, np.ndarray]:
        """Each point's landmark and SLAM-map blob (None without landmarks: detection
        indices are the frame's own), and the shortest walk its landmark has shown into that
        blob in any earlier frame (one more than the depth walks may take where none)."""
        n = points.shape[0]
        none = self._depth_cells() + 1
        seen = np.full(n, none, dtype=np.int64)
        if landmarks is None:
            return None, seen
        size_y, size_x = self.mapped.shape
        mx, my, on = world_to_cells(points[:, :2], self.origin_x, self.origin_y,
                                    self.resolution, size_x, size_y)
        blob = np.zeros(n, dtype=np.int64)
        blob[on] = self.mapped[my[on], mx[on]]
        lm = np.asarray(landmarks, dtype=np.int64)
        for (a, b), k in self._depth_seen.items():
            seen[(lm == a) & (blob == b)] = k
        return (lm, blob), seen

    def update_costs(self, master: np.ndarray, bounds: Bounds) -> None:
        if self.enabled:
            window = master[bounds.slices]
            window[self.cleared[bounds.slices]] = FREE_SPACE

    def _agrees(self, points: np.ndarray, clear: np.ndarray, groups: np.ndarray) -> np.ndarray:
        """For each detection, True for its traversable points in mapped free space or in the
        mapped blob most of its points in mapped blobs fall in."""
        size_y, size_x = self.blobs.shape
        mx, my, on = world_to_cells(points[:, :2], self.origin_x, self.origin_y,
                                    self.resolution, size_x, size_y)
        blob = np.zeros(points.shape[0], dtype=np.int64)
        blob[on] = self.blobs[my[on], mx[on]]
        ok = np.ones(points.shape[0], dtype=np.bool_)
        sel = clear & (groups >= 0)
        for g in np.unique(groups[sel & (blob > 0)]):
            mine = sel & (groups == g)
            ids, counts = np.unique(blob[mine], return_counts=True)
            # Most points in mapped free space: the object is not in the map (a curtain hung
            # after mapping), and its few points on a mapped blob are that blob's (the wall
            # end it hangs before), not the object's.
            ok[mine & (blob > 0) & (blob != ids[np.argmax(counts)])] = False
        return ok

    def _before_mapped(self, origin: np.ndarray, points: np.ndarray, clear: np.ndarray
                       ) -> np.ndarray:
        """True for the traversable points whose beam, continued past the hit, meets another
        mapped blob within ``OCCLUSION_CHECK_M``: what was hit may stand in front of the soft
        object the camera sees above it (a trolley before a curtain, where the box reaches
        down over the trolley). Such points are no evidence either way (the static layer keeps
        their mapped cells; what is really soft behind is seen from elsewhere)."""
        idx = np.flatnonzero(clear)
        p = points[idx, :2]
        d = p - np.asarray(origin, dtype=np.float64)[:2]
        r = np.hypot(d[:, 0], d[:, 1])
        good = r > 0
        u = np.zeros_like(d)
        u[good] = d[good] / r[good, None]
        size_y, size_x = self.blobs.shape
        hx, hy, on = world_to_cells(p, self.origin_x, self.origin_y, self.resolution, size_x,
                                    size_y)
        own = np.zeros(idx.shape[0], dtype=np.int64)
        own[on] = self.blobs[hy[on], hx[on]]
        t = np.arange(1, int(OCCLUSION_CHECK_M / (self.resolution / 2)) + 1) * (
            self.resolution / 2)
        q = p[:, None, :] + u[:, None, :] * t[None, :, None]
        qx, qy, qon = world_to_cells(q.reshape(-1, 2), self.origin_x, self.origin_y,
                                     self.resolution, size_x, size_y)
        flat = np.zeros(qx.shape[0], dtype=np.int64)
        flat[qon] = self.mapped[qy[qon], qx[qon]]
        seen = flat.reshape(idx.shape[0], t.shape[0])
        other = ((seen > 0) & (seen != own[:, None])).any(axis=1) & good
        out = np.zeros(points.shape[0], dtype=np.bool_)
        out[idx[other]] = True
        return out

    def hold_cleared(self, window: tuple[slice, slice], inside: np.ndarray) -> None:
        """Hold the cells ``inside`` (a mask over ``window``) cleared at full evidence: the
        robot's own footprint, physically free (see ``LayeredCostmap.clear_footprint``).
        The caller rewrites the master."""
        hi = self.evidence[3]
        self.cleared[window][inside] = True
        score = self.score[window]
        score[inside] = np.maximum(score[inside], hi)
        self.depth_only[window][inside] = False

    def distrust_depth(self, points_xy: np.ndarray, radius_m: float) -> None:
        """A bump at ``points_xy`` (N, 2) says the mapped depth there is not all soft: within
        ``radius_m`` of them, un-clear what was cleared as hidden depth only, and stop
        clearing hidden depth (surface cells still clear). The next update rewrites them."""
        pts = np.asarray(points_xy, dtype=np.float64).reshape(-1, 2)
        size_y, size_x = int(self.cleared.shape[0]), int(self.cleared.shape[1])
        r = int(math.ceil(radius_m / self.resolution))
        bounds = Bounds.empty()
        yy, xx = np.mgrid[-r:r + 1, -r:r + 1]
        disc = (xx * xx + yy * yy) * self.resolution ** 2 <= radius_m ** 2
        for x, y in pts.tolist():
            mx = int(math.floor((x - self.origin_x) / self.resolution))
            my = int(math.floor((y - self.origin_y) / self.resolution))
            x0, x1 = max(mx - r, 0), min(mx + r + 1, size_x)
            y0, y1 = max(my - r, 0), min(my + r + 1, size_y)
            if x0 >= x1 or y0 >= y1:
                continue
            d = disc[y0 - (my - r):y1 - (my - r), x0 - (mx - r):x1 - (mx - r)]
            win = (slice(y0, y1), slice(x0, x1))
            self.no_depth[win] |= d
            drop = d & self.depth_only[win] & self.cleared[win]
            self.cleared[win][drop] = False
            self.score[win][drop] = 0.0
            self.depth_only[win][drop] = False
            bounds = bounds.union(Bounds(x0, y0, x1, y1))
        self._pending = self._pending.union(bounds)

    def reset(self) -> None:
        """Forget the evidence (a new instruction); where a bump distrusted hidden depth
        stays distrusted: a contact is a physical fact, as the contact layer's marks."""
        self.cleared[:] = False
        self.score[:] = 0.0
        self.depth_only[:] = False
        self._depth_seen.clear()
