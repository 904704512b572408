"""The particles as a sensor_msgs/PointCloud2, with numpy only.

Layout: one point per particle, 24 bytes, little-endian float32 fields
    x (0), y (4), z (8; 0 in 2-D), density (12), pressure (16), speed (20)
height 1, width N, point_step 24, row_step 24 N, is_dense true, so RViz
can colour the cloud by any field.

make_cloud() builds the message from any family of message classes that
take ROS field names as keyword arguments: rclpy's generated classes
(rclpy_family) or rosbags' (rosbags_family). CloudPacker packs a world's
state into a reused buffer without per-particle Python work.
"""

from __future__ import annotations

import array
import dataclasses
import sys
from typing import Any, Callable

import numpy as np

FLOAT32 = 7  # sensor_msgs/PointField.FLOAT32
FIELD_NAMES = ("x", "y", "z", "density", "pressure", "speed")
POINT_STEP = 4 * len(FIELD_NAMES)
POINT_DTYPE = np.dtype({"names": list(FIELD_NAMES),
                        "formats": ["<f4"] * len(FIELD_NAMES),
                        "offsets": [4 * i for i in range(len(FIELD_NAMES))],
                        "itemsize": POINT_STEP})


@dataclasses.dataclass(frozen=True)
class MessageFamily:
    """The classes a PointCloud2 is made of, and how its data field wants
    the bytes. PointCloud2(**fields) makes the message; data(u8) is what
    its data field takes for packed bytes u8 (rclpy: an array.array('B');
    rosbags: the uint8 ndarray); own(u8) is an owned copy in that form,
    which data() and the message keep as it is (no further copy), so one
    snapshot of the particles can go into several messages."""
    PointCloud2: Callable[..., Any]
    PointField: Any
    Header: Any
    Time: Any
    data: Callable[[Any], Any]
    own: Callable[[np.ndarray], Any]
    # geometry_msgs, for the forces on obstacles (wrench.py)
    WrenchStamped: Any = None
    Wrench: Any = None
    Vector3: Any = None
    # and where they are (pose.py)
    PoseStamped: Any = None
    Pose: Any = None
    Point: Any = None
    Quaternion: Any = None


def rosbags_family(typestore=None) -> MessageFamily:
    """rosbags' ROS 2 Jazzy message classes."""
    if typestore is None:
        from rosbags.typesys import Stores, get_typestore
        typestore = get_typestore(Stores.ROS2_JAZZY)
    t = typestore.types
    return MessageFamily(t["sensor_msgs/msg/PointCloud2"],
                         t["sensor_msgs/msg/PointField"],
                         t["std_msgs/msg/Header"],
                         t["builtin_interfaces/msg/Time"],
                         lambda u8: u8, lambda u8: u8.copy(),
                         t["geometry_msgs/msg/WrenchStamped"],
                         t["geometry_msgs/msg/Wrench"],
                         t["geometry_msgs/msg/Vector3"],
                         t["geometry_msgs/msg/PoseStamped"],
                         t["geometry_msgs/msg/Pose"],
                         t["geometry_msgs/msg/Point"],
                         t["geometry_msgs/msg/Quaternion"])


def rclpy_family() -> MessageFamily:
    """rclpy's generated classes (ROS 2 Jazzy). Their data field keeps an
    array.array('B'); an ndarray or memoryview would be converted element
    by element. The generated constructor copies the array it is given,
    but the data setter with field checks on keeps it as it is: the
    cloud is made without data, then given it. At 1e6 particles the
    snapshot as a message takes 10.9 ms this way and 38.6 ms through the
    constructor (make bench-bridge, tests/bench/12-bridge-rclpy.csv)."""
    from builtin_interfaces.msg import Time
    from geometry_msgs.msg import (Point, Pose, PoseStamped, Quaternion,
                                   Vector3, Wrench, WrenchStamped)
    from sensor_msgs.msg import PointCloud2, PointField
    from std_msgs.msg import Header

    def own(u8):
        a = array.array("B")
        a.frombytes(u8)  # one bulk copy from the buffer
        return a

    def data(d):
        return d if isinstance(d, array.array) else own(d)

    def cloud(data, **fields):
        msg = PointCloud2(check_fields=True, **fields)
        msg.data = data  # checked and kept, not copied
        return msg
    return MessageFamily(cloud, PointField, Header, Time, data, own,
                         WrenchStamped, Wrench, Vector3, PoseStamped, Pose,
                         Point, Quaternion)


def point_fields(family: MessageFamily) -> list:
    return [family.PointField(name=n, offset=4 * i, datatype=FLOAT32, count=1)
            for i, n in enumerate(FIELD_NAMES)]


def make_header(family: MessageFamily, stamp_ns: int, frame_id: str):
    """A std_msgs/Header of family: the stamp in ns, and the frame."""
    stamp = family.Time(sec=int(stamp_ns // 1_000_000_000),
                        nanosec=int(stamp_ns % 1_000_000_000))
    return family.Header(stamp=stamp, frame_id=frame_id)


def make_cloud(family: MessageFamily, data, stamp_ns: int,
               frame_id: str, fields=None):
    """A PointCloud2 of family holding the packed points data: a uint8
    array of N * 24 bytes, as CloudPacker makes, or family.own's copy of
    one, which the message then holds as it is."""
    n = len(data) // POINT_STEP
    return family.PointCloud2(
        header=make_header(family, stamp_ns, frame_id),
        height=1, width=n, fields=fields if fields is not None
        else point_fields(family),
        is_bigendian=False, point_step=POINT_STEP, row_step=POINT_STEP * n,
        data=family.data(data), is_dense=True)


def pack(positions, densities, pressures, velocities, out=None) -> np.ndarray:
    """Packs (n, 3) positions, n densities, n pressures and (n, 3)
    velocities into n points; returns the (n, 6) little-endian float32
    array (out, if given, is reused)."""
    n = len(positions)
    if out is None or out.shape != (n, len(FIELD_NAMES)):
        out = np.empty((n, len(FIELD_NAMES)), dtype="<f4")
    out[:, 0:3] = positions
    out[:, 3] = densities
    out[:, 4] = pressures
    v = velocities
    out[:, 5] = np.sqrt(v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1]
                        + v[:, 2] * v[:, 2])
    return out


def unpack(data) -> np.ndarray:
    """The points of a PointCloud2 data field as a structured array."""
    return np.frombuffer(bytes(data) if not isinstance(data, np.ndarray)
                         else data.tobytes(), dtype=POINT_DTYPE)


class CloudPacker:
    """Packs a world's particles into a reused buffer: the library writes
    each field as float32 straight into its column (sph_world_read_f32),
    so no per-particle work happens in Python and numpy only views it."""

    def __init__(self):
        self.points = np.empty((0, len(FIELD_NAMES)), dtype=np.float32)

    def from_world(self, world, kind: int = 0) -> np.ndarray:
        """The packed points of a world (kind 0 fluid, 1 boundary) as a
        uint8 array of 24 bytes a point; it is a view of an internal buffer
        that the next call overwrites."""
        n = world.count(kind)
        if self.points.shape[0] != n:
            self.points = np.empty((n, len(FIELD_NAMES)), dtype=np.float32)
        pts = self.points
        world.read_f32("position", pts, 0, kind)
        world.read_f32("density", pts, 3, kind)
        world.read_f32("pressure", pts, 4, kind)
        world.read_f32("speed", pts, 5, kind)
        if sys.byteorder == "big":  # the cloud is little-endian
            pts.byteswap(inplace=True)
        return pts.reshape(-1).view(np.uint8)
