"""sph_bridge: Python access to libsph and a ROS 2 bridge for its particles.

Modules:
    binding     ctypes binding of include/sph.h (World, SphError)
    pointcloud  sensor_msgs/PointCloud2 layout of the particles (numpy only)
    core        the bridge node's logic, independent of ROS
    node        the rclpy node (ROS 2 Jazzy; imported only when used)
    record      rosbag2 (MCAP) recording without ROS
    dds         live ROS-wire publishing over Cyclone DDS without ROS
    vtk         reading the VTK frames the sph command writes
    render      pictures of frames or of a live world
    sweep       runs of a scene over values of one key
"""

__all__ = ["binding", "pointcloud", "core"]
