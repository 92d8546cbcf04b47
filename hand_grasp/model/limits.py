"""Joint ranges of the finger: the configurations the monitor accepts and the simulator's stops.

The paper gives no joint limits. The ranges below are offsets from home (rad), wide enough for the
grasps of the paper (closing by up to ~1.6 rad per joint, theta2 turning +-0.8 rad) and inside the
domain where every loop of the Table's design closes (docs/model.md).
"""
from __future__ import annotations

import numpy as np

from .geometry import home
from .params import FingerParams

JOINT_NAMES = ('theta1', 'theta2', 'theta6', 'theta7')
#: (min, max) offsets from home, rad, for theta1, theta2, theta6, theta7
LIMIT_OFFSETS = np.array([[-0.5, 1.6], [-0.8, 0.8], [-0.6, 1.8], [-0.6, 1.8]])


def joint_limits(p: FingerParams) -> np.ndarray:
    """rad, shape (4, 2): [min, max] of theta1, theta2, theta6, theta7."""
    return home(p).q[:, None] + LIMIT_OFFSETS


def out_of_range(p: FingerParams, q: np.ndarray) -> np.ndarray:
    """bool, shape q.shape: which angles of q (..., 4) lie outside :func:`joint_limits`."""
    lim = joint_limits(p)
    q = np.asarray(q, dtype=float)
    return (q < lim[:, 0]) | (q > lim[:, 1])
