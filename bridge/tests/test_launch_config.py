"""The launch file and the RViz config, which need ROS 2's launch_ros,
tf2_ros and RViz to run (no wheels), checked against the node here: the
topics, QoS and field RViz asks for are what the node offers, and the
static transform turns the solver's y-up frame into ROS's z-up one."""

import ast
import pathlib

import numpy as np
from ruamel.yaml import YAML

from sph_bridge.core import BridgeParams
from sph_bridge.pointcloud import FIELD_NAMES

BRIDGE = pathlib.Path(__file__).resolve().parents[1]


def rviz_displays():
    cfg = YAML(typ="safe").load((BRIDGE / "rviz" / "sph.rviz").read_text())
    manager = cfg["Visualization Manager"]
    return manager, {d["Name"]: d for d in manager["Displays"]}


def static_transform_args():
    """The arguments of the launch file's tf2_ros static_transform_publisher
    node, read from its source (launch is not importable here)."""
    tree = ast.parse((BRIDGE / "launch" / "sph.launch.py").read_text())
    for call in ast.walk(tree):
        if isinstance(call, ast.Call) and any(
                k.arg == "executable" and
                getattr(k.value, "value", None) == "static_transform_publisher"
                for k in call.keywords):
            args = next(k.value for k in call.keywords if k.arg == "arguments")
            return [ast.literal_eval(a) for a in args.elts]
    raise AssertionError("no static_transform_publisher in the launch file")


def test_rviz_matches_the_node():
    d = BridgeParams()
    manager, displays = rviz_displays()
    fluid, walls = displays["Fluid (density)"], displays["Boundary"]
    # the node's relative topics without a namespace
    assert fluid["Topic"]["Value"] == "/" + d.topic
    assert walls["Topic"]["Value"] == "/" + d.boundary_topic
    # a best-effort volatile reader matches the cloud; the boundary is
    # published once, so its reader must be transient-local (and reliable)
    assert fluid["Topic"]["Reliability Policy"] == "Best Effort"
    assert fluid["Topic"]["Durability Policy"] == "Volatile"
    assert walls["Topic"]["Durability Policy"] == "Transient Local"
    assert walls["Topic"]["Reliability Policy"] == "Reliable"
    assert fluid["Channel Name"] in FIELD_NAMES
    assert manager["Global Options"]["Fixed Frame"] == "world"
    # the first obstacle's wrench, with the cloud's QoS (it goes with each
    # cloud): force and torque at the sph frame's origin, as the node
    # sends them
    wrench = displays["Obstacle 1 wrench"]
    assert wrench["Class"] == "rviz_default_plugins/Wrench"
    assert wrench["Topic"]["Value"] == "/" + d.wrench_topic.format(k=1)
    for key in ("Reliability Policy", "Durability Policy"):
        assert wrench["Topic"][key] == fluid["Topic"][key]
    # and its pose, as axes at the box's centre, the same QoS
    pose = displays["Obstacle 1 pose"]
    assert pose["Class"] == "rviz_default_plugins/Pose"
    assert pose["Topic"]["Value"] == "/" + d.pose_topic.format(k=1)
    assert pose["Shape"] == "Axes"
    for key in ("Reliability Policy", "Durability Policy"):
        assert pose["Topic"][key] == fluid["Topic"][key]


def test_static_transform_turns_y_up_into_z_up():
    a = static_transform_args()
    kv = dict(zip(a[0::2], a[1::2]))
    assert kv["--frame-id"] == "world"
    assert kv["--child-frame-id"] == BridgeParams().frame_id
    x, y, z, w = (float(kv[k]) for k in ("--qx", "--qy", "--qz", "--qw"))
    assert abs(x * x + y * y + z * z + w * w - 1) < 1e-6
    # rotation matrix of the unit quaternion (x, y, z, w)
    r = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    up = r @ np.array([0.0, 1.0, 0.0])        # the solver's up, in world
    assert np.allclose(up, [0, 0, 1], atol=1e-6)
    # the solver's x stays ROS's x; its z (depth in 3-D) becomes -y
    assert np.allclose(r @ [1.0, 0, 0], [1, 0, 0], atol=1e-6)
    assert np.allclose(r @ [0, 0, 1.0], [0, -1, 0], atol=1e-6)


def test_launch_arguments_are_node_parameters():
    """Every launch argument but rviz is passed on as the node parameter
    of the same name, one the node declares."""
    tree = ast.parse((BRIDGE / "launch" / "sph.launch.py").read_text())
    declared = [ast.literal_eval(c.args[0]) for c in ast.walk(tree)
                if isinstance(c, ast.Call) and
                getattr(c.func, "id", None) == "DeclareLaunchArgument"]
    passed = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Dict):
            passed += [ast.literal_eval(k) for k in node.keys]
    fields = {f for f in BridgeParams.__dataclass_fields__}
    assert sorted(declared) == sorted(passed + ["rviz"])
    assert set(passed) <= fields and "scene_file" in passed


def test_launch_defaults_are_the_node_defaults():
    """Each launch argument's default, typed as launch_ros types it (YAML
    for a plain LaunchConfiguration, a string for text(...), the
    ParameterValue(..., value_type=str) wrapper), is the node's own
    default, so launching without it changes nothing."""
    tree = ast.parse((BRIDGE / "launch" / "sph.launch.py").read_text())
    defaults = {}
    for c in ast.walk(tree):
        if isinstance(c, ast.Call) and \
                getattr(c.func, "id", None) == "DeclareLaunchArgument":
            for kw in c.keywords:
                if kw.arg == "default_value":
                    defaults[ast.literal_eval(c.args[0])] = \
                        ast.literal_eval(kw.value)
    as_text = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Dict):
            for k, v in zip(node.keys, node.values):
                if isinstance(v, ast.Call) and \
                        getattr(v.func, "id", None) == "text":
                    as_text.add(ast.literal_eval(k))
    assert {"threaded", "checkpoint", "restart"} <= as_text
    yaml = YAML(typ="safe", pure=True)
    node_default = BridgeParams()
    for name, text in defaults.items():
        if name == "rviz":
            continue
        value = text if name in as_text else yaml.load(text)
        p = BridgeParams.from_values({"scene_file": "x.ini", name: value})
        assert getattr(p, name) == getattr(node_default, name), name


def test_package_xml_declares_what_the_node_and_launch_use():
    """Every ROS package the node, its message family and the launch file
    import (message and service packages, rclpy, launch and the ament
    index) or start (a Node's package) is an exec_depend of package.xml,
    so rosdep and colcon install it. (geometry_msgs, for the wrench and
    pose, was once missing.)"""
    import xml.etree.ElementTree as ET
    root = ET.parse(BRIDGE / "package.xml").getroot()
    declared = {e.text for e in root.iter("exec_depend")}
    runtime = {"rclpy", "launch", "launch_ros", "ament_index_python"}
    used = set()
    for path in (BRIDGE / "sph_bridge" / "node.py",
                 BRIDGE / "sph_bridge" / "pointcloud.py",
                 BRIDGE / "launch" / "sph.launch.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names]
                     if isinstance(node, ast.Import) else
                     [node.module] if isinstance(node, ast.ImportFrom)
                     and node.module and node.level == 0 else [])
            for name in names:
                parts = name.split(".")
                if parts[0] in runtime or (len(parts) > 1 and
                                           parts[1] in ("msg", "srv")):
                    used.add(parts[0])
            if isinstance(node, ast.Call):
                used |= {k.value.value for k in node.keywords
                         if k.arg == "package" and
                         isinstance(k.value, ast.Constant)}
    used.discard(root.findtext("name"))
    assert {"geometry_msgs", "sensor_msgs", "tf2_ros", "rviz2"} <= used
    assert used - declared == set()
