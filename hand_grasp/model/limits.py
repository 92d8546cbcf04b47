"""Joint ranges of the finger: the simulator's mechanical stops, and the configurations the monitor accepts.

The paper gives no joint limits; these are ours (docs/sim.md gives the reasons), as offsets from home
(rad): theta6 and theta7 stop at the straight finger (no hyperextension: their preloaded springs hold
them there until the actuator lifts them, so the proximal phalanx moves first) and close by up to
1.6 rad; theta1 opens by 0.4 rad (the open hand clears a 45 mm sphere) and closes by 1.2 rad, short of
the actuator's line passing through the flexion axis (T singular at +1.48 rad for the Table, +1.29 for
config/hand_stable.yaml); theta2 turns +-0.6 rad, past the cylindrical and spherical arrangements of
the palm (+-0.23 rad). The model is defined over the whole range (docs/model.md §1).
"""
from __future__ import annotations

import numpy as np

from .geometry import home
from .params import FingerParams

JOINT_NAMES = ('theta1', 'theta2', 'theta6', 'theta7')
#: (min, max) offsets from home, rad, for theta1, theta2, theta6, theta7
LIMIT_OFFSETS = np.array([[-0.4, 1.2], [-0.6, 0.6], [0.0, 1.6], [0.0, 1.6]])


def joint_limits(p: FingerParams) -> np.ndarray:
    """rad, shape (4, 2): [min, max] of theta1, theta2, theta6, theta7."""
    return home(p).q[:, None] + LIMIT_OFFSETS


def out_of_range(p: FingerParams, q: np.ndarray) -> np.ndarray:
    """bool, shape q.shape: which angles of q (..., 4) lie outside :func:`joint_limits`."""
    lim = joint_limits(p)
    q = np.asarray(q, dtype=float)
    return (q < lim[:, 0]) | (q > lim[:, 1])
