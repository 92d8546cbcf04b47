"""The hand in MuJoCo (numpy + mujoco, no rclpy): an MJCF generated from the design parameters, with
every link of the mechanism a body and the closed chains closed by equality constraints, and the
paper's criterion checked against the engine (docs/physics.md). Every point comes from hand_grasp.model.
"""
from .mjcf import BODIES, MjcfOptions, finger_mjcf, hand_mjcf
from .pose import close_loops, equality_jacobian, equality_violation, set_configuration

__all__ = ['BODIES', 'MjcfOptions', 'close_loops', 'equality_jacobian', 'equality_violation', 'finger_mjcf', 'hand_mjcf',
           'set_configuration']
