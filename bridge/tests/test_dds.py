"""ROS-wire publishing over Cyclone DDS: the sample's CDR is byte-identical
to rosbags' ROS 2 serialisation, and a subscriber in a second process on
loopback receives N messages with the right fields and values."""

import json
import os
import pathlib
import subprocess
import sys
import time

import numpy as np
import pytest

dds = pytest.importorskip("sph_bridge.dds")

from sph_bridge.binding import World  # noqa: E402
from sph_bridge.pointcloud import CloudPacker, make_cloud, rosbags_family  # noqa: E402


def test_cdr_matches_ros(hydro):
    from rosbags.typesys import Stores, get_typestore
    ts = get_typestore(Stores.ROS2_JAZZY)
    with World(hydro) as w:
        data = CloudPacker().from_world(w)
        ours = dds.cloud_sample(data, 123_456_789_012, "sph").serialize()
        ref = ts.serialize_cdr(make_cloud(rosbags_family(ts), data,
                                          123_456_789_012, "sph"),
                               "sensor_msgs/msg/PointCloud2")
    assert ours == bytes(ref)
    assert dds.ros_topic("/sph/particles") == "rt/sph/particles"
    assert dds.PointCloud2_.__idl_typename__ == \
        "sensor_msgs::msg::dds_::PointCloud2_"


def test_subscriber_in_second_process(hydro, loopback_dds):
    n = 5
    topic = f"/sph/test_{os.getpid()}"   # apart from a concurrent run's
    sub = subprocess.Popen(
        [sys.executable, str(pathlib.Path(__file__).with_name(
            "dds_subscriber.py")), topic, str(n), "20"],
        stdout=subprocess.PIPE, text=True, env=loopback_dds)
    assert json.loads(sub.stdout.readline())["ready"]
    pub = dds.DdsPublisher(topic, depth=n)  # all n kept for resending
    deadline = time.monotonic() + 10
    while pub.matched() == 0 and time.monotonic() < deadline:
        time.sleep(0.05)
    assert pub.matched() == 1
    assert json.loads(sub.stdout.readline())["matched"] == 1
    with World(hydro) as w:
        packer = CloudPacker()
        sent = []
        for i in range(n):
            data = packer.from_world(w)
            sent.append((float(w.positions()[0, 0]), float(w.densities()[0])))
            pub.publish(data, 10**9 * (i + 1), "sph")
            w.step(5)
            time.sleep(0.05)
    out, _ = sub.communicate(timeout=30)
    got = json.loads(out.strip().splitlines()[-1])["samples"]
    assert len(got) == n
    for i, s in enumerate(got):
        assert s["fields"] == ["x", "y", "z", "density", "pressure", "speed"]
        assert s["offsets"] == [0, 4, 8, 12, 16, 20]
        assert (s["width"], s["point_step"], s["row_step"]) == \
            (800, 24, 800 * 24)
        assert s["is_dense"] and s["frame_id"] == "sph"
        assert s["stamp"] == 10**9 * (i + 1)
        assert s["x0"] == pytest.approx(np.float32(sent[i][0]))
        assert s["density0"] == pytest.approx(np.float32(sent[i][1]))
