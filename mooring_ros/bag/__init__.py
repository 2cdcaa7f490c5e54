"""rosbag2 (MCAP) bags without rclpy: reading (:mod:`.reader`), writing (:mod:`.writer`) and
the CDR codec (:mod:`.codec`). Used by ``loads``, ``batch``, ``viz`` and the ROS layer (which
adds rclpy's serialization for speed and for types not shipped here: ``mooring_ros.ros.bag``).
"""
from .errors import BagError
from .reader import ReadReport, mcap_file, read_attachment, read_messages, topics_of
from .writer import RECORD_ATTACHMENT, SEA_ATTACHMENT, BagWriter

__all__ = ["BagError", "BagWriter", "RECORD_ATTACHMENT", "ReadReport", "SEA_ATTACHMENT",
           "mcap_file", "read_attachment", "read_messages", "topics_of"]
