"""The fluid's force on an obstacle as a geometry_msgs/WrenchStamped.

World.body_wrench(k) gives the force [N; N/m in 2-D] and its torque about
the world's origin, which is the origin of the clouds' frame: a
WrenchStamped in that frame means exactly this (force and torque at the
frame's origin), so RViz's Wrench display and tf transforms read it
as it is. The node publishes one per obstacle (sph/obstacle_K/wrench,
K = 1, 2, ... in the scene's order) with each cloud, with its stamp.
"""

from __future__ import annotations

from .pointcloud import MessageFamily, make_header


def make_wrench(family: MessageFamily, force, torque, stamp_ns: int,
                frame_id: str):
    """A WrenchStamped of family from two 3-vectors."""
    def vec(v):
        return family.Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2]))
    return family.WrenchStamped(
        header=make_header(family, stamp_ns, frame_id),
        wrench=family.Wrench(force=vec(force), torque=vec(torque)))
