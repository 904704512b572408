"""The bridge's benchmark: for 2-D dam breaks of about 1e4, 1e5 and 1e6
particles, the time to build a PointCloud2 from the world (CloudPacker:
the library writes the fields as float32 into the cloud buffer), the same
packing done in numpy from float64 arrays (pointcloud.pack, np.pack), the
time to serialise it (rosbags' CDR, and Cyclone DDS's when installed), the
node's cost per publish on ROS 2's own rclpy when installed (build/venv-ros:
its snapshot of the world as rclpy's message; the same through rclpy's
generated constructor, which copies, as the node did before; and publish()
on rmw_fastrtps_cpp with no subscriber), and the end-to-end rate of simulate
(one step) + publish into a rosbag2 recorder. Medians of repeated runs;
times in ms.

    python -m sph_bridge.bench [--sizes 1e4,1e5,1e6] [--csv PATH]
"""

from __future__ import annotations

import argparse
import array
import statistics
import sys
import tempfile
import time

from . import options
from .binding import World
from .pointcloud import (POINT_STEP, CloudPacker, make_cloud, pack,
                         rosbags_family)
from .record import MSGTYPE, BagRecorder


def scene(n: float) -> str:
    cells = max(4, round((n / 2) ** 0.5))
    return ("[simulation]\ndimension = 2\n"
            f"spacing = {1.0 / cells!r}\ntime_step = 1e-4\nadaptive = true\n"
            "end_time = 1\n[fluid]\ndensity = 1000\nstiffness = 1.2e7\n"
            "viscosity = 3e-4\nboundary_viscosity = 0\n[container]\n"
            "min = 0 0\nmax = 4 3\n[fluid_block]\nmin = 0 0\nmax = 1 2\n")


def median_time(f, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def run(n: float, repeat: int, seconds: float):
    from rosbags.typesys import Stores, get_typestore
    ts = get_typestore(Stores.ROS2_JAZZY)
    fam = rosbags_family(ts)
    w = World(scene_text=scene(n))
    w.step(2)
    packer = CloudPacker()
    count = w.fluid_count

    def build():
        return make_cloud(fam, packer.from_world(w), 0, "sph")

    t_build = median_time(build, repeat)
    pos, vel, rho, p = w.positions(), w.velocities(), w.densities(), w.pressures()
    out = None

    def pack_only():
        nonlocal out
        out = pack(pos, rho, p, vel, out)

    t_pack = median_time(pack_only, repeat)
    msg = build()
    t_ser = median_time(lambda: ts.serialize_cdr(msg, MSGTYPE), repeat)
    t_dds = float("nan")
    try:
        from .dds import cloud_sample
        data = packer.from_world(w)
        sample = cloud_sample(data, 0, "sph")
        t_dds = median_time(sample.serialize, repeat)
    except ImportError:
        pass
    t_rclpy_build = t_rclpy_ctor = t_rclpy_pub = float("nan")
    try:
        import rclpy
        from sensor_msgs.msg import PointCloud2
        from .pointcloud import rclpy_family
    except ImportError:
        rclpy = None
    if rclpy is not None:
        rfam = rclpy_family()

        def rbuild():  # the node's snapshot and message
            return make_cloud(rfam, rfam.own(packer.from_world(w)), 0, "sph")

        t_rclpy_build = median_time(rbuild, repeat)

        def rbuild_ctor():  # the same through the generated constructor,
            # as the node did before: a copy for the snapshot, one into
            # array.array, and the constructor's own
            a = array.array("B")
            a.frombytes(packer.from_world(w).copy())
            return PointCloud2(data=a, height=1, width=count,
                               point_step=POINT_STEP,
                               row_step=POINT_STEP * count)

        t_rclpy_ctor = median_time(rbuild_ctor, repeat)
        ctx = rclpy.Context()
        rclpy.init(context=ctx)
        try:
            node = rclpy.create_node("sph_bench", context=ctx)
            pub = node.create_publisher(PointCloud2, "/sph/bench", 1)
            rmsg = rbuild()
            t_rclpy_pub = median_time(lambda: pub.publish(rmsg), repeat)
            node.destroy_node()
        finally:
            rclpy.shutdown(context=ctx)
    # end to end: one step and one recorded cloud a message
    with tempfile.TemporaryDirectory() as tmp:
        with BagRecorder(f"{tmp}/bag") as bag:
            t0 = time.perf_counter()
            msgs = 0
            step_s = 0.0
            while time.perf_counter() - t0 < seconds or msgs < 3:
                s0 = time.perf_counter()
                w.step()
                step_s += time.perf_counter() - s0
                bag.write_world(w)
                msgs += 1
            wall = time.perf_counter() - t0
    w.close()
    return dict(particles=count, build_ms=1e3 * t_build,
                pack_ms=1e3 * t_pack, serialize_ms=1e3 * t_ser,
                dds_serialize_ms=1e3 * t_dds,
                rclpy_build_ms=1e3 * t_rclpy_build,
                rclpy_ctor_ms=1e3 * t_rclpy_ctor,
                rclpy_publish_ms=1e3 * t_rclpy_pub, msgs_per_s=msgs / wall,
                step_share=step_s / wall, bytes=count * 24)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m sph_bridge.bench",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", type=options.sizes, default="1e4,1e5,1e6")
    ap.add_argument("--repeat", type=options.positive_count, default=21)
    ap.add_argument("--seconds", type=options.time_s, default=3.0,
                    help="wall time of each end-to-end run")
    ap.add_argument("--csv", type=options.writable_file, default=None)
    a = ap.parse_args(argv)
    rows = []
    print(f"{'particles':>9} {'build ms':>9} {'np.pack':>8} {'CDR ms':>8} "
          f"{'DDS ms':>8} {'rclpy':>8} {'ctor':>8} {'publish':>8} "
          f"{'msg/s':>8} "
          f"{'in step':>8}")
    for n in a.sizes:
        r = run(n, a.repeat if n < 5e5 else max(5, a.repeat // 4), a.seconds)
        rows.append(r)
        print(f"{r['particles']:>9} {r['build_ms']:>9.3f} {r['pack_ms']:>8.3f} "
              f"{r['serialize_ms']:>8.3f} {r['dds_serialize_ms']:>8.3f} "
              f"{r['rclpy_build_ms']:>8.3f} {r['rclpy_ctor_ms']:>8.3f} "
              f"{r['rclpy_publish_ms']:>8.3f} "
              f"{r['msgs_per_s']:>8.1f} {100 * r['step_share']:>7.0f}%",
              flush=True)
    if a.csv:
        try:
            with options.replaced(a.csv) as tmp, open(tmp, "w") as f:
                keys = list(rows[0])
                f.write(",".join(keys) + "\n")
                for r in rows:
                    f.write(",".join(f"{r[k]:.6g}" for k in keys) + "\n")
        except OSError as e:       # the table above keeps the figures
            print(f"bench: {options.os_error(e)}", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
