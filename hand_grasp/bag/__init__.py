"""Bags: rosbag2 MCAP writing, reading and repair (no rclpy in the format code)."""
