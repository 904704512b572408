"""colcon (ament_python) build of the sph_bridge ROS 2 package. libsph
itself is built by the repository's Makefile; point SPH_LIBRARY at
build/libsph.so (or install it where the loader finds it)."""

from glob import glob

from setuptools import setup

package = "sph_bridge"

setup(
    name=package,
    version="1.0.0",
    packages=[package],
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{package}"]),
        (f"share/{package}", ["package.xml"]),
        (f"share/{package}/launch", glob("launch/*.launch.py")),
        (f"share/{package}/rviz", glob("rviz/*.rviz")),
    ],
    install_requires=["setuptools", "numpy"],
    zip_safe=True,
    maintainer="libsph developers",
    maintainer_email="libsph@example.org",
    description="libsph particles as sensor_msgs/PointCloud2",
    license="MIT",
    tests_require=["pytest"],
    entry_points={
        "console_scripts": [
            "sph_bridge = sph_bridge.node:main",
            "sph_record = sph_bridge.record:main",
        ],
    },
)
