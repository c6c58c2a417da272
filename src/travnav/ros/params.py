"""The node's parameters: one pydantic model, declared as ROS 2 parameters.

Values come, in rising precedence, from the defaults here, a ROS 2 params YAML
(``travnav ros --params FILE``, handed to rclpy as ``--params-file``) and ``--ros-args -p``.
Costmap settings are the fields of :class:`~travnav.costmap.CostmapConfig` under ``costmap.``
(``costmap.robot_radius``), so a new costmap option is a parameter without a change here.
Defaults follow nav2 and the RealSense driver (``map``, ``base_link``, ``/scan``,
``/camera/color/image_raw``, ``/camera/color/camera_info``) and equal ``travnav bag``'s, so
the node and a replay of the same recording build the same costmap.

This module does not import rclpy: the model and the YAML reader are usable (and tested)
without ROS.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, field_validator

from travnav.costmap import CostmapConfig
from travnav.errors import ConfigError, raise_config_errors
from travnav.instruction.types import DEFAULT_AVOID

#: Detector backends: ``topic`` takes vision_msgs/Detection2DArray from ``detections_topic``
#: (a separate detector node, or the simulator); ``none`` judges nothing (every scan is an
#: obstacle scan); the open-vocabulary ones run in the node on a worker thread.
DetectorName = Literal["topic", "none", "grounding-dino", "owlv2"]


@raise_config_errors  # NodeParams(...) and model_validate raise ConfigError naming the field
class NodeParams(BaseModel):
    """Every parameter of ``travnav ros`` (see docs/ros.md for the table)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    # frames
    world_frame: str = "map"
    base_frame: str = "base_link"
    # inputs
    scan_topic: str = "/scan"
    scan_type: Literal["laserscan", "pointcloud2"] = "laserscan"
    image_topic: str = "/camera/color/image_raw"
    image_type: Literal["auto", "raw", "compressed"] = "auto"
    camera_info_topic: str = "/camera/color/camera_info"
    tf_topic: str = "/tf"
    tf_static_topic: str = "/tf_static"
    odom_topic: str = "/odom"
    use_tf: bool = True
    use_odom: Literal["auto", "true", "false"] = "auto"
    static_transforms: tuple[str, ...] = ()
    map_topic: str = "/map"
    map_yaml: str = ""
    instruction_topic: str = "/travnav/instruction"
    goal_topic: str = "/goal_pose"
    detections_topic: str = "/detections"
    contact_topic: str = "/travnav/contact"  # bumper contacts (PointCloud2), lethal
    # outputs
    costmap_topic: str = "/travnav/costmap"
    costmap_updates_topic: str = "/travnav/costmap_updates"
    always_send_full_costmap: bool = True
    plan_topic: str = "/travnav/plan"
    plan_status_topic: str = "/travnav/plan_status"
    points_topic: str = "/travnav/points"
    markers_topic: str = "/travnav/detections"
    annotated_image_topic: str = "/travnav/detections/image"
    landmarks_topic: str = "/travnav/landmarks"
    stats_topic: str = "/travnav/stats"
    costmap_rate_hz: float = Field(2.0, gt=0.0, le=100.0)
    stats_rate_hz: float = Field(1.0, gt=0.0, le=100.0)
    # behaviour
    instruction: str = ""
    goal: tuple[float, ...] = ()
    parser: Literal["rules", "openai"] = "rules"
    avoid: tuple[str, ...] = DEFAULT_AVOID
    detector: DetectorName = "topic"
    detector_model: str = ""
    detector_device: str = "auto"
    detections_timeout_s: float = Field(0.5, ge=0.0, le=60.0)
    slop_s: float = Field(0.05, ge=0.0, le=10.0)
    sync_queue_size: int = Field(32, ge=1, le=10_000)
    frame_queue_size: int = Field(64, ge=1, le=10_000)
    tf_timeout_s: float = Field(0.5, ge=0.0, le=60.0)
    tf_cache_s: float = Field(30.0, gt=0.0, le=3600.0)
    use_masks: bool = False
    min_traversable_score: float = Field(0.5, ge=0.0, le=1.0)
    goal_tolerance: float = Field(0.0, ge=0.0, le=100.0)
    replan: bool = True
    costmap: CostmapConfig = Field(default_factory=CostmapConfig)

    @field_validator("goal")
    @classmethod
    def _goal(cls, v: tuple[float, ...]) -> tuple[float, ...]:
        if v and (len(v) != 2 or not all(math.isfinite(x) for x in v)):
            raise ValueError("goal must be [] or [x, y] with finite metres")
        return v

    @field_validator("static_transforms")
    @classmethod
    def _statics(cls, v: tuple[str, ...]) -> tuple[str, ...]:
        for item in v:
            parse_static_transform(item)
        return v


def parse_static_transform(text: str) -> tuple[str, str, tuple[float, ...]]:
    """``"parent child x y z yaw pitch roll"`` (static_transform_publisher's order) or with a
    quaternion ``"parent child x y z qx qy qz qw"``; returns (parent, child, numbers)."""
    parts = str(text).split()
    if len(parts) not in (8, 9):
        raise ValueError(f"static transform {text!r}: expected 'parent child x y z yaw pitch "
                         f"roll' or 'parent child x y z qx qy qz qw'")
    try:
        numbers = tuple(float(p) for p in parts[2:])
    except ValueError:
        raise ValueError(f"static transform {text!r}: x y z ... must be numbers") from None
    if not all(math.isfinite(n) for n in numbers):
        raise ValueError(f"static transform {text!r}: numbers must be finite")
    return parts[0], parts[1], numbers


def static_transform_matrix(text: str) -> tuple[str, str, Any]:
    """(parent, child, 4x4 T_parent_child) of a ``static_transforms`` entry."""
    import numpy as np
    from scipy.spatial.transform import Rotation

    parent, child, n = parse_static_transform(text)
    T = np.eye(4)
    T[:3, 3] = n[:3]
    if len(n) == 6:
        T[:3, :3] = Rotation.from_euler("ZYX", n[3:6]).as_matrix()
    else:
        q = np.asarray(n[3:7])
        norm = float(np.linalg.norm(q))
        if norm < 1e-9:
            raise ConfigError("quaternion is zero", field="static_transforms", value=text)
        T[:3, :3] = Rotation.from_quat(q / norm).as_matrix()
    return parent.lstrip("/"), child.lstrip("/"), T


def flat_defaults() -> dict[str, Any]:
    """Every parameter name (nested ones dotted: ``costmap.robot_radius``) with its default,
    in ROS parameter types (tuples as lists)."""
    out: dict[str, Any] = {}
    for name, value in NodeParams().model_dump().items():
        if isinstance(value, dict):
            for k, v in value.items():
                out[f"{name}.{k}"] = list(v) if isinstance(v, tuple) else v
        else:
            out[name] = list(value) if isinstance(value, tuple) else value
    return out


def from_flat(values: dict[str, Any], source: str = "parameters") -> NodeParams:
    """Build :class:`NodeParams` from dotted names (what rclpy hands back), validated; an
    invalid value is a ConfigError naming the parameter."""
    nested: dict[str, Any] = {}
    for key, value in values.items():
        if value is None:
            continue
        head, _, rest = key.partition(".")
        if rest:
            nested.setdefault(head, {})[rest] = value
        else:
            nested[key] = value
    try:  # a nested costmap mapping is validated as CostmapConfig, its fields dotted
        return NodeParams(**nested)
    except ConfigError as exc:
        raise ConfigError(exc.message, source=source, field=exc.field, value=exc.value) from None


def read_params_yaml(path: str | Path, node_name: str = "travnav") -> dict[str, Any]:
    """The flat parameters a ROS 2 params YAML gives the node ``node_name`` (``/**`` and
    the node's own section, ``ros__parameters``), for checking a file before rclpy gets it."""
    from travnav.safe_load import load_yaml_file  # bounded, UTF-8, duplicate keys refused

    source = str(path)
    doc = load_yaml_file(path, "params file")
    if not isinstance(doc, dict):
        raise ConfigError("a params file is a mapping of node name -> ros__parameters",
                          source=source)
    flat: dict[str, Any] = {}
    for key in ("/**", "**", node_name, f"/{node_name}"):
        section = doc.get(key)
        if section is None:
            continue
        if not isinstance(section, dict) or not isinstance(section.get("ros__parameters"),
                                                           dict):
            raise ConfigError("needs a ros__parameters mapping", source=source, field=key)
        _flatten(section["ros__parameters"], "", flat)
    return flat


def _flatten(doc: dict, prefix: str, out: dict[str, Any]) -> None:
    for k, v in doc.items():
        name = f"{prefix}{k}"
        if isinstance(v, dict):
            _flatten(v, f"{name}.", out)
        else:
            out[name] = v


def params_yaml(values: dict[str, Any], node_name: str = "travnav") -> str:
    """A ROS 2 params YAML for ``node_name`` of flat (dotted) values."""
    nested: dict[str, Any] = {}
    for key, value in values.items():
        parts = key.split(".")
        d = nested
        for p in parts[:-1]:
            d = d.setdefault(p, {})
        d[parts[-1]] = list(value) if isinstance(value, tuple) else value
    return yaml.safe_dump({node_name: {"ros__parameters": nested}}, sort_keys=False)
