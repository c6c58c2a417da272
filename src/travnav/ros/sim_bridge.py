"""``travnav sim-ros SCENARIO``: a shipped scenario's pybullet world over ROS 2 topics.

What a robot driver and a SLAM/localisation stack would publish, on the defaults ``travnav
ros`` listens to: ``/scan`` (LaserScan), ``/camera/color/image_raw`` and ``camera_info``,
the SLAM map on ``/map`` (transient local), ``/tf`` (``odom -> base_link``), ``/tf_static``
(``map -> odom`` identity, the sensor frames), ``/odom`` (nav_msgs/Odometry) and ``/clock``.
The scenario's simulated detector runs here, as a separate detector node would on a robot:
it needs the renderer's object ids, so it cannot run in ``travnav ros``; it answers the
prompts the node publishes on ``/travnav/landmarks`` with vision_msgs/Detection2DArray on
``/detections`` (boxes: vision_msgs has no masks).

The robot follows ``/travnav/plan`` with the simulation loop's follower (or integrates
geometry_msgs/Twist from ``/cmd_vel`` with ``--drive cmd_vel``). By default the world runs in
lock step: after each step's sensors it waits (up to ``step_timeout_s``) for the node's plan
status at that stamp, as a paused simulator does; ``lockstep=False`` runs in real time.
With no path it looks around in place as the in-process loop does, then gives up.
Collisions and clearance are measured against the scenario's ground truth.

The robot has the in-process loop's bumper (:func:`travnav.sim.loop.bumper`, the same code):
a move that would touch a solid the robot's body reaches (walls, solid objects whose bottom is
below ``robot.height``) stops where the bumper touched, the robot backs off up to
``loop.BACK_OFF_M`` and the run counts the contact (``contacts``, ``collisions``). The contact
arc is published on ``/travnav/contact`` (sensor_msgs/PointCloud2, map frame, reliable) for a
node that marks it lethal, as the loop's navigator does with ``Navigator.contact``.
"""

from __future__ import annotations

import json
import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from travnav.costmap.cost_values import INSCRIBED_INFLATED_OBSTACLE, LETHAL_OBSTACLE
from travnav.io import msgs
from travnav.io.typestore import msg_class, typestore
from travnav.planning import Path as PlanPath
from travnav.ros.core import occupancy_grid_to_costmap
from travnav.ros.node import qos_profiles, ros_class
from travnav.sim.scenario import Scenario
from travnav.sim.sensors import BASE, MAP, ODOM, TOPICS, SimSensors
from travnav.sim.static_map import static_map_for

Drive = Literal["plan", "cmd_vel"]
CONTACT_TOPIC = "/travnav/contact"
"""Where the bridge publishes each bumper contact's arc (PointCloud2, map frame)."""


def scenario_params(sc: Scenario, *, action_aware: bool = True) -> dict[str, Any]:
    """The ``travnav ros`` parameters (flat, dotted) that match the scenario: its costmap
    settings and goal tolerance (the in-process loop's ``costmap_config``)."""
    from travnav.sim.loop import costmap_config

    cfg = costmap_config(sc, action_aware=action_aware)
    out: dict[str, Any] = {f"costmap.{k}": (list(v) if isinstance(v, tuple) else v)
                           for k, v in cfg.model_dump().items()}
    out["goal_tolerance"] = float(sc.goal.tolerance)
    out["static_transforms"] = static_transforms(sc)
    return out


def static_transforms(sc: Scenario) -> list[str]:
    """The simulator's /tf_static as ``static_transforms`` entries ("parent child x y z qx
    qy qz qw"), for a node without tf2_msgs (it then reads the robot's pose from /odom)."""
    from scipy.spatial.transform import Rotation

    from travnav.geometry import T_BODY_FROM_OPTICAL
    from travnav.sim.sensors import CAMERA_LINK, LASER, OPTICAL

    out = []
    for parent, child, T in ((MAP, ODOM, np.eye(4)), (BASE, LASER, sc.T_base_lidar()),
                             (BASE, CAMERA_LINK, sc.T_base_camera_body()),
                             (CAMERA_LINK, OPTICAL, T_BODY_FROM_OPTICAL)):
        q = Rotation.from_matrix(np.asarray(T)[:3, :3]).as_quat()
        nums = [*np.asarray(T)[:3, 3].tolist(), *q.tolist()]
        out.append(" ".join([parent, child, *(repr(float(v)) for v in nums)]))
    return out


@dataclass
class SimRosResult:
    """What a sim-ros run did (printed as JSON)."""

    scenario: str
    reached_goal: bool = False
    path_found: bool = False
    steps: int = 0
    collisions: int = 0
    min_clearance_m: float | None = None
    gave_up: str | None = None
    no_path_reason: str | None = None
    timeouts: int = 0
    contacts: list[dict] = field(default_factory=list)
    final_pose: tuple[float, float, float] | None = None
    trajectory: list[tuple[float, float, float]] = field(default_factory=list)
    wall_time_s: float = 0.0

    def report(self) -> dict[str, Any]:
        return {"scenario": self.scenario, "reached_goal": self.reached_goal,
                "path_found": self.path_found, "steps": self.steps,
                "collisions": self.collisions, "contacts": self.contacts,
                "min_clearance_m": (None if self.min_clearance_m is None
                                    else round(self.min_clearance_m, 3)),
                "gave_up": self.gave_up, "no_path_reason": self.no_path_reason,
                "timeouts": self.timeouts,
                "final_pose": None if self.final_pose is None
                else [round(v, 3) for v in self.final_pose],
                "wall_time_s": round(self.wall_time_s, 2)}


class _CostFromGrid:
    """``cost_at`` over a received OccupancyGrid for the follower's safety check (the
    translation keeps 99 = inscribed, 100 = lethal, -1 = unknown, all of which block)."""

    def __init__(self, msg: Any | None, resolution: float = 0.05) -> None:
        self.grid = None if msg is None else occupancy_grid_to_costmap(msg)
        # cell size (metres): the bumper's contact arc reaches half a cell past the rim
        self.resolution = resolution if self.grid is None else float(self.grid.resolution)
        self.raw = None if msg is None else np.asarray(msg.data).reshape(
            int(msg.info.height), int(msg.info.width))

    def cost_at(self, x: float, y: float) -> int:
        if self.grid is None or self.raw is None:
            return 0
        cell = self.grid.world_to_map(x, y)
        if cell is None:
            return 255
        v = int(self.raw[cell[1], cell[0]])
        return 255 if v < 0 else 254 if v >= 100 else 253 if v >= 99 else 0


class _ContactRelay:
    """Stands in for the loop's navigator in :func:`travnav.sim.loop.bumper`: publishes the
    contact arc and says whether the node had cleared a cell of it (a cell the SLAM map has
    lethal that the node's last costmap shows below inscribed: something declared traversable
    that the bumper found solid)."""

    def __init__(self, bridge: SimRosBridge, static: Any, stamp: Callable[[], int]) -> None:
        self.bridge = bridge
        self.static = static
        self.stamp = stamp

    def contact(self, points_xy: np.ndarray) -> bool:
        pts = np.asarray(points_xy, dtype=np.float64).reshape(-1, 2)
        with self.bridge._lock:
            grid = _CostFromGrid(self.bridge.costmap_msg)
        cleared = False
        for x, y in pts:
            cell = self.static.world_to_map(float(x), float(y))
            if (cell is not None and grid.grid is not None
                    and int(self.static.data[cell[1], cell[0]]) == LETHAL_OBSTACLE
                    and grid.cost_at(float(x), float(y)) < INSCRIBED_INFLATED_OBSTACLE):
                cleared = True
        xyz = np.column_stack([pts, np.zeros(len(pts))]).astype(np.float32)
        self.bridge._send("contact", msgs.points_to_pointcloud2(xyz, self.stamp(), MAP))
        return cleared


class _NoLandmarks:
    """A parse with no landmarks, for the contact record when the instruction does not
    parse here (the node parses it; the record's ``declared_traversable`` is then false)."""

    landmarks: tuple = ()


class SimRosBridge:
    """The scenario's world on an rclpy node; :meth:`run` steps it to the end."""

    def __init__(self, sc: Scenario, node: Any, *, drive: Drive = "plan",
                 send_task: bool = False, lockstep: bool = True, step_timeout_s: float = 5.0,
                 max_steps: int | None = None, wait_node_s: float = 30.0,
                 log: Callable[[str], object] | None = None) -> None:
        self.sc = sc
        self.node = node
        self.drive = drive
        self.send_task = send_task
        self.lockstep = lockstep
        self.step_timeout_s = step_timeout_s
        self.max_steps = max_steps or sc.sim.max_steps
        self.wait_node_s = wait_node_s
        self.log = log or (lambda text: None)
        self.store = typestore()
        q = qos_profiles()
        C = ros_class
        pub = node.create_publisher
        self.pubs = {
            "scan": pub(C("sensor_msgs/msg/LaserScan"), TOPICS["scan"], q["sensor"]),
            "image": pub(C("sensor_msgs/msg/Image"), TOPICS["image"], q["sensor"]),
            "camera_info": pub(C("sensor_msgs/msg/CameraInfo"), TOPICS["camera_info"],
                               q["sensor"]),
            "tf": pub(C("tf2_msgs/msg/TFMessage"), TOPICS["tf"], q["tf"]),
            "tf_static": pub(C("tf2_msgs/msg/TFMessage"), TOPICS["tf_static"],
                             q["tf_static"]),
            "map": pub(C("nav_msgs/msg/OccupancyGrid"), "/map", q["latched"]),
            "odom": pub(C("nav_msgs/msg/Odometry"), "/odom", q["reliable"]),
            "clock": pub(C("rosgraph_msgs/msg/Clock"), "/clock", q["reliable"]),
            "detections": pub(C("vision_msgs/msg/Detection2DArray"), TOPICS["detections"],
                              q["deep"]),
            "instruction": pub(C("std_msgs/msg/String"), "/travnav/instruction",
                               q["reliable"]),
            "goal": pub(C("geometry_msgs/msg/PoseStamped"), "/goal_pose", q["reliable"]),
            "contact": pub(C("sensor_msgs/msg/PointCloud2"), CONTACT_TOPIC, q["reliable"]),
        }
        self._lock = threading.Condition()
        self.prompts: list[str] = []
        self.status: dict[str, Any] | None = None
        self.plan: tuple[int, np.ndarray] | None = None
        self.costmap_msg: Any = None
        self.twist: tuple[float, float] = (0.0, 0.0)
        sub = node.create_subscription
        self._subs = [
            sub(C("std_msgs/msg/String"), "/travnav/landmarks", self._raw(
                "std_msgs/msg/String", self._on_landmarks), q["latched"], raw=True),
            sub(C("std_msgs/msg/String"), "/travnav/plan_status", self._raw(
                "std_msgs/msg/String", self._on_status), q["deep"], raw=True),
            sub(C("nav_msgs/msg/Path"), "/travnav/plan", self._raw(
                "nav_msgs/msg/Path", self._on_plan), q["deep"], raw=True),
            sub(C("nav_msgs/msg/OccupancyGrid"), "/travnav/costmap", self._raw(
                "nav_msgs/msg/OccupancyGrid", self._on_costmap), q["latched"], raw=True),
            sub(C("geometry_msgs/msg/Twist"), "/cmd_vel", self._raw(
                "geometry_msgs/msg/Twist", self._on_twist), q["reliable"], raw=True),
        ]

    # -- subscriptions -----------------------------------------------------------------------
    def _raw(self, typename: str, cb: Callable[[Any], None]) -> Callable[[bytes], None]:
        def on_raw(raw: bytes) -> None:
            try:
                msg = self.store.deserialize_cdr(bytes(raw), typename)
                cb(msg)
            except Exception as exc:  # a bad message from the node must not stop the world
                self.log(f"ignored a bad {typename}: {exc}")
        return on_raw

    def _on_landmarks(self, msg: Any) -> None:
        doc = json.loads(msg.data)
        with self._lock:
            self.prompts = [str(p) for p in doc.get("prompts", [])]
            self._lock.notify_all()

    def _on_status(self, msg: Any) -> None:
        doc = json.loads(msg.data)
        with self._lock:
            self.status = doc
            self._lock.notify_all()

    def _on_plan(self, msg: Any) -> None:
        pts = np.array([[p.pose.position.x, p.pose.position.y] for p in msg.poses])
        with self._lock:
            self.plan = (msgs.stamp_to_ns(msg.header.stamp), pts.reshape(-1, 2))
            self._lock.notify_all()

    def _on_costmap(self, msg: Any) -> None:
        with self._lock:
            self.costmap_msg = msg

    def _on_twist(self, msg: Any) -> None:
        with self._lock:
            self.twist = (float(msg.linear.x), float(msg.angular.z))

    def _send(self, name: str, msg: Any) -> None:
        if not self.node.context.ok():
            return  # shutting down: the loop ends at the next step
        try:
            self.pubs[name].publish(bytes(self.store.serialize_cdr(msg, msg.__msgtype__)))
        except Exception as exc:  # the context went down between the check and the publish
            if self.node.context.ok():
                raise
            self.log(f"not published ({name}): shutting down ({type(exc).__name__})")

    # -- the run -------------------------------------------------------------------------------
    def _wait_for_node(self) -> bool:
        """Wait until something subscribes to the scan and (with --send-task) the task
        topics, so nothing the node needs is published into the void."""
        deadline = time.monotonic() + self.wait_node_s
        names = ["scan", "image", "map"] + (["instruction", "goal"] if self.send_task else [])
        while time.monotonic() < deadline and self.node.context.ok():
            if all(self.pubs[n].get_subscription_count() > 0 for n in names):
                return True
            time.sleep(0.05)
        return False

    def run(self) -> SimRosResult:
        from travnav.sim import loop as sim_loop
        from travnav.sim.world import SimWorld

        sc = self.sc
        t_start = time.perf_counter()
        res = SimRosResult(scenario=sc.name)
        detector = sim_loop.sim_detector(sc, masks=False)
        with SimWorld(sc) as world:
            sensors = SimSensors(world)
            self._send("tf_static", sensors.static_tf(0))
            self._send("map", msgs.costmap_to_occupancy_grid(static_map_for(sc), 0, MAP))
            if not self._wait_for_node():
                res.gave_up = "node_not_found"
                self.log("no travnav node subscribed to the sensor topics in time")
                return res
            self._send("map", msgs.costmap_to_occupancy_grid(static_map_for(sc), 0, MAP))
            if self.send_task:
                self._send("instruction", msg_class("std_msgs/msg/String")(
                    data=sc.instruction))
                self._send("goal", msgs.path_to_msg([(sc.goal.x, sc.goal.y)], 0, MAP)
                           .poses[0])
                self._wait_prompts(5.0)
            self._loop(sc, sensors, detector, res)
        res.wall_time_s = time.perf_counter() - t_start
        return res

    def _wait_prompts(self, timeout_s: float) -> None:
        deadline = time.monotonic() + timeout_s
        with self._lock:
            while not self.prompts and time.monotonic() < deadline:
                self._lock.wait(0.05)

    def _loop(self, sc: Scenario, sensors: SimSensors, detector: Any,
              res: SimRosResult) -> None:
        from travnav.errors import TravnavError
        from travnav.sim import loop as sim_loop

        # clearance is measured to the solid objects (the parse lives in the node)
        mon = sim_loop.Monitor(sc, [])
        try:  # for the contact record only: was the touched object declared traversable?
            parse: Any = sim_loop.parse_instruction_text(sc.instruction)
        except TravnavError:
            parse = _NoLandmarks()
        stamp = 0
        relay: Any = _ContactRelay(self, static_map_for(sc), lambda: stamp)
        record: Any = res  # the bumper appends to ``contacts``, as to the loop's RunResult
        pose = (sc.robot.start.x, sc.robot.start.y, sc.robot.start.yaw)
        goal = (sc.goal.x, sc.goal.y)
        res.trajectory.append(pose)
        mon.visit(np.array(pose[:2]))
        n_looks, look_step = sim_loop.look_turns(sc)
        looks = 0
        dt = sc.sim.dt
        dt_ns = round(dt * 1e9)
        for step in range(self.max_steps):
            if math.dist(pose[:2], goal) <= sc.goal.tolerance:
                res.reached_goal = True
                break
            if not self.node.context.ok():  # Ctrl-C / SIGTERM: rclpy shut the context down
                res.gave_up = "interrupted"
                break
            res.steps = step + 1
            stamp = (step + 1) * dt_ns
            t_wall = time.monotonic()
            self._publish_step(sensors, detector, pose, stamp)
            status = self._wait_status(stamp) if self.lockstep else self._latest_status()
            if status is None:
                res.timeouts += 1
            with self._lock:  # the follower's and the bumper's back-off cost check
                grid: Any = _CostFromGrid(self.costmap_msg, relay.static.resolution)
            if self.drive == "cmd_vel":
                with self._lock:
                    v, w = self.twist
                v = max(-sc.robot.max_speed, min(sc.robot.max_speed, v))
                w = max(-sc.robot.max_yaw_rate, min(sc.robot.max_yaw_rate, w))
                yaw = pose[2] + w * dt
                new = (pose[0] + v * dt * math.cos(yaw), pose[1] + v * dt * math.sin(yaw),
                       sim_loop.wrap_angle(yaw))
                n = max(2, math.ceil(abs(v) * dt / 0.02) + 1)  # the loop's 2 cm samples
                passed = np.linspace(pose[:2], new[:2], n)
                new, passed = sim_loop.bumper(relay, record, mon, sc, parse, pose, new, passed,
                                              grid)
                mon.visit(passed)
                pose = new
            elif status is not None and status.get("found"):
                res.path_found = True
                looks = 0
                with self._lock:
                    plan = self.plan
                if plan is not None and len(plan[1]):
                    path = PlanPath(waypoints=plan[1], cells=np.zeros((0, 2), int), cost=0.0,
                                    length_m=0.0, expansions=0, time_ms=0.0)
                    new, passed = sim_loop.follow(pose, path, sc, grid, dt)
                    new, passed = sim_loop.bumper(relay, record, mon, sc, parse, pose, new,
                                                  passed, grid)
                    mon.visit(passed)
                    pose = new
            elif status is not None:
                res.no_path_reason = str(status.get("reason", "no_path"))
                if looks < n_looks:
                    looks += 1
                    pose = (pose[0], pose[1], sim_loop.wrap_angle(pose[2] + look_step))
                else:
                    res.gave_up = res.no_path_reason
                    break
            res.trajectory.append(pose)
            if not self.lockstep:
                time.sleep(max(0.0, dt - (time.monotonic() - t_wall)))
        else:
            if math.dist(pose[:2], goal) <= sc.goal.tolerance:
                res.reached_goal = True
        res.collisions = mon.collisions + len(res.contacts)  # as the in-process loop counts
        res.min_clearance_m = mon.min_clearance
        res.final_pose = pose

    def _publish_step(self, sensors: SimSensors, detector: Any,
                      pose: tuple[float, float, float], stamp: int) -> None:
        from scipy.spatial.transform import Rotation

        from travnav.sim.world import base_transform

        m = sensors.sense(pose, stamp)
        sec, nsec = divmod(stamp, 1_000_000_000)
        self._send("clock", msg_class("rosgraph_msgs/msg/Clock")(
            clock=msg_class("builtin_interfaces/msg/Time")(sec=sec, nanosec=nsec)))
        self._send("tf", m.tf)
        T = base_transform(*pose)
        q = Rotation.from_matrix(T[:3, :3]).as_quat()
        C = msg_class
        odom_pose = C("geometry_msgs/msg/Pose")(
            position=C("geometry_msgs/msg/Point")(x=float(T[0, 3]), y=float(T[1, 3]),
                                                  z=float(T[2, 3])),
            orientation=C("geometry_msgs/msg/Quaternion")(x=float(q[0]), y=float(q[1]),
                                                          z=float(q[2]), w=float(q[3])))
        zero3 = C("geometry_msgs/msg/Vector3")(x=0.0, y=0.0, z=0.0)
        self._send("odom", C("nav_msgs/msg/Odometry")(
            header=msgs.header(stamp, ODOM), child_frame_id=BASE,
            pose=C("geometry_msgs/msg/PoseWithCovariance")(pose=odom_pose,
                                                           covariance=np.zeros(36)),
            twist=C("geometry_msgs/msg/TwistWithCovariance")(
                twist=C("geometry_msgs/msg/Twist")(linear=zero3, angular=zero3),
                covariance=np.zeros(36))))
        self._send("camera_info", m.camera_info)
        with self._lock:
            prompts = list(self.prompts)
        detector.observe(m.render.rgb, m.render.object_ids)
        dets = detector.detect(m.render.rgb, prompts) if prompts else []
        # detections first: the node pairs them with the image by stamp and waits for them
        self._send("detections", msgs.detections_to_msg(dets, stamp,
                                                        m.image.header.frame_id))
        self._send("scan", m.scan)
        self._send("image", m.image)

    def _wait_status(self, stamp: int) -> dict[str, Any] | None:
        deadline = time.monotonic() + self.step_timeout_s
        with self._lock:
            while True:
                st = self.status
                if st is not None and int(st.get("stamp_ns", -1)) >= stamp:
                    if not st.get("found"):
                        return st
                    plan = self.plan
                    if plan is not None and plan[0] >= stamp:
                        return st
                left = deadline - time.monotonic()
                if left <= 0:
                    return None
                self._lock.wait(min(left, 0.05))

    def _latest_status(self) -> dict[str, Any] | None:
        with self._lock:
            return self.status


def run_sim_ros(sc: Scenario, ros_args: list[str] | tuple[str, ...] = (), *,
                drive: Drive = "plan", send_task: bool = False, lockstep: bool = True,
                step_timeout_s: float = 5.0, max_steps: int | None = None,
                wait_node_s: float = 30.0) -> SimRosResult:
    """rclpy up, the bridge node ``travnav_sim`` spinning on a thread, the run, rclpy down."""
    import contextlib

    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
    from rclpy.node import Node

    from travnav.errors import TravnavError
    from travnav.ros.node import have_interface

    for typename in ("tf2_msgs/msg/TFMessage", "vision_msgs/msg/Detection2DArray"):
        if not have_interface(typename):
            raise TravnavError(f"sim-ros publishes {typename}, which is not importable: run "
                               f"`travnav ros --build-interfaces` first")
    args = ["travnav_sim", "--ros-args", *ros_args] if ros_args else ["travnav_sim"]
    context = rclpy.Context()
    rclpy.init(args=args, context=context)
    node = Node("travnav_sim", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)

    def spin() -> None:
        with contextlib.suppress(ExternalShutdownException, Exception):
            executor.spin()

    thread = threading.Thread(target=spin, daemon=True)
    thread.start()
    logger = node.get_logger()
    try:
        bridge = SimRosBridge(sc, node, drive=drive, send_task=send_task, lockstep=lockstep,
                              step_timeout_s=step_timeout_s, max_steps=max_steps,
                              wait_node_s=wait_node_s, log=logger.warning)
        return bridge.run()
    finally:
        executor.shutdown(timeout_sec=2.0)
        thread.join(2.0)
        with contextlib.suppress(Exception):
            node.destroy_node()
        with contextlib.suppress(Exception):
            rclpy.shutdown(context=context)
