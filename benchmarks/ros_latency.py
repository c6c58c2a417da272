"""travnav ros over real ROS 2 topics: latency from a scan's publication to the outputs that
include it, and the scan rate the node keeps up with, beside the in-process navigator's rate
on the same frames, in the same run.

    python benchmarks/ros_latency.py [--frames N] [--scenario NAME] [--rates 5,10,20,40]

Frames: the scenario's robot driving along its start heading, sensed by the simulator with
the benchmark sensors of bag_replay.py (720-beam scan, 640x480 rgb8 image), with the
simulated detector's boxes on /detections; all messages are made and serialised before any
timing. The node runs as its own process (``travnav ros``) with shared-memory transport in a
private domain (as the tests); the publisher is this process.

- latency: one frame at a time (the next only after the answer): publication of the scan
  -> the node's plan status for that stamp (after costmap update and A*), and -> the
  /travnav/costmap that includes it (costmap_rate_hz 50, so <= 20 ms of timer wait);
- sustained rate: frames published at a fixed rate for ``--seconds``; processed = frames the
  node answered; it keeps up while processed/published >= 0.95;
- references: the node's logic without DDS (NodeCore fed the same messages as objects) and
  the in-process Navigator (assemble + process + plan) on the same frames.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from travnav.io import msgs
from travnav.io.typestore import typestore


def _scenario(name: str):
    from _sensors import benchmark_scenario  # benchmarks/ is on sys.path when run as a script

    return benchmark_scenario(name)


def _frames(sc, n: int, dt_ns: int):
    """n steps of messages (rosbags objects), the robot moving 2 cm per step."""
    from travnav.instruction import parse_instruction
    from travnav.sim.loop import sim_detector
    from travnav.sim.sensors import SimSensors
    from travnav.sim.world import SimWorld

    parse = parse_instruction(sc.instruction)
    prompts = [lm.name for lm in parse.landmarks]
    det = sim_detector(sc, masks=False)
    out = []
    with SimWorld(sc) as world:
        sensors = SimSensors(world)
        static = sensors.static_tf(0)
        x0, y0, yaw = sc.robot.start.x, sc.robot.start.y, sc.robot.start.yaw
        for i in range(n):
            k = i % 50  # back and forth over 1 m, so a long run stays in the room
            s = (k if (i // 50) % 2 == 0 else 50 - k) * 0.02
            pose = (x0 + s * np.cos(yaw), y0 + s * np.sin(yaw), yaw)
            m = sensors.sense(pose, (i + 1) * dt_ns)
            det.observe(m.render.rgb, m.render.object_ids)
            dets = msgs.detections_to_msg(det.detect(m.render.rgb, prompts), m.stamp_ns,
                                          m.image.header.frame_id)
            out.append((m, dets))
    return static, out


def _in_process(sc, static, frames) -> float:
    """Frames per second of FrameAssembler + Navigator.process + plan on the same frames."""
    from travnav.costmap import LayeredCostmap
    from travnav.instruction import get_parser
    from travnav.io.assemble import FrameAssembler
    from travnav.navigator import Navigator
    from travnav.planning import PlannerConfig
    from travnav.sim.loop import costmap_config
    from travnav.sim.static_map import static_map_for

    nav = Navigator(LayeredCostmap(static_map_for(sc), costmap_config(sc, True)),
                    parser=get_parser("rules"),
                    planner=PlannerConfig(goal_tolerance=sc.goal.tolerance))
    nav.instruct(sc.instruction)
    asm = FrameAssembler()
    asm.tf.add_tf_message(static, static=True)
    goal = (sc.goal.x, sc.goal.y)
    t0 = time.perf_counter()
    for m, dets in frames:
        asm.tf.add_tf_message(m.tf, static=False)
        asm.set_camera_info(m.camera_info)
        frame = asm.frame(m.scan, m.image, msgs.detections_from_msg(dets))
        nav.process(frame)
        T = frame.T_world_lidar
        nav.plan((T[0, 3], T[1, 3]), goal)
    return len(frames) / (time.perf_counter() - t0)


def _core_only(sc, static, frames) -> float:
    """Frames per second of the node's logic without DDS: NodeCore fed the same messages as
    objects (the worker thread, pairing, waits; plan and status built, not sent)."""
    from travnav.ros.core import NodeCore
    from travnav.ros.params import from_flat
    from travnav.ros.sim_bridge import scenario_params
    from travnav.sim.static_map import static_map_for

    core = NodeCore(from_flat({**scenario_params(sc), "goal": [sc.goal.x, sc.goal.y],
                               "frame_queue_size": 10_000}),
                    lambda name, msg: None, lambda level, text: None,
                    has_subscribers=lambda name: False)  # as in the node run: nobody listens
    core.set_static_map(static_map_for(sc))
    core.on_instruction(typestore().types["std_msgs/msg/String"](data=sc.instruction))
    core.on_tf(static, static=True)
    core.start()
    t0 = time.perf_counter()
    for m, dets in frames:
        core.on_tf(m.tf, static=False)
        core.on_camera_info(m.camera_info)
        core.on_detections(dets)
        core.on_scan(m.scan)
        core.on_image(m.image)
    while not core.idle():
        time.sleep(0.001)
    fps = core.counts["frames"] / (time.perf_counter() - t0)
    core.close()
    return fps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--scenario", default="hospital_ward")
    ap.add_argument("--rates", default="5,10,20,40,80")
    ap.add_argument("--seconds", type=float, default=4.0)
    args = ap.parse_args()

    from travnav.ros.params import params_yaml
    from travnav.ros.sim_bridge import scenario_params
    from travnav.ros.testing import NodeProcess, Probe, random_domain, safe_env, travnav_command
    from travnav.sim.static_map import static_map_for

    sc = _scenario(args.scenario)
    dt_ns = 100_000_000  # stamps 0.1 s apart (slop_s 0.05 pairs scan and image exactly)
    print(f"making {args.frames} frames of {sc.name} (720 beams, 640x480) ...", flush=True)
    static, frames = _frames(sc, args.frames, dt_ns)
    store = typestore()

    def raw(msg) -> bytes:
        return bytes(store.serialize_cdr(msg, msg.__msgtype__))

    serial = [(raw(m.tf), raw(m.camera_info), raw(d), raw(m.scan), raw(m.image), m.stamp_ns)
              for m, d in frames]
    ref_fps = _in_process(sc, static, frames)
    core_fps = _core_only(sc, static, frames)

    domain = random_domain()
    os.environ.update(safe_env(domain, {}))
    tmp = Path(tempfile.mkdtemp(prefix="ros_latency-"))
    params = tmp / "params.yaml"
    params.write_text(params_yaml({**scenario_params(sc), "costmap_rate_hz": 50.0,
                                   "stats_rate_hz": 5.0, "detections_timeout_s": 1.0,
                                   "tf_timeout_s": 1.0, "frame_queue_size": 8,
                                   "goal": [sc.goal.x, sc.goal.y]}))
    node = NodeProcess(travnav_command("ros", "--params", str(params)), dict(os.environ),
                       tmp / "node.log")
    results: dict = {"scenario": sc.name, "frames": len(frames),
                     "in_process_fps": round(ref_fps, 1),
                     "node_core_without_dds_fps": round(core_fps, 1)}
    try:
        with Probe(domain) as probe:
            answered: dict[int, float] = {}
            grid_at: dict[int, float] = {}
            st_box = probe.subscribe("/travnav/plan_status", "std_msgs/msg/String")
            gr_box = probe.subscribe("/travnav/costmap", "nav_msgs/msg/OccupancyGrid",
                                     "latched")
            stats = probe.subscribe("/travnav/stats", "std_msgs/msg/String")

            def harvest() -> None:
                now = time.perf_counter()
                with probe.cond:
                    st, st_box[:] = list(st_box), []
                    gr, gr_box[:] = list(gr_box), []
                for s in st:
                    answered.setdefault(int(json.loads(s.data)["stamp_ns"]), now)
                for g in gr:
                    grid_at.setdefault(msgs.stamp_to_ns(g.header.stamp), now)

            topics = [("/tf", "tf2_msgs/msg/TFMessage", "tf"),
                      ("/camera/color/camera_info", "sensor_msgs/msg/CameraInfo", "reliable"),
                      ("/detections", "vision_msgs/msg/Detection2DArray", "deep"),
                      ("/scan", "sensor_msgs/msg/LaserScan", "reliable"),
                      ("/camera/color/image_raw", "sensor_msgs/msg/Image", "reliable")]
            pubs = [probe.publisher(t, ty, q) for t, ty, q in topics]
            tf_static = probe.publisher("/tf_static", "tf2_msgs/msg/TFMessage", "tf_static")
            map_pub = probe.publisher("/map", "nav_msgs/msg/OccupancyGrid", "latched")
            probe.wait_subscribers([(t, ty) for t, ty, _q in topics], 60.0)
            probe.wait_subscribers([("/tf_static", "tf2_msgs/msg/TFMessage"),
                                    ("/map", "nav_msgs/msg/OccupancyGrid")], 10.0)
            time.sleep(1.0)
            tf_static.publish(raw(static))
            map_pub.publish(raw(msgs.costmap_to_occupancy_grid(static_map_for(sc), 0)))
            probe.publisher("/travnav/instruction", "std_msgs/msg/String").publish(
                raw(store.types["std_msgs/msg/String"](data=sc.instruction)))
            time.sleep(1.0)

            def send(i: int) -> tuple[int, float]:
                parts = serial[i]
                for pub, data in zip(pubs, parts[:5], strict=True):
                    pub.publish(data)
                return parts[5], time.perf_counter()

            # latency: one frame at a time
            n_lat = min(60, len(serial))
            lat_plan, lat_grid = [], []
            for i in range(n_lat):
                stamp, t_pub = send(i)
                deadline = time.perf_counter() + 5.0
                while time.perf_counter() < deadline and (stamp not in answered
                                                          or stamp not in grid_at):
                    time.sleep(0.0005)
                    harvest()
                if stamp in answered:
                    lat_plan.append(answered[stamp] - t_pub)
                if stamp in grid_at:
                    lat_grid.append(grid_at[stamp] - t_pub)
            results["latency_ms"] = {
                "scan_to_plan_status": _pct(lat_plan), "scan_to_costmap": _pct(lat_grid),
                "n": n_lat}
            # sustained rates
            rates = [float(r) for r in args.rates.split(",") if r.strip()]
            results["rates"] = []
            i = n_lat
            for rate in rates:
                answered.clear()
                sent = []
                t0 = time.perf_counter()
                k = 0
                while time.perf_counter() - t0 < args.seconds:
                    target = t0 + k / rate
                    while time.perf_counter() < target:
                        time.sleep(0.0002)
                    stamp, _ = send(i % len(serial)) if i < len(serial) else _shifted(
                        serial, i, dt_ns, store, pubs)
                    sent.append(stamp)
                    i += 1
                    k += 1
                    harvest()
                elapsed = time.perf_counter() - t0
                end = time.perf_counter() + 2.0
                while time.perf_counter() < end:
                    harvest()
                    time.sleep(0.01)
                done = sum(1 for s in sent if s in answered)
                results["rates"].append({"published_hz": rate,
                                         "published": len(sent),
                                         "processed": done,
                                         "processed_hz": round(done / elapsed, 1),
                                         "kept_up": done >= 0.95 * len(sent)})
            if stats:
                results["node_stats"] = json.loads(stats[-1].data)
    finally:
        node.stop()
    kept = [r["published_hz"] for r in results["rates"] if r["kept_up"]]
    results["max_rate_kept_up_hz"] = max(kept) if kept else None
    print(json.dumps(results, indent=2))
    lat = results["latency_ms"]
    print(f"\nscan -> plan status   p50 {lat['scan_to_plan_status'].get('p50')} ms, "
          f"p95 {lat['scan_to_plan_status'].get('p95')} ms")
    print(f"scan -> costmap       p50 {lat['scan_to_costmap'].get('p50')} ms, "
          f"p95 {lat['scan_to_costmap'].get('p95')} ms (timer 50 Hz)")
    print(f"sustained: travnav ros keeps up to {results['max_rate_kept_up_hz']} Hz "
          f"(highest processed {max(r['processed_hz'] for r in results['rates'])} Hz) | "
          f"its logic without DDS {results['node_core_without_dds_fps']} frames/s | "
          f"in-process Navigator {results['in_process_fps']} frames/s")


def _pct(values: list[float]) -> dict:
    if not values:
        return {}
    a = np.asarray(values) * 1e3
    return {"p50": round(float(np.percentile(a, 50)), 1),
            "p95": round(float(np.percentile(a, 95)), 1), "max": round(float(a.max()), 1)}


def _shifted(serial, i: int, dt_ns: int, store, pubs) -> tuple[int, float]:
    """Frame i beyond the prepared ones: frame i % n re-stamped one lap later (re-serialised
    here, which the sender's timing includes; laps only happen in long rate runs)."""
    from dataclasses import replace

    n = len(serial)
    base = serial[i % n]
    lap = i // n
    shift = lap * n * dt_ns
    out = []
    for data, typename in zip(base[:5], ("tf2_msgs/msg/TFMessage", "sensor_msgs/msg/CameraInfo",
                                         "vision_msgs/msg/Detection2DArray",
                                         "sensor_msgs/msg/LaserScan", "sensor_msgs/msg/Image"),
                              strict=True):
        msg = store.deserialize_cdr(data, typename)
        if typename == "tf2_msgs/msg/TFMessage":
            ts = [replace(t, header=replace(t.header, stamp=msgs.ns_to_stamp(
                msgs.stamp_to_ns(t.header.stamp) + shift))) for t in msg.transforms]
            msg = replace(msg, transforms=ts)
        else:
            msg = replace(msg, header=replace(msg.header, stamp=msgs.ns_to_stamp(
                msgs.stamp_to_ns(msg.header.stamp) + shift)))
        out.append(bytes(store.serialize_cdr(msg, typename)))
    for pub, data in zip(pubs, out, strict=True):
        pub.publish(data)
    return base[5] + shift, time.perf_counter()


if __name__ == "__main__":
    main()
