"""ROS 2 nodes: one file per executable. They translate topics and parameters into calls of the core."""
