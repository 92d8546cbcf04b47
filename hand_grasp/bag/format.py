"""The bag format's public names in one module, as before the split (kept for existing imports).

The code lives in small modules, one concern each, as rosbags splits its own: errors.py,
registry.py (message types, schemas, type hashes), qos.py, metadata.py (metadata.yaml),
writer.py, reader.py, repair.py. New code imports from ``hand_grasp.bag`` or those modules.
"""
from __future__ import annotations

from .errors import BagError
from .metadata import ROS_DISTRO, TopicInfo, write_metadata
from .qos import default_qos
from .reader import Bag, BagMessage, FileScan, open_bag, read_metadata_record, scan_file
from .registry import TypeRegistry
from .repair import repair
from .writer import COMPRESSION, BagWriter


def metadata_dict(bag: BagWriter) -> dict:
    """The metadata of a bag being written (BagWriter.metadata)."""
    return bag.metadata()


__all__ = ['BagError', 'ROS_DISTRO', 'TopicInfo', 'write_metadata', 'default_qos', 'Bag', 'BagMessage',
           'FileScan', 'open_bag', 'read_metadata_record', 'scan_file', 'TypeRegistry', 'repair', 'COMPRESSION',
           'BagWriter', 'metadata_dict']
