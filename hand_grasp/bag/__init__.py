"""Bags: rosbag2 MCAP writing, reading and repair (no rclpy in the format code).

    errors.py    BagError
    registry.py  message types: full ros2msg definitions (schemas) and RIHS01 type hashes
    qos.py       QoS profiles in rosbag2's metadata layout
    metadata.py  metadata.yaml (version 9)
    writer.py    BagWriter: MCAP files, chunks written through, splits
    reader.py    open_bag, scan_file: sequential reads that survive damage
    repair.py    repair: summary, indexes and metadata.yaml rebuilt after a crash
    simclock.py  simulated time at a reception instant (the recorder's --use-sim-time)
    msgtypes.py  the Python class of a type name (generated message packages)
"""
from __future__ import annotations

from .errors import BagError
from .metadata import TopicInfo
from .qos import default_qos
from .reader import Bag, BagMessage, open_bag, read_metadata_record, scan_file
from .registry import TypeRegistry
from .repair import repair
from .writer import BagWriter

__all__ = ['BagError', 'TopicInfo', 'default_qos', 'Bag', 'BagMessage', 'open_bag', 'read_metadata_record',
           'scan_file', 'TypeRegistry', 'repair', 'BagWriter']
