"""Seeing the grasp: marker content (no ROS), grasp recordings and figures."""
