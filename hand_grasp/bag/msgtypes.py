"""The Python class of a ROS message type name (the generated message packages, not rclpy)."""
from __future__ import annotations

import importlib


def message_class(msgtype: str):
    """The class of 'pkg/msg/Name'; ImportError or AttributeError when this installation lacks it."""
    pkg, kind, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{pkg}.{kind}'), name)
