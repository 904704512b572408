"""The rclpy node sph_bridge (ROS 2 Jazzy): runs a libsph scene and
publishes its particles as sensor_msgs/PointCloud2.

    ros2 run sph_bridge sph_bridge --ros-args -p scene_file:=/path/scene.ini
    ros2 launch sph_bridge sph.launch.py scene_file:=/path/scene.ini

Parameters: scene_file (read-only), topic (sph/particles), frame_id (sph),
publish_rate [Hz], steps_per_publish, realtime_factor, reliability
(reliable | best_effort; keep-last 1), threads, threaded (auto | always |
never), publish_clock (false: stamps from the node's clock; true: the
simulation's time on /clock, and as the stamps), checkpoint (the file
~/save writes), restart (a checkpoint of this scene to start from).
publish_rate, steps_per_publish, realtime_factor, frame_id and checkpoint
may be changed while it runs (ros2 param set); the others are read-only. The boundary is
published on /sph/boundary with transient-local durability, so late
subscribers get it: once per world, or with dynamic walls
(fluid.boundary_pressure = dynamic or extrapolated) or a moving obstacle
(obstacle.velocity, obstacle.amplitude) with each new state, stamped as its
fluid cloud. A scene's obstacles get the fluid's force and torque on them
with each cloud (geometry_msgs/WrenchStamped on sph/obstacle_K/wrench,
K = 1, 2, ..., about the frame's origin; the cloud's QoS), and where they
are (geometry_msgs/PoseStamped on sph/obstacle_K/pose: the centre of the
box, which moves with a prescribed or floating obstacle; not turned).
Services: ~/reset (std_srvs/Trigger: back to the start state), ~/pause
(std_srvs/SetBool) and ~/save (std_srvs/Trigger: the state to the
checkpoint file).

All the logic is in core.BridgeCore, tested without ROS; this layer only
maps it onto rclpy (tests/test_node_standin.py checks the mapping against
a stand-in for rclpy; tests/test_node.py runs it on ROS 2's own rclpy).
"""

from __future__ import annotations

import dataclasses
import sys

from .binding import SphError
from .core import BridgeCore, BridgeParams
from .pointcloud import rclpy_family


DESCRIPTIONS = {
    "scene_file": "libsph scene file (INI)",
    "topic": "topic of the fluid's PointCloud2 (relative: in the namespace)",
    "frame_id": "frame of the clouds",
    "publish_rate": "clouds a second [Hz]",
    "steps_per_publish": "steps a tick when realtime_factor = 0",
    "realtime_factor": "simulated seconds per wall second (0: by steps)",
    "reliability": "reliable | best_effort",
    "threads": "OpenMP threads (0: default)",
    "threaded": "auto | always | never: stepping in a worker thread",
    "publish_clock": "the simulation's time on /clock and as the stamps",
    "checkpoint": "the file ~/save writes the state to",
    "restart": "a checkpoint of this scene to start (and reset) from",
}


def _make_node():
    import rclpy
    from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
    from rclpy.node import Node
    from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile,
                           ReliabilityPolicy)
    from builtin_interfaces.msg import Time
    from rosgraph_msgs.msg import Clock
    from geometry_msgs.msg import PoseStamped, WrenchStamped
    from sensor_msgs.msg import PointCloud2
    from std_srvs.srv import SetBool, Trigger

    class SphBridgeNode(Node):
        def __init__(self):
            super().__init__("sph_bridge")
            # dynamic typing: publish_rate:=30 is an integer to ROS, and
            # BridgeParams.from_values converts it or names the key
            d = BridgeParams()
            names = [f.name for f in dataclasses.fields(d)
                     if f.name not in ("boundary_topic", "wrench_topic",
                                       "pose_topic")]
            for name in names:
                self.declare_parameter(name, getattr(d, name),
                                       ParameterDescriptor(
                    dynamic_typing=True, description=DESCRIPTIONS[name],
                    read_only=name not in BridgeCore.LIVE))
            self._names = names
            params = BridgeParams.from_values(
                {n: self.get_parameter(n).value for n in names})
            qos = QoSProfile(
                history=HistoryPolicy.KEEP_LAST, depth=1,
                reliability=ReliabilityPolicy.RELIABLE
                if params.reliability == "reliable"
                else ReliabilityPolicy.BEST_EFFORT)
            latched = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                                 reliability=ReliabilityPolicy.RELIABLE,
                                 durability=DurabilityPolicy.TRANSIENT_LOCAL)
            self.cloud_pub = self.create_publisher(PointCloud2, params.topic,
                                                   qos)
            self.boundary_pub = self.create_publisher(
                PointCloud2, params.boundary_topic, latched)
            self.clock_pub = None
            if params.publish_clock:
                # reliable keep-last 1: rclpy's and rclcpp's time sources
                # (best effort) match it, and so do reliable readers
                self.clock_pub = self.create_publisher(
                    Clock, "/clock", QoSProfile(
                        history=HistoryPolicy.KEEP_LAST, depth=1,
                        reliability=ReliabilityPolicy.RELIABLE))
            self.wrench_pubs = []  # filled once the world is made
            self.pose_pubs = []
            self.core = BridgeCore(
                params, rclpy_family(), self.cloud_pub.publish,
                self.boundary_pub.publish,
                clock=lambda: self.get_clock().now().nanoseconds,
                publish_time=self._publish_time,
                publish_wrench=self._publish_wrench,
                publish_pose=self._publish_pose)
            self.wrench_pubs = [
                self.create_publisher(WrenchStamped,
                                      params.wrench_topic.format(k=k), qos)
                for k in range(1, self.core.obstacles + 1)]
            self.pose_pubs = [
                self.create_publisher(PoseStamped,
                                      params.pose_topic.format(k=k), qos)
                for k in range(1, self.core.obstacles + 1)]
            self.create_service(Trigger, "~/reset", self._reset)
            self.create_service(SetBool, "~/pause", self._pause)
            self.create_service(Trigger, "~/save", self._save)
            self.timer = self.create_timer(self.core.period, self._tick)
            self.add_on_set_parameters_callback(self._on_set_parameters)
            w = self.core.world
            self.get_logger().info(
                f"{params.scene_file}: {w.fluid_count} fluid, "
                f"{w.boundary_count} boundary particles, publishing "
                f"{self.cloud_pub.topic_name} at {params.publish_rate:g} Hz")

        def _tick(self):
            self.core.tick()
            if self.core.error:
                self.get_logger().error(self.core.error, once=True)

        def _on_set_parameters(self, changes):
            """`ros2 param set` on a live parameter: checked as a whole,
            then applied (the others are read-only)."""
            values = {n: self.get_parameter(n).value for n in self._names}
            values.update({c.name: c.value for c in changes})
            try:
                params = BridgeParams.from_values(values)
                self.core.update(params)
            except ValueError as e:
                return SetParametersResult(successful=False, reason=str(e))
            self.timer.timer_period_ns = round(1e9 * self.core.period)
            return SetParametersResult(successful=True)

        def _publish_wrench(self, k, msg):
            self.wrench_pubs[k - 1].publish(msg)

        def _publish_pose(self, k, msg):
            self.pose_pubs[k - 1].publish(msg)

        def _publish_time(self, ns):
            self.clock_pub.publish(Clock(clock=Time(
                sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)))

        def _reset(self, request, response):
            response.success, response.message = self.core.reset()
            return response

        def _pause(self, request, response):
            response.success, response.message = \
                self.core.set_paused(request.data)
            return response

        def _save(self, request, response):
            response.success, response.message = self.core.save()
            return response

        def destroy_node(self):
            self.core.stop()
            return super().destroy_node()

    return rclpy, SphBridgeNode


def main(args=None) -> int:
    rclpy, SphBridgeNode = _make_node()
    from rclpy.executors import ExternalShutdownException
    rclpy.init(args=args)
    node, status = None, 0
    try:
        node = SphBridgeNode()
        rclpy.spin(node)
    except (ValueError, SphError) as e:
        # bad parameters or scene: one line, exit 2 (as the sph command)
        rclpy.logging.get_logger("sph_bridge").error(str(e))
        status = 2
    except (KeyboardInterrupt, ExternalShutdownException):
        # Ctrl-C: rclpy's SIGINT handler shuts the context down, and spin
        # raises one or the other depending on where the signal found it
        pass  # shut down cleanly below
    except Exception:
        # the handler shuts the context down from a thread of its own, so
        # a callback running then can fail (a publish on the closed
        # context) and spin raises that: after a shutdown from outside it
        # is the end asked for, not the node's error
        if rclpy.ok():
            raise
    finally:
        if node is not None:
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return status


if __name__ == "__main__":
    sys.exit(main())
