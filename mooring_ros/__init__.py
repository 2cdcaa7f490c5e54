"""mooring_ros: lumped-mass mooring lines for floating platforms, in and out of ROS 2."""
from ._numba_cache import configure as _configure_numba_cache

_configure_numba_cache()
