"""Where an obstacle is, as a geometry_msgs/PoseStamped.

World.body_position(k) gives the centre of the box obstacle K fills now:
the scene's box moved as it prescribes, or as gravity and the fluid move
a floating one (obstacle.density). Obstacles translate and never turn,
so the orientation is the identity quaternion (x, y, z, w) = (0, 0, 0, 1).
The pose is in the clouds' frame, so RViz's Pose display draws it where
the boundary cloud shows the box. The node publishes one per obstacle
(sph/obstacle_K/pose, K = 1, 2, ... in the scene's order) with each
cloud, with its stamp, beside its wrench (wrench.py).
"""

from __future__ import annotations

from .pointcloud import MessageFamily, make_header


def make_pose(family: MessageFamily, position, stamp_ns: int, frame_id: str):
    """A PoseStamped of family at position (a 3-vector), not turned."""
    return family.PoseStamped(
        header=make_header(family, stamp_ns, frame_id),
        pose=family.Pose(
            position=family.Point(x=float(position[0]),
                                  y=float(position[1]),
                                  z=float(position[2])),
            orientation=family.Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)))
