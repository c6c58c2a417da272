"""Figures never contradict the report (issue 14): titles from the run's outcome, the last
plan drawn with the first kept in another colour, legends, axes in metres, plan --png scaled."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

from travnav.cli import app
from travnav.costmap.cost_values import FREE_SPACE, LETHAL_OBSTACLE
from travnav.costmap.grid import Costmap2D
from travnav.sim.figures import (
    birdseye_plot,
    costmap_figure,
    costmap_plot,
    outcome_text,
    write_figures,
)
from travnav.sim.loop import RunResult, Snapshot


def _cm() -> Costmap2D:
    cm = Costmap2D.filled(80, 60, 0.05, origin_x=-0.5, origin_y=-0.5, value=int(FREE_SPACE))
    cm.data[:, 40] = LETHAL_OBSTACLE
    return cm


def _run(**kw) -> RunResult:
    first = np.array([[0.0, 0.0], [1.0, 0.5], [3.0, 2.0]])
    last = np.array([[1.0, 1.0], [2.0, 1.5], [3.0, 2.0]])
    defaults = {"mode": "action_aware", "path_found": True, "reached_goal": False,
                "trajectory": [(0.0, 0.0, 0.0), (0.5, 0.4, 0.0), (1.0, 1.0, 0.3)],
                "first_plan": first, "last_plan": last, "final_costmap": _cm(),
                "final_cleared": np.zeros((60, 80), bool)}
    return RunResult(**{**defaults, **kw})


def _legend(fig) -> list[str]:
    return [t.get_text() for t in fig.axes[0].get_legend().get_texts()]


@pytest.mark.parametrize("kw, says, never", [
    ({"reached_goal": True}, "reached the goal", "no path"),
    ({"reached_goal": False, "gave_up": "max_steps"}, "path found, goal not reached", "no path"),
    ({"path_found": False, "gave_up": "disconnected"}, "no path (disconnected)", "reached"),
    ({"reached_goal": True, "collisions": 2}, "2 collisions", "no path"),
])
def test_title_follows_the_outcome(kw, says, never) -> None:
    fig = costmap_plot(_run(**kw), (3.0, 2.0))
    title = fig.axes[0].get_title()
    assert says in title and never not in title and title.endswith(outcome_text(_run(**kw)))


def test_last_plan_drawn_first_plan_kept_and_legend() -> None:
    fig = costmap_plot(_run(), (3.0, 2.0))
    labels = _legend(fig)
    for want in ("first plan", "planned path (last plan)", "start", "goal", "lethal",
                 "cleared (traversable)"):
        assert want in labels, labels
    assert "driven path" in labels  # no length in the report: none in the figure
    with_len = _legend(costmap_plot(_run(path_length_m=7.404, contacts=[
        {"x": 1.0, "y": 1.0, "object": "glass", "declared_traversable": False,
         "cleared_before": True}]), (3.0, 2.0)))
    assert "driven path (7.40 m)" in with_len and "contact (1)" in with_len
    lines = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    np.testing.assert_allclose(lines["planned path (last plan)"].get_xydata(), _run().last_plan)
    assert lines["first plan"].get_color() != lines["planned path (last plan)"].get_color()
    # axes in metres: the image spans the map's extent
    x0, x1, y0, y1 = fig.axes[0].get_images()[0].get_extent()
    assert (x0, x1, y0, y1) == pytest.approx((-0.5, 3.5, -0.5, 2.5))
    assert "[m]" in fig.axes[0].get_xlabel() and "[m]" in fig.axes[0].get_ylabel()
    # a first plan equal to the last is drawn once
    same = costmap_plot(_run(first_plan=_run().last_plan.copy()), (3.0, 2.0))
    assert "first plan" not in _legend(same)


def test_birdseye_legend_counts_what_it_shows() -> None:
    pts = np.array([[1.0, 1.0, 0.3], [1.1, 1.0, 0.3], [2.5, 2.0, 0.3]])
    snap = Snapshot(np.zeros((8, 8, 3), np.uint8), [], pts, np.array([True, False, False]),
                    (0.0, 0.0, 0.0))
    fig = birdseye_plot(snap, _cm())
    labels = _legend(fig)
    assert "traversable (1)" in labels and "untraversable / other hits (2)" in labels
    offsets = [c.get_offsets() for c in fig.axes[0].collections]
    assert sorted(len(o) for o in offsets) == [1, 2]
    # with an untraversable mask: three classes, each counted
    from types import SimpleNamespace

    snap3 = SimpleNamespace(**vars(snap), untraversable=np.array([False, True, False]))
    labels3 = _legend(birdseye_plot(snap3, _cm()))
    assert {"traversable (1)", "untraversable (1)", "other hits (1)"} <= set(labels3)


def test_write_figures_files(tmp_path) -> None:
    snap = Snapshot(np.zeros((16, 16, 3), np.uint8), [], np.zeros((0, 3)), np.zeros(0, bool),
                    (0.0, 0.0, 0.0))
    runs = {"baseline": _run(mode="baseline", path_found=False), "action_aware":
            _run(snapshot=snap)}
    files = write_figures(tmp_path, runs, {}, (3.0, 2.0))
    assert {f.name for f in files} == {"camera_detections.png", "birdseye_points.png",
                                       "costmap_baseline.png", "costmap_action_aware.png"}
    assert costmap_figure(runs["baseline"], (3.0, 2.0), tmp_path / "x.png").stat().st_size > 5000


def test_plan_png_scales_small_maps(tmp_path) -> None:
    img = np.full((20, 30), 254, np.uint8)
    Image.fromarray(img).save(tmp_path / "m.pgm")
    (tmp_path / "m.yaml").write_text("image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    out = tmp_path / "p.png"
    r = CliRunner().invoke(app, ["plan", "--map", str(tmp_path / "m.yaml"), "--start", "0.5,0.5",
                                 "--goal", "2.5,1.5", "--no-inflation", "--png", str(out)])
    assert r.exit_code == 0, r.output
    pic = np.asarray(Image.open(out))
    assert pic.shape[1] == 30 * 16 and pic.shape[0] == 20 * 16 + 44  # 16 px a cell (the cap)
    assert np.all(pic == (230, 0, 200), axis=2).sum() > 16 * 16  # the path, scaled
    r = CliRunner().invoke(app, ["plan", "--map", str(tmp_path / "m.yaml"), "--start", "0.5,0.5",
                                 "--goal", "2.5,1.5", "--no-inflation", "--png", str(out),
                                 "--png-scale", "1"])
    assert np.asarray(Image.open(out)).shape == (20, 30, 3)
