"""The rclpy layer: runs only where ROS 2 (Jazzy) is installed and
sourced; everywhere else it is skipped, and its logic is tested through
core.BridgeCore (test_core.py)."""

import pytest

rclpy = pytest.importorskip("rclpy")


def test_node_publishes(hydro):
    from sensor_msgs.msg import PointCloud2

    from sph_bridge.node import _make_node
    _, SphBridgeNode = _make_node()
    rclpy.init(args=["--ros-args", "-p", f"scene_file:={hydro}",
                     "-p", "publish_rate:=50.0"])
    try:
        node = SphBridgeNode()
        got = []
        sub = node.create_subscription(PointCloud2, "/sph/particles",
                                       got.append, 1)
        for _ in range(50):
            rclpy.spin_once(node, timeout_sec=0.05)
            if got:
                break
        assert got and got[0].width == 800
        assert [f.name for f in got[0].fields][3] == "density"
        node.destroy_subscription(sub)
        node.destroy_node()
    finally:
        rclpy.shutdown()
