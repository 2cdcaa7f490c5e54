"""mooring_ros: an ament_python package (colcon build) that also installs with pip."""
from glob import glob

from setuptools import find_packages, setup

package_name = "mooring_ros"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test", "test.*"]),
    # the message definitions the rclpy-free bag layer writes (mooring_ros/bag/codec.py)
    package_data={"mooring_ros.bag": ["schemas.json"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{package_name}"]),
        (f"share/{package_name}", ["package.xml"]),
        (f"share/{package_name}/config", sorted(glob("config/*.yaml") + glob("config/*.xml"))),
        (f"share/{package_name}/config/moordyn", sorted(glob("config/moordyn/*.dat"))),
        (f"share/{package_name}/config/platforms", sorted(glob("config/platforms/*.yaml"))),
        (f"share/{package_name}/launch", sorted(glob("launch/*.launch.py"))),
    ],
    # The ROS 2 wheels (rclpy, message packages, RMW) are deliberately not listed here: a user
    # with an apt ROS install must not get a second rclpy. See requirements/ros.txt.
    install_requires=["setuptools", "numpy>=1.24", "PyYAML>=6.0", "numba>=0.59",
                      # network statics (sparse Newton): scipy
                      "scipy>=1.11",
                      # load studies (mooring_ros loads / batch): rainflow counting, Dask,
                      # Parquet summaries, progress bars
                      "rainflow>=3.2.0", "dask>=2026.11.0", "distributed>=2026.11.0",
                      "pyarrow>=26.0.1", "tqdm>=4.70.1",
                      # bags (MCAP) without rclpy: the container and the CDR codec
                      "mcap>=1.6.0", "mcap-ros2-support>=0.6.0"],
    extras_require={
        "plot": ["matplotlib>=3.11.2"],
        "slurm": ["dask-jobqueue>=0.9.0"],
        "ros": ["ros-jazzy-rclpy", "ros-jazzy-common-interfaces", "ros-jazzy-rmw-fastrtps-cpp"],
    },
    zip_safe=True,
    maintainer="mooring_ros maintainers",
    maintainer_email="maintainers@example.com",
    description="Lumped-mass mooring line dynamics for ROS 2 software-in-the-loop graphs",
    license="Apache-2.0",
    tests_require=["pytest"],
    entry_points={
        "console_scripts": [
            "mooring_ros = mooring_ros.cli:main",
            "mooring_node = mooring_ros.ros.node:main",
            "platform_motion = mooring_ros.ros.motion_publisher:main",
            "mooring_demo = mooring_ros.ros.demo:main",
            "mooring_recorder = mooring_ros.ros.recorder:main",
            "floating_platform = mooring_ros.ros.floating_platform:main",
        ],
    },
)
