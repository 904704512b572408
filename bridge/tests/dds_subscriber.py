"""A second process for test_dds.py: subscribes to rt/<topic> as a ROS 2
node on Cyclone DDS would, takes N samples and prints a JSON summary of
them (field names, sizes, stamps, decoded points).

    python dds_subscriber.py TOPIC N TIMEOUT_S [DOMAIN_ID] [--latched]

--latched: a transient-local reader, which gets what the writer still
holds from before it joined (the boundary, as RViz would ask for it).

Discovery is two-sided: the writer can match this reader before this reader
matches the writer, and a sample sent in between is dropped here. So the
process says "ready" once its reader exists, and "matched" once the reader
sees a writer; the test publishes only after both."""

import json
import sys
import time

import numpy as np
from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

from sph_bridge.dds import PointCloud2_, ros_topic
from sph_bridge.pointcloud import POINT_DTYPE


def main():
    args = [a for a in sys.argv[1:] if a != "--latched"]
    latched = len(args) < len(sys.argv) - 1
    topic, n, timeout = args[0], int(args[1]), float(args[2])
    domain = int(args[3]) if len(args) > 3 else 0
    dp = DomainParticipant(domain)
    policies = [Policy.Reliability.Reliable(1_000_000_000),
                Policy.History.KeepAll]
    if latched:
        policies.append(Policy.Durability.TransientLocal)
    reader = DataReader(dp, Topic(dp, ros_topic(topic), PointCloud2_),
                        Qos(*policies))
    print(json.dumps({"ready": True}), flush=True)
    deadline = time.monotonic() + timeout
    while not reader.get_matched_publications() and \
            time.monotonic() < deadline:
        time.sleep(0.01)
    print(json.dumps({"matched": len(reader.get_matched_publications())}),
          flush=True)
    got = []
    while len(got) < n and time.monotonic() < deadline:
        for s in reader.take(N=n - len(got)):
            pts = np.frombuffer(s.data, dtype=POINT_DTYPE)
            got.append({
                "fields": [f.name for f in s.fields],
                "offsets": [f.offset for f in s.fields],
                "width": s.width, "point_step": s.point_step,
                "row_step": s.row_step, "is_dense": s.is_dense,
                "frame_id": s.header.frame_id,
                "stamp": s.header.stamp.sec * 10**9 + s.header.stamp.nanosec,
                "x0": float(pts["x"][0]), "density0": float(pts["density"][0]),
                "pressure_max": float(pts["pressure"].max()),
                "bytes": len(s.data)})
        time.sleep(0.01)
    print(json.dumps({"samples": got}), flush=True)


if __name__ == "__main__":
    main()
