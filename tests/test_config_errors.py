"""Issue 14: one configuration style with one error type. Every public configuration class
validates its fields with pydantic and a bad value is a ``ConfigError`` reading ``Class:
field 'x': message (got value)``, never a raw ValidationError, TypeError or ValueError; and
every CLI command shows a ``TravnavWarning`` once as ``travnav CMD: warning: ...``."""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import math
import os
import pkgutil
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

import travnav
from travnav.cli import app
from travnav.costmap import CostmapConfig
from travnav.errors import ConfigError, TravnavWarning, config_error_from_validation
from travnav.eval.runner import Ablation, EvalOptions
from travnav.io.bag import BagOptions
from travnav.io.replay import ReplayConfig
from travnav.perception.sim_detector import DetectorNoise
from travnav.planning import PlannerConfig
from travnav.ros.params import NodeParams
from travnav.segmentation import SegmentationOptions

runner = CliRunner()

#: Every public configuration class and the keyword arguments it needs to construct.
CONFIGS: dict[type, dict[str, Any]] = {
    PlannerConfig: {}, SegmentationOptions: {}, DetectorNoise: {}, Ablation: {},
    EvalOptions: {"episodes": 1}, BagOptions: {}, ReplayConfig: {}, NodeParams: {},
    CostmapConfig: {},
}
#: Configuration-like classes elsewhere: the scenario schema converts its errors in
#: ``parse_scenario`` (tests/test_scenarios_schema.py).
NOT_HERE = {"Scenario", "MapSpec", "CostmapSpec", "SimSettings", "_JitOptions"}

#: (class, bad keyword arguments, the field the error must name)
BAD: list[tuple[type, dict[str, Any], str]] = [
    (PlannerConfig, {"epsilon": 0.5}, "epsilon"),
    (PlannerConfig, {"cost_multiplier": math.nan}, "cost_multiplier"),
    (PlannerConfig, {"unknown_cost": 253}, "unknown_cost"),
    (PlannerConfig, {"unknown_cost": 2.5}, "unknown_cost"),
    (PlannerConfig, {"goal_tolerance": -1.0}, "goal_tolerance"),
    (PlannerConfig, {"cost_model": "dijkstra"}, "cost_model"),
    (PlannerConfig, {"smooth": "yes"}, "smooth"),
    (PlannerConfig, {"epsilon": True}, "epsilon"),
    (PlannerConfig, {"bogus": 1}, "bogus"),
    (SegmentationOptions, {"avoid_margin_px": -1}, "avoid_margin_px"),
    (SegmentationOptions, {"trust_margin_px": math.inf}, "trust_margin_px"),
    (SegmentationOptions, {"min_traversable_score": 1.5}, "min_traversable_score"),
    (SegmentationOptions, {"depth_gate_m": 0.0}, "depth_gate_m"),
    (SegmentationOptions, {"depth_gate_m": "0.3"}, "depth_gate_m"),
    (SegmentationOptions, {"depth_gate_min_points": 0}, "depth_gate_min_points"),
    (SegmentationOptions, {"use_masks": "yes"}, "use_masks"),
    (DetectorNoise, {"miss": 1.5}, "miss"),
    (DetectorNoise, {"jitter": math.nan}, "jitter"),
    (DetectorNoise, {"split_min_frac": 0.0}, "split_min_frac"),
    (DetectorNoise, {"seed": -1}, "seed"),
    (DetectorNoise, {"seed": 1.5}, "seed"),
    (Ablation, {"depth_gate_m": -1.0}, "depth_gate_m"),
    (Ablation, {"masks": "yes"}, "masks"),
    (EvalOptions, {"episodes": 0}, "episodes"),
    (EvalOptions, {"episodes": 1, "seed": -1}, "seed"),
    (EvalOptions, {"episodes": 1, "noise": ()}, "noise"),
    (EvalOptions, {"episodes": 1, "noise": ("none", "none")}, "noise"),
    (EvalOptions, {"episodes": 1, "noise": ("miss=3",)}, "noise.miss"),
    (EvalOptions, {"episodes": 1, "size": "huge"}, "size"),
    (EvalOptions, {"episodes": 1, "max_steps": 0}, "max_steps"),
    (EvalOptions, {"episodes": 1, "ablation": "masks"}, "ablation"),
    (BagOptions, {"topics": {"lidar": "/scan"}}, "topics"),
    (BagOptions, {"start_s": -1.0}, "start_s"),
    (BagOptions, {"world_frame": 3}, "world_frame"),
    (ReplayConfig, {"resolution": 0.0}, "resolution"),
    (ReplayConfig, {"goal": (math.nan, 0.0)}, "goal"),
    (ReplayConfig, {"planner": {"epsilon": 2}}, "planner"),
    (ReplayConfig, {"costmap_period_s": -1.0}, "costmap_period_s"),
    (NodeParams, {"costmap_rate_hz": 0}, "costmap_rate_hz"),
    (NodeParams, {"goal": (1.0,)}, "goal"),
    (NodeParams, {"costmap": {"robot_radius": -1}}, "costmap.robot_radius"),
    (NodeParams, {"detector": "yolo"}, "detector"),
    (CostmapConfig, {"robot_radius": -1}, "robot_radius"),
    (CostmapConfig, {"obstacle_min_range": 3.0}, "obstacle_max_range"),
]


def _public_config_classes() -> set[str]:
    """Names of the classes in travnav that look like configurations (…Config, …Options,
    …Params, …Noise, Ablation), found by walking the package."""
    found: set[str] = set()
    for info in pkgutil.walk_packages(travnav.__path__, "travnav."):
        try:
            module = importlib.import_module(info.name)
        except Exception:  # an optional extra (rclpy, torch) that is not installed
            continue
        for name, obj in vars(module).items():
            if (inspect.isclass(obj) and obj.__module__ == module.__name__
                    and name.endswith(("Config", "Options", "Params", "Noise", "Ablation",
                                       "Spec", "Settings"))):
                found.add(name)
    return found


def test_every_public_config_class_is_covered() -> None:
    names = {c.__name__ for c in CONFIGS}
    missing = _public_config_classes() - names - NOT_HERE
    assert not missing, f"configuration classes without a ConfigError test: {missing}"
    assert {c for c, _, _ in BAD} == set(CONFIGS)


@pytest.mark.parametrize(("cls", "kwargs", "field"), BAD,
                         ids=[f"{c.__name__}-{f}" for c, _, f in BAD])
def test_a_bad_value_is_a_config_error_naming_class_and_field(cls: type, kwargs: dict,
                                                              field: str) -> None:
    with pytest.raises(ConfigError) as info:
        cls(**kwargs)
    err = info.value
    assert str(err).startswith(f"{cls.__name__}: field '{field}': "), str(err)
    assert err.field == field and err.source == cls.__name__
    assert "\n" not in str(err) and "pydantic" not in str(err)


@pytest.mark.parametrize("cls", list(CONFIGS), ids=lambda c: c.__name__)
def test_defaults_construct_and_positional_errors_name_the_field(cls: type) -> None:
    obj = cls(**CONFIGS[cls])
    assert obj == cls(**CONFIGS[cls])
    if dataclasses.is_dataclass(cls):
        first = dataclasses.fields(cls)[0].name
        with pytest.raises(ConfigError, match=rf"^{cls.__name__}: field '{first}'"):
            cls(object())  # a positional argument is named by its field, not an index


@pytest.mark.parametrize("cls", [c for c in CONFIGS if dataclasses.is_dataclass(c)],
                         ids=lambda c: c.__name__)
def test_replace_validates_too(cls: type) -> None:
    obj = cls(**CONFIGS[cls])
    name = dataclasses.fields(cls)[0].name
    with pytest.raises(ConfigError, match=name):
        dataclasses.replace(obj, **{name: object()})


def test_a_model_takes_keywords_only() -> None:
    with pytest.raises(ConfigError, match=r"^NodeParams: takes keyword arguments only"):
        NodeParams("map")  # type: ignore[misc]


def test_model_validate_is_converted_as_well() -> None:
    with pytest.raises(ConfigError, match=r"^NodeParams: field 'slop_s'"):
        NodeParams.model_validate({"slop_s": -1})
    with pytest.raises(ConfigError, match=r"^NodeParams: field 'slop_s'"):
        NodeParams.model_validate_json('{"slop_s": "x"}')


def test_numpy_scalars_are_their_python_values() -> None:
    assert PlannerConfig(unknown_cost=np.int64(7)).unknown_cost == 7
    assert type(PlannerConfig(unknown_cost=np.int64(7)).unknown_cost) is int
    assert SegmentationOptions(use_masks=np.bool_(True)).use_masks is True
    assert DetectorNoise(jitter=np.float32(2.0)).jitter == 2.0
    with pytest.raises(ConfigError, match="unknown_cost"):
        PlannerConfig(unknown_cost=np.int64(300))


def test_defaults_are_unchanged() -> None:
    """The conversion to pydantic kept every default (many tests depend on them)."""
    assert PlannerConfig() == PlannerConfig(2.0, False, 252, 0.0, 1.0, False, "nav2")
    s = SegmentationOptions()
    assert (s.use_masks, s.depth_gate_m, s.depth_gate_min_points, s.avoid_margin_px,
            s.trust_margin_px, s.min_traversable_score, s.rim_abstains, s.seam_gap_px) == (
        False, 0.15, 3, 2.0, 4.0, 0.5, False, 4)  # depth gate 0.3 -> 0.15 m: docs/eval.md
    p = SegmentationOptions.paper()
    assert (p.avoid_margin_px, p.trust_margin_px, p.min_traversable_score,
            p.depth_gate_m) == (0.0, 0.0, 0.0, None)
    n = DetectorNoise()
    assert (n.score, n.score_std, n.threshold, n.seed) == (0.6, 0.1, 0.35, 0)
    assert EvalOptions(episodes=1, noise=["none"]).noise == ("none",)  # a list still works
    assert BagOptions().slop_s == 0.05 and ReplayConfig().resolution == 0.05


# Values of every kind: the only outcomes allowed are an object or a ConfigError naming the
# class and a field of it.
ANY_VALUE = st.one_of(
    st.none(), st.booleans(), st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=8),
    st.binary(max_size=8), st.lists(st.integers(), max_size=3),
    st.tuples(st.floats(), st.floats()), st.dictionaries(st.text(max_size=4), st.integers(),
                                                         max_size=2),
    st.builds(object))


def _fields(cls: type) -> list[str]:
    if dataclasses.is_dataclass(cls):
        return [f.name for f in dataclasses.fields(cls)]
    return list(cls.model_fields)  # type: ignore[attr-defined]


CLASS_FIELD = st.sampled_from(list(CONFIGS)).flatmap(
    lambda c: st.tuples(st.just(c), st.sampled_from(_fields(c))))


#: Cases of the any-value property (``TRAVNAV_FUZZ_CONFIG=5000`` for a longer run).
CONFIG_CASES = int(os.environ.get("TRAVNAV_FUZZ_CONFIG", "400"))


@settings(max_examples=CONFIG_CASES, deadline=2000, derandomize=True)
@given(CLASS_FIELD, ANY_VALUE)
def test_any_value_for_any_field_is_an_object_or_a_config_error(class_field, value) -> None:
    cls, name = class_field
    kwargs = {**CONFIGS[cls], name: value}
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        try:
            cls(**kwargs)
        except ConfigError as err:
            # the field given, or the other end of a pair it breaks (min > max names max)
            assert err.source == cls.__name__ and err.field is not None, str(err)
            assert err.field.split(".")[0] in _fields(cls), str(err)
            assert str(err).startswith(f"{cls.__name__}: field {err.field!r}: ")
            assert "\n" not in str(err)


@settings(max_examples=100, deadline=2000, derandomize=True)
@given(st.sampled_from(_fields(PlannerConfig)), st.text(max_size=5))
def test_a_string_is_never_a_number_or_a_flag(name: str, text: str) -> None:
    """Strict types, as the hand-written checks were: "2" is not 2, "yes" is not True (an
    independent reference: only the one str-typed field takes text)."""
    if name == "cost_model" and text in ("nav2", "pyastar2d", "skimage"):
        return
    with pytest.raises(ConfigError, match=rf"PlannerConfig: field '{name}'"):
        PlannerConfig(**{name: text})


def test_the_converter_counts_more_errors() -> None:
    from pydantic import BaseModel, ValidationError

    class Two(BaseModel):
        a: int
        b: int

    with pytest.raises(ValidationError) as info:
        Two(a="x", b="y")  # type: ignore[arg-type]
    err = config_error_from_validation(info.value, source="Two")
    assert str(err).startswith("Two: field 'a': ") and "(and 1 more errors)" in str(err)


# ---------------------------------------------------------------- one warning format

def test_every_command_shows_a_travnav_warning_once_in_one_format() -> None:
    """A command registered on the app gets the handler from the app's callback: the same
    warning twice prints one line ``travnav CMD: warning: ...`` on stderr; an error is one
    line ``travnav CMD: error: ...``."""
    from travnav.cli._output import fail

    @app.command("warn-twice")
    def _warn_twice(bad: bool = False) -> None:
        for _ in range(2):
            warnings.warn("s.yaml: field 'x': looks wrong\n  (see docs)", TravnavWarning,
                          stacklevel=1)
        warnings.warn("another one", TravnavWarning, stacklevel=1)
        if bad:
            raise fail("warn-twice", ConfigError("must be > 0", source="s.yaml", field="y",
                                                 value=-1))

    try:
        r = runner.invoke(app, ["warn-twice"])
        assert r.exit_code == 0, r.output
        assert r.stderr.splitlines() == [
            "travnav warn-twice: warning: s.yaml: field 'x': looks wrong (see docs)",
            "travnav warn-twice: warning: another one"]
        r = runner.invoke(app, ["warn-twice", "--bad"])  # a second run in one process
        assert r.exit_code == 1
        assert r.stderr.splitlines()[0].startswith("travnav warn-twice: warning: s.yaml")
        assert r.stderr.splitlines()[-1] == \
            "travnav warn-twice: error: s.yaml: field 'y': must be > 0 (got -1)"
    finally:
        app.registered_commands[:] = [c for c in app.registered_commands
                                      if c.name != "warn-twice"]
    with warnings.catch_warnings(record=True) as seen:  # the handler is gone after the run
        warnings.simplefilter("always")
        warnings.warn("after", TravnavWarning, stacklevel=1)
    assert len(seen) == 1


@pytest.mark.parametrize(("args", "line"), [
    (["run", "x.yaml", "--max-steps", "0"],
     "travnav run: error: Invalid value for '--max-steps': "),
    (["bag", "x.mcap", "--slop", "abc"], "travnav bag: error: Invalid value for '--slop': "),
    (["plan", "--map", "m.yaml"], "travnav plan: error: Missing option '--start' "),
    (["eval", "--out", "o", "--episodes", "0"], "travnav eval: error: Invalid value for "),
    (["parse", "--bogus"], "travnav parse: error: No such option: --bogus "),
    (["frobnicate"], "travnav: error: No such command 'frobnicate' "),
])
def test_a_usage_error_is_bad_input_in_one_line(args: list[str], line: str) -> None:
    """Exit 1 with one line on stderr for every command: click's exit 2 would read as
    "no path" (plan) or "no usable frame" (bag)."""
    r = runner.invoke(app, args)
    assert r.exit_code == 1, r.output
    assert len(r.stderr.splitlines()) == 1 and r.stderr.startswith(line), r.stderr
    assert r.stderr.rstrip().endswith("--help')") and r.stdout == ""


@pytest.mark.parametrize(("args", "line"), [
    (["ros", "--duration", "nan"], "travnav ros: error: --duration must be a number of seconds"),
    (["sim-ros", "lab_curtain_1", "--step-timeout", "nan"],
     "travnav sim-ros: error: --step-timeout must be a number of seconds"),
    (["sim-ros", "lab_curtain_1", "--wait-node", "-1"],
     "travnav sim-ros: error: --wait-node must be a number of seconds"),
    (["sim-ros", "lab_curtain_1", "--max-steps", "0"],
     "travnav sim-ros: error: --max-steps must be in [1, 100000]"),
])
def test_ros_time_options_are_checked_before_ros(args: list[str], line: str) -> None:
    """A NaN timeout would never fire: refused before rclpy is imported or a node waited for."""
    r = runner.invoke(app, args)
    assert r.exit_code == 1 and r.stderr.startswith(line), r.output


def _noisy_scenario(tmp_path: Path) -> Path:
    import yaml

    from travnav.sim.scenario import scenario_path

    d = yaml.safe_load(scenario_path("lab_curtain_1").read_text())
    d["sensors"]["lidar"]["noise_std"] = 0.5
    f = tmp_path / "noisy.yaml"
    f.write_text(yaml.safe_dump(d))
    return f


def test_sim_ros_shows_the_scenario_warning_in_the_shared_format(tmp_path: Path) -> None:
    f = _noisy_scenario(tmp_path)
    r = runner.invoke(app, ["sim-ros", str(f), "--params-out", str(tmp_path / "p.yaml")])
    assert r.exit_code == 0, r.output
    lines = [x for x in r.stderr.splitlines() if "warning" in x]
    assert len(lines) == 1 and lines[0].startswith(
        f"travnav sim-ros: warning: {f}: field 'sensors.lidar.noise_std': ")


def test_eval_and_bag_errors_are_one_line_on_stderr(tmp_path: Path) -> None:
    r = runner.invoke(app, ["eval", "--out", str(tmp_path / "e"), "--episodes", "1",
                            "--noise", "miss=3"])
    assert r.exit_code == 1 and r.stdout == ""
    assert r.stderr.strip() == ("travnav eval: error: EvalOptions: field 'noise.miss': "
                                "detector noise 'miss=3': must be a probability in [0, 1] "
                                "(got 3.0)")
    r = runner.invoke(app, ["eval", "--out", str(tmp_path / "e"), "--episodes", "1",
                            "--workers", "1000000"])
    assert r.exit_code == 1 and r.stderr.startswith("travnav eval: error: --workers 1000000: ")
    assert not (tmp_path / "e").exists()  # refused before any work
    bag = tmp_path / "x.mcap"
    bag.write_bytes(b"")
    r = runner.invoke(app, ["bag", str(bag), "--robot-radius", "-1"])
    assert r.exit_code == 1
    assert r.stderr.strip() == ("travnav bag: error: CostmapConfig: field 'robot_radius': "
                                "Input should be greater than or equal to 0 (got -1.0)")


def test_ros_params_file_is_read_through_the_bounded_reader(tmp_path: Path) -> None:
    f = tmp_path / "p.yaml"
    f.write_bytes(b"travnav:\n  ros__parameters:\n    instruction: caf\xe9\n")
    r = runner.invoke(app, ["ros", "--params", str(f)])
    assert r.exit_code == 1 and "not UTF-8" in r.stderr and "Traceback" not in r.output
    f.write_text("travnav:\n  ros__parameters:\n    slop_s: 0.1\n    slop_s: 0.2\n")
    r = runner.invoke(app, ["ros", "--params", str(f)])
    assert r.exit_code == 1 and "duplicate key" in r.stderr, r.stderr
    f.write_text("travnav:\n  ros__parameters:\n    costmap:\n      robot_radius: -1\n")
    r = runner.invoke(app, ["ros", "--params", str(f)])
    assert r.exit_code == 1
    assert f"{f}: field 'costmap.robot_radius'" in r.stderr
