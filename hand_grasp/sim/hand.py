"""The hand layout now lives in :mod:`hand_grasp.hand` (shared by the simulator and the monitor).

This re-export keeps ``from .hand import ...`` in hand_grasp.sim.quasistatic working until the
simulator imports hand_grasp.hand itself; new code imports hand_grasp.hand.
"""
from hand_grasp.hand import MAX_ACTUATOR_FORCE, N_FINGERS, THETA2_SIGNS, HandLayout, actuator_force_problem

__all__ = ['MAX_ACTUATOR_FORCE', 'N_FINGERS', 'THETA2_SIGNS', 'HandLayout', 'actuator_force_problem']
