"""The hand in MuJoCo (numpy + mujoco, no rclpy): an MJCF generated from the design parameters, with
every link of the mechanism a body and the closed chains closed by equality constraints, and the
paper's criterion checked against the engine (docs/physics.md). Every point comes from hand_grasp.model.
"""
import importlib

# mujoco is imported with the first of these names used, not with the package: hand_sim reads
# hand_grasp.physics.config whichever engine it runs, and mujoco's import costs 0.13 s a process
_LAZY = {'BODIES': 'mjcf', 'MjcfOptions': 'mjcf', 'finger_mjcf': 'mjcf', 'hand_mjcf': 'mjcf',
         'close_loops': 'pose', 'equality_jacobian': 'pose', 'equality_violation': 'pose',
         'set_configuration': 'pose'}


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(f'.{_LAZY[name]}', __name__), name)
    raise AttributeError(f'module {__name__!r} has no attribute {name!r}')


__all__ = ['BODIES', 'MjcfOptions', 'close_loops', 'equality_jacobian', 'equality_violation', 'finger_mjcf', 'hand_mjcf',
           'set_configuration']
