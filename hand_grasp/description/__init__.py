"""The robot description of the hand (numpy only, no rclpy): the mechanism as a tree of links with
every joint's value at a configuration (tree.py), and the URDF generated from the design parameters
and the hand layout (urdf.py). The joint names here are the ones hand_sim publishes."""
from .tree import ACTIVE, LINKS, PASSIVE, joint_names, passive_joint_state, tree_joint_values

__all__ = ['ACTIVE', 'LINKS', 'PASSIVE', 'joint_names', 'passive_joint_state', 'tree_joint_values']
