"""Footprint signed distances (collisions, clearance, rasterising the map) against a brute-force
reference, and determinism of a whole seeded run."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from travnav.sim.shapes import Footprint

coord = st.floats(-3, 3, allow_nan=False)
half = st.floats(0.02, 1.5, allow_nan=False)


def _reference(f: Footprint, p: np.ndarray) -> float:
    """Distance to a densely sampled boundary, negative inside (point-in-polygon by the local
    frame, which is exact for a rectangle)."""
    c, s = math.cos(f.yaw), math.sin(f.yaw)
    t = np.linspace(-1, 1, 4001)
    one = np.ones_like(t)
    edges = np.concatenate([
        np.stack([t * f.hx, one * f.hy], 1), np.stack([t * f.hx, -one * f.hy], 1),
        np.stack([one * f.hx, t * f.hy], 1), np.stack([-one * f.hx, t * f.hy], 1)])
    world = edges @ np.array([[c, s], [-s, c]]) + [f.cx, f.cy]
    d = float(np.min(np.hypot(*(world - p).T)))
    lx = c * (p[0] - f.cx) + s * (p[1] - f.cy)
    ly = -s * (p[0] - f.cx) + c * (p[1] - f.cy)
    return -d if abs(lx) <= f.hx and abs(ly) <= f.hy else d


@settings(max_examples=150, deadline=None)
@given(cx=coord, cy=coord, yaw=st.floats(-4, 4), hx=half, hy=half, px=coord, py=coord)
def test_box_signed_distance_matches_brute_force(cx, cy, yaw, hx, hy, px, py):
    f = Footprint(cx, cy, yaw, hx, hy, None, 0, True, "box")
    p = np.array([px, py])
    got = float(f.signed_distance(p[None])[0])
    step = 2 * max(hx, hy) / 4000  # boundary sampling step bounds the reference's error
    assert abs(got - _reference(f, p)) <= step + 1e-9


@settings(max_examples=100, deadline=None)
@given(cx=coord, cy=coord, r=half, px=coord, py=coord)
def test_circle_signed_distance(cx, cy, r, px, py):
    f = Footprint(cx, cy, 0.0, r, r, r, 0, True, "cyl")
    got = float(f.signed_distance(np.array([[px, py]]))[0])
    assert math.isclose(got, math.hypot(px - cx, py - cy) - r, abs_tol=1e-12)


def test_a_seeded_run_is_reproducible():
    from travnav.perception.sim_detector import DetectorNoise
    from travnav.sim.loop import parse_instruction_text, run_scenario, sim_detector
    from travnav.sim.scenario import load_scenario, scenario_path

    sc = load_scenario(scenario_path("lab_curtain_2"))
    parse = parse_instruction_text(sc.instruction)
    noise = DetectorNoise(jitter=1.0, miss=0.1, split=0.3, seed=5)
    a = run_scenario(sc, "action_aware", parse, detector=sim_detector(sc, noise), max_steps=15)
    b = run_scenario(sc, "action_aware", parse, detector=sim_detector(sc, noise), max_steps=15)
    ra, rb = a.report(), b.report()
    ra.pop("wall_time_s"), rb.pop("wall_time_s")
    assert ra == rb
    assert a.trajectory == b.trajectory
