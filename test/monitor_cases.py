"""Configurations for the monitor tests, chosen with the model (stable, unstable, singular)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from hand_grasp.model import Reason, evaluate, home, load_params
from hand_grasp.model.limits import joint_limits, out_of_range

# hand_stable.yaml with another Loop 3: see its header (a singular configuration inside the joint range)
STABLE_PARAMS = Path(__file__).resolve().parent / 'data' / 'hand_monitor_cases.yaml'


def cases():
    """(params, q_stable, q_unstable, q_singular), each q of shape (4,), inside the joint limits."""
    p = load_params(STABLE_PARAMS)
    h = home(p)
    axes = [np.linspace(h.theta1, h.theta1 + 0.6, 7), np.linspace(h.theta2 - 0.6, h.theta2 + 0.6, 13),
            np.linspace(h.theta6, h.theta6 + 1.4, 15), np.linspace(h.theta7, h.theta7 + 1.4, 15)]
    q = np.stack(np.meshgrid(*axes, indexing='ij'), -1).reshape(-1, 4)
    q = q[~out_of_range(p, q).any(-1)]
    c = evaluate(p, q)
    margin = np.where(c.valid, np.nan_to_num(np.min(c.f, -1), nan=-np.inf), -np.inf)
    q_stable = q[np.argmax(margin)]
    q_unstable = q[np.argmin(np.where(c.valid, margin, np.inf))]
    # a singular configuration inside the limits: theta1 where the actuator's line passes through the
    # flexion axis (dd0/dtheta1 = 0, T singular), found by bisection from home
    lo, hi = h.theta1, joint_limits(p)[0, 1]
    g0 = lambda t1: evaluate(p, np.array([t1, h.theta2, h.theta6, h.theta7])).g[0]  # noqa: E731
    assert g0(lo) > 0 > g0(hi)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if g0(mid) > 0 else (lo, mid)
    q_singular = np.array([lo, h.theta2, h.theta6, h.theta7])
    assert evaluate(p, q_singular).reason & Reason.SINGULAR_T and not out_of_range(p, q_singular).any()
    assert margin.max() > 0
    return p, q_stable, q_unstable, q_singular


def joint_state_arrays(qs, f10=1.0):
    """names, positions, velocities, efforts of a JointState for three fingers at configurations qs (3, 4)."""
    names, pos, eff = [], [], []
    for i, q in enumerate(qs, start=1):
        for j, v in zip(('theta1', 'theta2', 'theta6', 'theta7'), q):
            names.append(f'finger_{i}_{j}')
            pos.append(float(v))
            eff.append(0.0)
        names.append(f'finger_{i}_actuator')
        pos.append(0.1)
        eff.append(float(f10))
    return names, pos, [0.0] * len(names), eff
