"""``--record BAG.mcap``: the simulated sensor streams as a ROS 2 MCAP a robot would have
recorded (scan, image, camera_info, tf, tf_static, the detections used, the instruction and
the goal), so ``travnav bag`` can replay a simulated run as it replays a real robot's log."""

from __future__ import annotations

import os
from pathlib import Path

from travnav.errors import InputError
from travnav.instruction.types import ParseResult
from travnav.io import msgs
from travnav.io.mcap_sink import Compression, McapSink
from travnav.io.typestore import msg_class
from travnav.perception.types import Detection
from travnav.sim.sensors import MAP, TOPICS, SensorMessages, SimSensors

INSTRUCTION_TOPIC = "/instruction"
GOAL_TOPIC = "/goal_pose"


class SimRecorder:
    """Writes what the simulation loop publishes into one MCAP file (atomically: the file
    appears only when :meth:`close` succeeds)."""

    def __init__(self, path: str | os.PathLike[str], *, compression: Compression = "zstd") -> None:
        self.path = Path(path)
        try:  # like --out, the folder is made when it is missing
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"--record {self.path}: cannot create its folder "
                             f"({exc.strerror or exc})") from None
        self.sink = McapSink(self.path, compression=compression)
        self.frames = 0

    def start(self, sensors: SimSensors, parse: ParseResult, goal: tuple[float, float]) -> None:
        """Latched topics at stamp 0: static tf, the instruction text and the goal pose."""
        self.sink.write(TOPICS["tf_static"], sensors.static_tf(0), 0, latched=True)
        self.sink.write(INSTRUCTION_TOPIC, msg_class("std_msgs/msg/String")(data=parse.text), 0,
                        latched=True)
        goal_pose = msgs.path_to_msg([goal], 0, MAP).poses[0]
        self.sink.write(GOAL_TOPIC, goal_pose, 0, latched=True)

    def step(self, m: SensorMessages, detections: list[Detection]) -> None:
        t = m.stamp_ns
        self.sink.write(TOPICS["tf"], m.tf, t)
        self.sink.write(TOPICS["scan"], m.scan, t)
        self.sink.write(TOPICS["image"], m.image, t)
        self.sink.write(TOPICS["camera_info"], m.camera_info, t)
        self.sink.write(TOPICS["detections"],
                        msgs.detections_to_msg(detections, t, m.image.header.frame_id), t)
        self.frames += 1

    def close(self) -> None:
        self.sink.close()

    def abort(self) -> None:
        self.sink.abort()
