"""The rclpy layer (node.py) against a stand-in for the part of the rclpy
API it calls, so its wiring is tested where ROS 2 is not installed: the
parameters and their defaults, the two publishers and their QoS, the
timer's period, the ~/reset and ~/pause services, the clock in the
header, and destroy_node. The stand-in follows rclpy's Jazzy signatures
(Node.declare_parameter(name, value, descriptor), create_publisher(type,
topic, qos), create_service(type, name, callback), create_timer(period,
callback), get_clock().now().nanoseconds); the message classes are
rosbags' independent Jazzy ones. This tests node.py, not rclpy:
test_node.py runs the real one where ROS 2 is sourced."""

import enum
import sys
import types
from dataclasses import dataclass

import numpy as np
import pytest

from sph_bridge.pointcloud import FIELD_NAMES, unpack

CLOCK_NS = 1_500_000_000_123  # the stand-in clock: t = 1500 s + 123 ns


class _Value:
    def __init__(self, value):
        self.value = value


class _Publisher:
    def __init__(self, msg_type, topic, qos):
        self.msg_type, self.topic, self.qos = msg_type, topic, qos
        self.messages = []

    @property
    def topic_name(self):
        return self.topic

    def publish(self, msg):
        assert isinstance(msg, self.msg_type)
        self.messages.append(msg)


class _Logger:
    def __init__(self):
        self.lines = []

    def info(self, msg, **kw):
        self.lines.append(("info", msg))

    def error(self, msg, **kw):
        self.lines.append(("error", msg))


class _Node:
    """rclpy.node.Node, the calls node.py makes."""
    overrides: dict = {}      # --ros-args -p name:=value

    def __init__(self, node_name):
        self.node_name = node_name
        self.parameters, self.descriptors = {}, {}
        self.publishers, self.services, self.timers = [], {}, []
        self.logger = _Logger()
        self.destroyed = False

    def declare_parameter(self, name, value=None, descriptor=None):
        assert name not in self.parameters, f"{name} declared twice"
        self.parameters[name] = _Value(self.overrides.get(name, value))
        self.descriptors[name] = descriptor
        return self.parameters[name]

    def get_parameter(self, name):
        return self.parameters[name]     # KeyError if never declared

    def create_publisher(self, msg_type, topic, qos_profile):
        self.publishers.append(_Publisher(msg_type, topic, qos_profile))
        return self.publishers[-1]

    def create_service(self, srv_type, srv_name, callback):
        self.services[srv_name] = (srv_type, callback)

    def add_on_set_parameters_callback(self, callback):
        self.on_set = callback

    def create_timer(self, timer_period_sec, callback):
        self.timers.append((timer_period_sec, callback))

    def get_clock(self):
        now = types.SimpleNamespace(nanoseconds=CLOCK_NS)
        return types.SimpleNamespace(now=lambda: now)

    def get_logger(self):
        return self.logger

    def destroy_node(self):
        self.destroyed = True
        return True


class HistoryPolicy(enum.Enum):
    KEEP_LAST = 1
    KEEP_ALL = 2


class ReliabilityPolicy(enum.Enum):
    RELIABLE = 1
    BEST_EFFORT = 2


class DurabilityPolicy(enum.Enum):
    TRANSIENT_LOCAL = 1
    VOLATILE = 2


class QoSProfile:
    def __init__(self, *, history, depth=None,
                 reliability=ReliabilityPolicy.RELIABLE,
                 durability=DurabilityPolicy.VOLATILE):
        if history == HistoryPolicy.KEEP_LAST and depth is None:
            raise ValueError("KEEP_LAST needs a depth")  # as rclpy
        self.history, self.depth = history, depth
        self.reliability, self.durability = reliability, durability


@dataclass
class SetParametersResult:
    successful: bool = False
    reason: str = ""


@dataclass
class ParameterDescriptor:
    name: str = ""
    description: str = ""
    read_only: bool = False
    dynamic_typing: bool = False


def _service(request_fields):
    """A std_srvs service type: Request with the given fields, Response
    with success and message."""
    req = dataclass(type("Request", (), {"__annotations__": {
        k: type(v) for k, v in request_fields.items()}, **request_fields}))

    @dataclass
    class Response:
        success: bool = False
        message: str = ""
    return types.SimpleNamespace(Request=req, Response=Response)


@pytest.fixture
def standin(monkeypatch):
    """Installs the stand-in rclpy and message modules; returns _Node."""
    from rosbags.typesys import Stores, get_typestore
    t = get_typestore(Stores.ROS2_JAZZY).types

    def module(name, **attrs):
        m = types.ModuleType(name)
        m.__dict__.update(attrs)
        monkeypatch.setitem(sys.modules, name, m)

    module("rclpy", ok=lambda: True)
    module("rclpy.node", Node=_Node)
    module("rclpy.qos", QoSProfile=QoSProfile, HistoryPolicy=HistoryPolicy,
           ReliabilityPolicy=ReliabilityPolicy,
           DurabilityPolicy=DurabilityPolicy)
    module("rcl_interfaces")
    module("rcl_interfaces.msg", ParameterDescriptor=ParameterDescriptor,
           SetParametersResult=SetParametersResult)
    module("sensor_msgs")
    class PointCloud2(t["sensor_msgs/msg/PointCloud2"]):
        """rosbags' class with the keywords of rclpy's generated
        constructor: every field optional, and check_fields."""
        def __init__(self, check_fields=None, data=None, **fields):
            super().__init__(data=np.empty(0, np.uint8) if data is None
                             else data, **fields)

    module("sensor_msgs.msg", PointCloud2=PointCloud2,
           PointField=t["sensor_msgs/msg/PointField"])
    module("std_msgs")
    module("std_msgs.msg", Header=t["std_msgs/msg/Header"])
    module("geometry_msgs")
    module("geometry_msgs.msg",
           WrenchStamped=t["geometry_msgs/msg/WrenchStamped"],
           Wrench=t["geometry_msgs/msg/Wrench"],
           Vector3=t["geometry_msgs/msg/Vector3"],
           PoseStamped=t["geometry_msgs/msg/PoseStamped"],
           Pose=t["geometry_msgs/msg/Pose"],
           Point=t["geometry_msgs/msg/Point"],
           Quaternion=t["geometry_msgs/msg/Quaternion"])
    module("builtin_interfaces")
    module("builtin_interfaces.msg", Time=t["builtin_interfaces/msg/Time"])
    module("rosgraph_msgs")
    module("rosgraph_msgs.msg", Clock=t["rosgraph_msgs/msg/Clock"])
    module("std_srvs")
    module("std_srvs.srv", Trigger=_service({}),
           SetBool=_service({"data": False}))
    monkeypatch.setattr(_Node, "overrides", {})
    # these tests count each tick's steps: its wall-time budget (one
    # period) and the move to a worker after overruns would cut them
    # short on a loaded machine (seen: 1 step of 10 with make validate
    # running beside); test_core tests the move to a worker
    from sph_bridge.core import BridgeCore
    monkeypatch.setattr(BridgeCore, "MAX_TICK_PERIODS", 1e6)
    monkeypatch.setattr(BridgeCore, "OVERRUNS_TO_THREAD", 10**9)
    return _Node


def _node(standin, **overrides):
    from sph_bridge.node import _make_node
    standin.overrides = overrides
    _, SphBridgeNode = _make_node()
    return SphBridgeNode()


def test_parameters_publishers_timer(standin, hydro):
    node = _node(standin, scene_file=str(hydro), publish_rate=50.0,
                 reliability="reliable")
    assert node.node_name == "sph_bridge"
    assert sorted(node.parameters) == sorted(
        ["scene_file", "topic", "frame_id", "publish_rate",
         "steps_per_publish", "realtime_factor", "reliability", "threads",
         "threaded", "publish_clock", "checkpoint", "restart"])
    assert node.descriptors["scene_file"].read_only
    assert node.descriptors["restart"].read_only
    assert not node.descriptors["checkpoint"].read_only
    assert node.get_parameter("topic").value == "sph/particles"
    cloud, boundary = node.publishers
    assert (cloud.topic, boundary.topic) == ("sph/particles",
                                             "sph/boundary")
    assert cloud.qos.reliability == ReliabilityPolicy.RELIABLE
    assert (cloud.qos.history, cloud.qos.depth) == (HistoryPolicy.KEEP_LAST,
                                                    1)
    assert cloud.qos.durability == DurabilityPolicy.VOLATILE
    # late subscribers get the boundary: latched
    assert boundary.qos.durability == DurabilityPolicy.TRANSIENT_LOCAL
    assert boundary.qos.reliability == ReliabilityPolicy.RELIABLE
    (period, tick), = node.timers
    assert period == pytest.approx(1 / 50.0)
    fluid, walls = node.core.world.fluid_count, node.core.world.boundary_count
    assert any(f"{fluid} fluid" in m for _, m in node.logger.lines)

    for _ in range(3):
        tick()
    assert len(cloud.messages) == 3 and len(boundary.messages) == 1
    msg = cloud.messages[-1]
    assert msg.width == fluid == 800 and msg.height == 1
    assert [f.name for f in msg.fields] == list(FIELD_NAMES)
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (1500, 123)
    assert msg.header.frame_id == "sph"
    pts = unpack(msg.data)
    # 3 ticks of steps_per_publish = 10 steps each; the cloud is the state
    # after them: the world's own positions, as float32
    assert node.core.world.step_count == 30
    x = node.core.world.positions()
    assert np.array_equal(pts["x"], x[:, 0].astype(np.float32))
    assert np.array_equal(pts["y"], x[:, 1].astype(np.float32))
    assert boundary.messages[0].width == walls
    node.destroy_node()
    assert node.destroyed and node.core.world is None


def test_reliability_default_is_best_effort(standin, hydro):
    node = _node(standin, scene_file=str(hydro))
    assert node.publishers[0].qos.reliability == \
        ReliabilityPolicy.BEST_EFFORT
    assert node.timers[0][0] == pytest.approx(1 / 30.0)
    node.destroy_node()


def test_publish_clock(standin, hydro):
    """publish_clock: a third publisher, /clock (reliable, keep-last 1),
    gets the simulation's time each tick, and the clouds carry it."""
    node = _node(standin, scene_file=str(hydro), publish_clock=True)
    cloud, boundary, clock = node.publishers
    assert clock.topic == "/clock"
    assert clock.qos.reliability == ReliabilityPolicy.RELIABLE
    assert (clock.qos.history, clock.qos.depth) == (HistoryPolicy.KEEP_LAST,
                                                    1)
    tick = node.timers[0][1]
    for _ in range(3):
        tick()
    ns = round(node.core.world.time * 1e9)       # after 3 x 10 steps
    assert ns > 0
    got = [(c.clock.sec, c.clock.nanosec) for c in clock.messages]
    assert len(got) == 3 and got == sorted(set(got))
    assert got[-1] == (ns // 10**9, ns % 10**9)
    stamp = cloud.messages[-1].header.stamp
    assert (stamp.sec, stamp.nanosec) == got[-1]
    stamp = boundary.messages[0].header.stamp    # t = 0, before any step
    assert (stamp.sec, stamp.nanosec) == (0, 0)
    node.destroy_node()


def test_pause_and_reset_services(standin, hydro):
    from std_srvs.srv import SetBool, Trigger
    node = _node(standin, scene_file=str(hydro))
    assert set(node.services) == {"~/reset", "~/pause", "~/save"}
    assert node.services["~/save"][0] is Trigger
    assert node.services["~/reset"][0] is Trigger
    pause_type, pause = node.services["~/pause"]
    assert pause_type is SetBool
    tick = node.timers[0][1]
    tick()
    steps = node.core.world.step_count
    assert steps == 10
    r = pause(SetBool.Request(data=True), SetBool.Response())
    assert r.success and r.message.startswith("paused")
    tick()
    assert node.core.world.step_count == steps   # paused: no step
    r = pause(SetBool.Request(data=False), SetBool.Response())
    assert r.success and r.message.startswith("running")
    tick()
    assert node.core.world.step_count == steps + 10
    _, reset = node.services["~/reset"]
    r = reset(Trigger.Request(), Trigger.Response())
    assert r.success and "800 fluid particles at t = 0" in r.message
    assert node.core.world.step_count == 0 and node.core.world.time == 0
    node.destroy_node()


def test_missing_scene_file_is_refused(standin):
    with pytest.raises(ValueError, match="scene_file"):
        _node(standin)


@pytest.mark.parametrize("shut_down", [True, False])
def test_main_after_a_shutdown_from_outside(standin, hydro, monkeypatch,
                                            shut_down):
    """rclpy's SIGINT handler shuts the context down from a thread of its
    own; a timer callback publishing at that moment fails and spin raises
    its error (seen on the real rclpy under load: RCLError "publisher's
    context is invalid", a traceback and status 1 after Ctrl-C). main
    then ends with status 0. The same error while the context is up is a
    fault of the node's, and propagates."""
    state = {"ok": True}

    def spin(node):
        state["ok"] = not shut_down     # the handler's thread got there
        raise RuntimeError("Failed to publish: publisher's context is "
                           "invalid")

    rclpy = sys.modules["rclpy"]
    for name, value in dict(init=lambda args=None: None, spin=spin,
                            ok=lambda: state["ok"],
                            shutdown=lambda: state.update(ok=False)).items():
        monkeypatch.setattr(rclpy, name, value, raising=False)
    executors = types.ModuleType("rclpy.executors")
    executors.ExternalShutdownException = type(
        "ExternalShutdownException", (Exception,), {})
    monkeypatch.setitem(sys.modules, "rclpy.executors", executors)
    standin.overrides = {"scene_file": str(hydro)}
    from sph_bridge.node import main
    if shut_down:
        assert main() == 0
    else:
        with pytest.raises(RuntimeError, match="context is invalid"):
            main()
    assert not state["ok"]              # shut down either way


def test_obstacle_wrench_publishers(standin, slab_tank):
    """One WrenchStamped and one PoseStamped publisher per obstacle,
    sph/obstacle_K/wrench and sph/obstacle_K/pose with the cloud's QoS,
    each tick's messages with the cloud's header; the fixed slab's pose
    is the centre of its box, (0.15, 0.06) (conftest.SLAB_TANK)."""
    node = _node(standin, scene_file=str(slab_tank), reliability="reliable")
    cloud, boundary, wrench, pose = node.publishers
    assert wrench.topic == "sph/obstacle_1/wrench"
    assert pose.topic == "sph/obstacle_1/pose"
    assert wrench.qos is cloud.qos and pose.qos is cloud.qos
    tick = node.timers[0][1]
    for _ in range(3):
        tick()
    assert len(wrench.messages) == 3 == len(pose.messages)
    assert wrench.messages[-1].header == cloud.messages[-1].header
    assert pose.messages[-1].header == cloud.messages[-1].header
    f, _ = node.core.world.body_wrench(1)
    assert wrench.messages[-1].wrench.force.y == f[1] < 0
    p = pose.messages[-1].pose.position
    assert (p.x, p.y, p.z) == pytest.approx((0.15, 0.06, 0.0), abs=1e-15)
    assert pose.messages[-1].pose.orientation.w == 1.0
    node.destroy_node()
