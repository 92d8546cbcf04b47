"""hand_grasp: model, simulator and ROS 2 nodes of a three-finger under-actuated hand."""
