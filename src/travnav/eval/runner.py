"""Run a benchmark suite: episodes generated, run in both modes at each noise level, and
scored against the ground truth, on Ray tasks, a local process pool or in this process.

Every episode is a pure function of (suite seed, episode index, options): its world, its
instruction, the LiDAR's and the detector's noise seeds all derive from them, so a suite's
results are the same whatever the number of workers or the order they finish in (timings
aside). Workers pin numba to one thread (several workers share the cores; its ``prange`` loops
have no reductions, so the thread count does not change a result either) and the JIT cache
is warmed once in the driver before the fan-out, so workers load compiled code from disk.
"""

from __future__ import annotations

import json
import math
import os
import sys
import tempfile
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, Literal

from pydantic import field_validator

from travnav.errors import BackendError, ConfigError, InputError, config_dataclass
from travnav.eval.generator import Size, derived_seed

if TYPE_CHECKING:
    from travnav.costmap import CostmapConfig
    from travnav.sim.scenario import SimSettings

Executor = Literal["auto", "ray", "pool", "serial"]
MODES = ("baseline", "action_aware")

#: Environment every worker gets: one numba / BLAS thread each.
WORKER_ENV = {"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
              "MKL_NUM_THREADS": "1"}


@config_dataclass
class Ablation:
    """Pipeline options an ablation turns away from the defaults, each an existing knob:
    ``masks`` (the simulated detector's pixel masks; the default is boxes only, as Grounding
    DINO), ``gates`` (the segmentation's safety margins and score gate; False = the paper's
    rule as given), ``avoid`` (the always-avoid prompts, person and chair), ``depth_gate_m``
    (the segmentation's depth gate: None = its default, 0 = off), ``paper_evidence`` (the
    action-aware layer's one-frame rule instead of evidence over time), ``thickness`` (False:
    ``traversable_depth_m`` 0, only the hit cells are cleared), ``rim_abstains`` (the
    segmentation's ``rim_abstains``: the trust margin outside a traversable box abstains),
    ``seam_gap`` (False: ``seam_gap_px`` 0, only touching boxes of a landmark are joined),
    ``weak_undetected`` (False: an undetected hit weighs as a condemnation,
    ``evidence_undetected_hit = evidence_untraversable_hit``), ``gap_abstains`` (False: the
    segmentation's ``gap_abstains`` off, a gap between two boxes of a landmark is
    undetected), ``observe`` (True: ``sim.observe_steps`` 4 where a scenario has 0, the
    robot stops to look at a landmark it explored up to; off by default), ``dwell`` (True:
    ``sim.dwell_steps`` 3 where a scenario has 0, with no path the robot senses again while a
    view of a traversable landmark still adds evidence), ``retries`` (False:
    ``sim.recovery_retries`` 0, the recovery sequence runs once before giving up), ``hold``
    (False: ``sim.hold_steps`` 0, a lost path starts the recovery at once)."""

    masks: bool = False
    gates: bool = True
    avoid: bool = True
    depth_gate_m: float | None = None
    paper_evidence: bool = False
    thickness: bool = True
    rim_abstains: bool = False
    seam_gap: bool = True
    weak_undetected: bool = True
    gap_abstains: bool = True
    observe: bool = False
    dwell: bool = False
    retries: bool = True
    hold: bool = True

    @field_validator("depth_gate_m")
    @classmethod
    def _gate(cls, v: float | None) -> float | None:
        if v is not None and not (math.isfinite(v) and v >= 0):
            raise ValueError("must be None, 0 (off) or a finite number of metres > 0")
        return v

    TOKENS = ("default", "masks", "no-gates", "no-avoid", "depth-gate=M", "no-depth-gate",
              "paper-evidence", "no-thickness", "rim-abstain", "no-seam-gap",
              "condemn-undetected", "no-gap-abstain", "observe", "dwell", "no-retries", "no-hold")
    _FLAGS: ClassVar[dict[str, tuple[str, Any]]] = {
        "masks": ("masks", True), "no-gates": ("gates", False), "no-avoid": ("avoid", False),
        "no-depth-gate": ("depth_gate_m", 0.0), "paper-evidence": ("paper_evidence", True),
        "no-thickness": ("thickness", False), "rim-abstain": ("rim_abstains", True),
        "no-seam-gap": ("seam_gap", False), "condemn-undetected": ("weak_undetected", False),
        "no-gap-abstain": ("gap_abstains", False), "observe": ("observe", True),
        "dwell": ("dwell", True), "no-retries": ("retries", False),
        "no-hold": ("hold", False)}

    @classmethod
    def parse(cls, tokens: Sequence[str]) -> Ablation:
        """From ``--ablation`` tokens (see :attr:`TOKENS`); unknown ones are an InputError."""
        kw: dict[str, Any] = {}
        for raw in tokens:
            for tok in (t.strip() for t in raw.split(",")):
                key, _, val = tok.partition("=")
                if tok in ("default", ""):
                    continue
                if tok in cls._FLAGS:
                    name, value = cls._FLAGS[tok]
                    kw[name] = value
                    continue
                if key != "depth-gate" or not val:
                    raise InputError(f"--ablation: unknown option {tok!r}; expected some "
                                     f"of {', '.join(cls.TOKENS)}")
                try:
                    kw["depth_gate_m"] = float(val)
                    if not (math.isfinite(kw["depth_gate_m"]) and kw["depth_gate_m"] > 0):
                        raise ValueError
                except ValueError:
                    raise InputError(f"--ablation: {key} needs a positive number, got "
                                     f"{val!r}") from None
        return cls(**kw)

    def label(self) -> str:
        parts = ["masks"] if self.masks else []
        parts += [] if self.gates else ["no-gates"]
        parts += [] if self.avoid else ["no-avoid"]
        if self.depth_gate_m == 0:
            parts.append("no-depth-gate")
        elif self.depth_gate_m is not None:
            parts.append(f"depth-gate={self.depth_gate_m!r}")
        parts += ["paper-evidence"] if self.paper_evidence else []
        parts += [] if self.thickness else ["no-thickness"]
        parts += ["rim-abstain"] if self.rim_abstains else []
        parts += [] if self.seam_gap else ["no-seam-gap"]
        parts += [] if self.weak_undetected else ["condemn-undetected"]
        parts += [] if self.gap_abstains else ["no-gap-abstain"]
        parts += ["observe"] if self.observe else []
        parts += ["dwell"] if self.dwell else []
        parts += [] if self.retries else ["no-retries"]
        parts += [] if self.hold else ["no-hold"]
        return ",".join(parts) or "default"

    def segmentation(self):  # -> SegmentationOptions (imported lazily: workers import late)
        from travnav.segmentation import SegmentationOptions

        kw: dict[str, Any] = {"use_masks": self.masks, "rim_abstains": self.rim_abstains,
                              "gap_abstains": self.gap_abstains}
        if not self.seam_gap:
            kw["seam_gap_px"] = 0
        if self.depth_gate_m is not None:
            kw["depth_gate_m"] = self.depth_gate_m or None
        if self.gates:
            return SegmentationOptions(**kw)
        del kw["gap_abstains"]  # the paper's rule has no abstentions
        return SegmentationOptions.paper(**kw)

    def costmap(self, config: CostmapConfig) -> CostmapConfig:
        """``config`` with this ablation's costmap knobs."""
        update: dict[str, Any] = {}
        if self.paper_evidence:
            update.update(config.PAPER_EVIDENCE)
        if not self.thickness:
            update["traversable_depth_m"] = 0.0
        if not self.weak_undetected:
            update["evidence_undetected_hit"] = update.get(
                "evidence_untraversable_hit", config.evidence_untraversable_hit)
        return config.model_copy(update=update) if update else config

    def sim(self, settings: SimSettings) -> SimSettings:
        """A scenario's ``sim`` settings with this ablation's loop knobs."""
        update: dict[str, Any] = {}
        if self.observe and settings.observe_steps == 0:
            update["observe_steps"] = 4
        if self.dwell and settings.dwell_steps == 0:
            update["dwell_steps"] = 3
        if not self.retries:
            update["recovery_retries"] = 0
        if not self.hold:
            update["hold_steps"] = 0
        return settings.model_copy(update=update) if update else settings

    def run_flags(self) -> list[str] | None:
        """``travnav run`` flags that reproduce this ablation, or None if it has none."""
        if (not self.gates or self.depth_gate_m is not None or self.paper_evidence
                or not self.thickness or self.rim_abstains or not self.seam_gap
                or not self.weak_undetected or not self.gap_abstains or self.observe or self.dwell
                or not self.retries or not self.hold):
            return None
        return (["--masks"] if self.masks else []) + ([] if self.avoid else ["--avoid", "''"])


@config_dataclass
class EvalOptions:
    """A suite: ``episodes`` from ``seed``, each at every ``noise`` spec (DetectorNoise
    syntax; the per-episode seed is derived), with ``ablation``, ``parser`` backend, world
    ``size`` and an optional ``max_steps`` cap on every episode's own budget."""

    episodes: int
    seed: int = 0
    noise: tuple[str, ...] = field(default=("none",), metadata={"strict": False})  # a list too
    ablation: Ablation = field(default_factory=Ablation)
    parser: str = "rules"
    size: Size = "default"
    max_steps: int | None = None

    @field_validator("episodes", "max_steps")
    @classmethod
    def _positive(cls, v: int | None) -> int | None:
        if v is not None and v < 1:
            raise ValueError("must be >= 1")
        return v

    @field_validator("seed")
    @classmethod
    def _seed(cls, v: int) -> int:
        if v < 0:
            raise ValueError("must be >= 0")
        return v

    @field_validator("parser")
    @classmethod
    def _parser(cls, v: str) -> str:
        from travnav.instruction import BACKENDS

        if v not in BACKENDS:
            raise ValueError(f"unknown instruction backend, expected one of {BACKENDS}")
        return v

    @field_validator("noise")
    @classmethod
    def _noise(cls, specs: tuple[str, ...]) -> tuple[str, ...]:
        from travnav.perception.sim_detector import DetectorNoise

        if not specs:
            raise ValueError("at least one --noise spec is needed")
        for spec in specs:
            DetectorNoise.parse(spec)  # a TravnavError naming the spec, key and value
        if len(set(specs)) != len(specs):
            raise ValueError(f"--noise specs repeat: {list(specs)}")
        return specs

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["noise"] = list(self.noise)
        d["ablation"] = {**asdict(self.ablation), "label": self.ablation.label()}
        return d


def noise_text(noise) -> str:
    """A DetectorNoise as the spec ``--detector-noise`` reads (its non-default fields)."""
    from travnav.perception.sim_detector import DetectorNoise

    default = DetectorNoise()
    parts = [f"{f.name}={getattr(noise, f.name)}" for f in fields(DetectorNoise)
             if getattr(noise, f.name) != getattr(default, f.name)]
    return ",".join(parts) or "none"


def pin_threads() -> None:
    """One numba thread in this worker. The variables are set only where numba is not yet
    imported: numba re-reads NUMBA_NUM_THREADS when it compiles and refuses a value that
    differs from the thread pool it launched, so a process must get it at start (a pool's
    workers inherit it, Ray's get it from the runtime environment); ``set_num_threads``
    covers the rest."""
    if "numba" not in sys.modules:
        os.environ.update(WORKER_ENV)
    import numba

    numba.set_num_threads(1)


@contextmanager
def worker_environment() -> Iterator[None]:
    """WORKER_ENV in this process's environment while workers are spawned (they inherit
    it), restored after, so this process's own numba never sees a changed value."""
    old = {k: os.environ.get(k) for k in WORKER_ENV}
    os.environ.update(WORKER_ENV)
    try:
        yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def worker_threads() -> tuple[int, int]:
    """(numba's configured thread count, its current one) in this process: a probe."""
    pin_threads()
    import numba
    from numba.core import config

    # the config's attributes are set at run time (mypy cannot see them)
    return int(getattr(config, "NUMBA_NUM_THREADS")), int(numba.get_num_threads())  # noqa: B009


def process_pool(workers: int):  # -> concurrent.futures.ProcessPoolExecutor, started
    """A spawn-context pool whose ``workers`` processes are all started now, inside
    :func:`worker_environment`, each with one numba thread."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    with worker_environment():
        pool = ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"),
                                   initializer=pin_threads)
        # start every process while the variables are set (3.11 spawns on submit)
        for f in [pool.submit(os.getpid) for _ in range(workers)]:
            f.result()
    return pool


def warm_up() -> float:
    """Compile (or load) every numba kernel an episode uses, once, in this process, so the
    on-disk JIT cache is filled before workers start: a shipped scenario the action-aware run
    finds a path in within a few steps (the planner's path reconstruction included), and a
    generated episode. Returns seconds taken."""
    t = time.perf_counter()
    from travnav.eval.generator import generate_episode
    from travnav.sim.loop import parse_instruction_text, run_scenario, sim_detector
    from travnav.sim.scenario import load_scenario, scenario_path

    for sc in (load_scenario(scenario_path("lab_curtain_1")),
               generate_episode(0, 0, "small").scenario):
        run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                     detector=sim_detector(sc), max_steps=6)
    return time.perf_counter() - t


def run_episode(options: EvalOptions, index: int) -> dict[str, Any]:
    """Generate, run and score episode ``index``: {"index", "records" (one per noise spec),
    "files" (the scenario YAML and its map files, name -> bytes)}. Errors inside an episode
    become a record with an "error" field, so one bad episode does not lose a suite."""
    pin_threads()
    with tempfile.TemporaryDirectory(prefix="travnav-eval-") as tmp:
        folder = Path(tmp)
        try:
            records = _episode_records(options, index, folder)
        except Exception as exc:  # record it with the episode; the suite goes on
            records = [{"index": index, "seed": options.seed, "noise": spec,
                        "error": f"{type(exc).__name__}: {exc}",
                        "traceback": traceback.format_exc(limit=6)} for spec in options.noise]
        files = {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}
    return {"index": index, "records": records, "files": files}


def _episode_records(options: EvalOptions, index: int, folder: Path) -> list[dict[str, Any]]:
    from travnav.eval.generator import generate_episode, write_episode
    from travnav.eval.ground_truth import ground_truth
    from travnav.eval.instructions import allowed_indices
    from travnav.eval.metrics import parse_allows, run_metrics
    from travnav.instruction import get_parser
    from travnav.instruction.types import DEFAULT_AVOID
    from travnav.perception.sim_detector import DetectorNoise
    from travnav.sim.loop import costmap_config, run_scenario, sim_detector
    from travnav.sim.scenario import load_scenario

    ep = generate_episode(options.seed, index, options.size, map_dir=folder)
    path = write_episode(ep, folder)
    sc = load_scenario(path)  # exactly what `travnav run FILE` reads
    sim = options.ablation.sim(sc.sim)
    if sim is not sc.sim:
        sc = sc.model_copy(update={"sim": sim})
    gt = ground_truth(sc, allowed_indices(ep.plan, ep.data["objects"])).to_dict()
    ab = options.ablation
    parse = get_parser(options.parser).parse(sc.instruction)
    if ab.avoid:
        parse = parse.with_avoid(DEFAULT_AVOID)
    seg = ab.segmentation()
    budget = sc.sim.max_steps if options.max_steps is None else min(options.max_steps,
                                                                      sc.sim.max_steps)
    det_seed = derived_seed(options.seed, index, 1)
    landmarks = [lm.to_dict() for lm in parse.landmarks]
    records = []
    for spec in options.noise:
        noise = replace(DetectorNoise.parse(spec), seed=det_seed)
        runs = {}
        for mode in MODES:
            cm = ab.costmap(costmap_config(sc, mode == "action_aware"))
            run = run_scenario(sc, mode, parse, detector=sim_detector(sc, noise, masks=ab.masks),
                               max_steps=budget, segmentation_options=seg, costmap=cm)
            runs[mode] = run_metrics(sc, run, gt)
        flags = ab.run_flags()
        rel = f"scenarios/{path.name}"
        rerun = None
        if flags is not None and options.parser == "rules":
            rerun = " ".join(["travnav", "run", rel, "--detector-noise", f"'{noise_text(noise)}'",
                              *(["--max-steps", str(budget)] if budget != sc.sim.max_steps
                                else []), *flags])
        records.append({
            "index": index, "seed": options.seed, "noise": spec,
            "detector_noise": noise_text(noise), "scenario_file": rel, "rerun": rerun,
            "instruction": sc.instruction,
            "parse": landmarks,
            "parse_ok": parse_allows(sc, landmarks) == gt["allowed_soft"],
            "gt": gt, "meta": ep.meta(), "runs": runs})
    return records


def _check_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise ConfigError("Ray is not installed: pip install 'travnav[eval]', or use "
                          "--executor pool", field="--executor", value="ray") from None
    return ray


#: Ray's single-machine mode (the one it uses on macOS and Windows): its node address is the
#: loopback one, so the GCS, raylet, object manager and workers listen on 127.0.0.1 only.
#: ``_node_ip_address="127.0.0.1"`` alone is not enough: ray.init turns a loopback address
#: into the machine's routable one (services.resolve_ip_for_localhost).
_RAY_SINGLE_MACHINE = "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"


def init_local_ray(workers: int) -> Any:
    """Start a local Ray instance with ``workers`` CPUs bound to 127.0.0.1, no dashboard;
    refuses (shuts it down, BackendError) if Ray reports another node address."""
    os.environ[_RAY_SINGLE_MACHINE] = "0"  # read when ray is imported, by every ray process
    ray = _check_ray()
    try:  # ray imported before the variable was set: its constant is read at call time
        from ray._private import ray_constants

        ray_constants.ENABLE_RAY_CLUSTER = False
    except (ImportError, AttributeError):  # a future layout: the address check below decides
        pass
    ray.init(num_cpus=workers, _node_ip_address="127.0.0.1", include_dashboard=False,
             runtime_env={"env_vars": dict(WORKER_ENV)}, log_to_driver=False)
    ip = ray.util.get_node_ip_address()
    if ip not in ("127.0.0.1", "::1", "localhost"):
        ray.shutdown()
        raise BackendError(f"the local Ray instance came up on {ip}, not 127.0.0.1; refusing "
                           f"to run with services on another interface (use --executor pool)")
    return ray


def _iter_ray(options: EvalOptions, workers: int, address: str | None) -> Iterator[dict]:
    ray = _check_ray()
    started = not ray.is_initialized()
    if started:
        if address:
            ray.init(address=address, runtime_env={"env_vars": dict(WORKER_ENV)},
                     log_to_driver=False)
        else:
            ray = init_local_ray(workers)
    try:
        task = ray.remote(num_cpus=1, max_retries=0)(run_episode)
        pending = [task.remote(options, i) for i in range(options.episodes)]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield ray.get(done[0])
    finally:
        if started:
            ray.shutdown()


def _iter_pool(options: EvalOptions, workers: int) -> Iterator[dict]:
    from concurrent.futures import as_completed

    with process_pool(workers) as pool:
        futs = [pool.submit(run_episode, options, i) for i in range(options.episodes)]
        for f in as_completed(futs):
            yield f.result()


def _iter_serial(options: EvalOptions) -> Iterator[dict]:
    import numba

    before = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        for i in range(options.episodes):
            yield run_episode(options, i)
    finally:
        numba.set_num_threads(before)


def choose_executor(executor: Executor, workers: int, address: str | None) -> str:
    """"auto": Ray when an address is given or Ray is installed and workers > 1, a process
    pool when workers > 1 without Ray, else this process."""
    if workers < 1:
        raise InputError(f"--workers must be >= 1, got {workers}")
    if address and executor not in ("auto", "ray"):
        raise InputError(f"--ray-address needs the ray executor, not {executor!r}")
    if executor != "auto":
        return executor
    if address:
        return "ray"
    if workers == 1:
        return "serial"
    try:
        import ray  # noqa: F401
    except ImportError:
        return "pool"
    return "ray"


@dataclass
class SuiteResult:
    """What a suite produced: the records (sorted by episode, then noise), timing."""

    records: list[dict[str, Any]]
    executor: str
    workers: int
    wall_s: float
    warm_up_s: float

    @property
    def episodes_per_s(self) -> float:
        n = len({r["index"] for r in self.records})
        return n / self.wall_s if self.wall_s > 0 else math.inf


def run_suite(options: EvalOptions, out: Path, *, workers: int = 1,
              executor: Executor = "auto", ray_address: str | None = None,
              on_done: Callable[[int, int], None] | None = None) -> SuiteResult:
    """Run every episode, writing each one's scenario files to ``out/scenarios`` as it
    finishes; ``on_done(done, total)`` after each. The episodes.jsonl, summary and plots are
    :func:`travnav.eval.report.write_outputs`'s."""
    kind = choose_executor(executor, workers, ray_address)
    scen = out / "scenarios"
    scen.mkdir(parents=True, exist_ok=True)
    warm = warm_up()
    t0 = time.perf_counter()
    if kind == "ray":
        it = _iter_ray(options, workers, ray_address)
    elif kind == "pool":
        it = _iter_pool(options, workers)
    else:
        it = _iter_serial(options)
    records: list[dict[str, Any]] = []
    # records as they arrive, unsorted: a long suite stopped early keeps what it ran
    partial = out / "episodes.partial.jsonl"
    with partial.open("w", encoding="utf-8") as log:
        for done, res in enumerate(it, start=1):
            for name, data in res["files"].items():
                (scen / name).write_bytes(data)
            records.extend(res["records"])
            for r in res["records"]:
                log.write(json.dumps(r, sort_keys=True) + "\n")
            log.flush()
            if on_done is not None:
                on_done(done, options.episodes)
    wall = time.perf_counter() - t0
    order = {s: k for k, s in enumerate(options.noise)}
    records.sort(key=lambda r: (r["index"], order[r["noise"]]))
    return SuiteResult(records, kind, workers, wall, warm)


def write_jsonl(path: Path, records: Sequence[dict[str, Any]]) -> None:
    with path.open("w", encoding="utf-8") as f:
        for r in records:
            f.write(json.dumps(r, sort_keys=True) + "\n")
