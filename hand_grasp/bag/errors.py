"""The one error of the bag code (no rclpy here)."""
from __future__ import annotations


class BagError(RuntimeError):
    """A bag that cannot be read or written as asked; the message names the file and the problem."""
