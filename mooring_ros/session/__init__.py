"""The data path of ``mooring_node`` and ``mooring_ros replay`` without ROS: input checks,
multi-body sync, tick policy, warm-up, reset, output checks and the diagnostics values
(:class:`~.session.Session`). The ROS layer (``mooring_ros.ros.pipeline``) only decodes
messages into its inputs and encodes its outputs."""
from .diagnostics import ERROR, OK, STALE, WARN, Report
from .session import Publication, Session, copy_stamp
from .settings import PARAMS, REJECT_KINDS, defaults

__all__ = ["ERROR", "OK", "PARAMS", "Publication", "REJECT_KINDS", "Report", "STALE", "Session",
           "WARN", "copy_stamp", "defaults"]
