"""One design closing on one part, judged by the paper's criterion on the contacts that closed.

:func:`grasp_part` is the only place that knows how the hand reaches rest. For now it steps
hand_sim's core (``hand_grasp.sim.quasistatic.HandSim``): f10 ramps from 0 to the holding force
over ``Closing.ramp_time``, is then held until every joint speed is below ``Closing.rest_speed``
(or ``Closing.max_time`` passes), and the paper's criterion f = J^-T T^T t is evaluated at the final
configuration with the measured contact locations (closed contacts; the nominal k_i elsewhere, as
stability_monitor does). Everything downstream (scores, studies, files) takes only the
:class:`PartResult`, so a faster path to rest can replace the body of :func:`grasp_part` alone.

The result is a pure function of the arguments (no clock, no randomness, no global state), so a
design scored in-process, on a local cluster or on a remote one gives the same numbers.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hand_grasp.hand import N_FINGERS, THETA2_SIGNS, HandLayout
from hand_grasp.model import FingerParams, evaluate_at, home, reason_name
from hand_grasp.sim.quasistatic import HandSim, SimConfig

from .parts import Part

#: rad: |theta2 - home| of fingers 2 and 3 below which the grasp is neutral (stability_monitor's mode_threshold)
MODE_THRESHOLD = 0.05
#: bumped whenever grasp_part's numbers change (a results file of an older evaluator is not resumed)
GRASP_METHOD = 'stepping-1'


@dataclass(frozen=True)
class Closing:
    """How the stepping path reaches rest (s, rad/s). Only :func:`grasp_part` reads it."""

    dt: float = 5e-3            # s, time step: the rest state equals 1 kHz stepping's (hand_sim) on the
                                #    shipped family to 1e-4 N, penetration < 0.1 mm, at a fifth of the cost
    ramp_time: float = 0.2      # s, f10 rises linearly from 0 to the holding force
    max_time: float = 4.0       # s, bound of the closing (ramp included) when rest is not reached
    rest_speed: float = 1e-3    # rad/s: at rest when every |qdot| is below it (after the ramp)

    def problem(self) -> str:
        """Why the settings are unusable ('' when they are fine); the message names the field."""
        for name in ('dt', 'ramp_time', 'max_time', 'rest_speed'):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
                return f'{name}: must be a finite number > 0 (got {v!r})'
        if self.dt > 0.01:
            return f'dt: at most 0.01 s for the stepping to resolve the contacts (got {self.dt!r})'
        if self.ramp_time >= self.max_time:
            return f'ramp_time: must be less than max_time ({self.ramp_time!r} >= {self.max_time!r})'
        return ''


@dataclass
class PartResult:
    """The verdict of one design on one part (SI units; arrays per finger i = 0..2, contact 0..3)."""

    part: str                   # the part's name
    grasped: bool               # >= 2 fingers hold and every closed contact has f >= 0 (criterion valid)
    margin: float               # N, min f over the closed contacts (NaN when none closed or not valid)
    contacts: tuple[int, int, int]   # closed contacts per finger
    mode: str                   # 'neutral' | 'cylindrical' | 'spherical' | 'unknown' (fingers 2, 3 disagree)
    at_rest: bool               # every |qdot| < rest_speed when the closing ended
    time: float                 # s, simulated time of the closing
    q: np.ndarray = field(repr=False)            # rad, (3, 4) final joints
    in_contact: np.ndarray = field(repr=False)   # bool, (3, 4)
    force: np.ndarray = field(repr=False)        # N, (3, 4) contact forces of the simulator
    f: np.ndarray = field(repr=False)            # N, (3, 4) the criterion's f (NaN where not valid)
    position: np.ndarray = field(repr=False)     # m, (3, 4, 3) contact points, hand frame
    k: np.ndarray = field(repr=False)            # m, (3, 4) contact locations along the links
    error: str = ''             # why the criterion is undefined for a finger in contact ('' when defined)

    @property
    def fingers_holding(self) -> int:
        return int(sum(1 for c in self.contacts if c > 0))


def grasp_mode(theta2: np.ndarray, theta2_home: float, threshold: float = MODE_THRESHOLD) -> str:
    """The grasp mode from theta2 (3,) rad of the three fingers, as stability_monitor names it:
    theta2 of fingers 2 and 3 turned towards the cylindrical arrangement (THETA2_SIGNS) by at least
    ``threshold``, towards the spherical one, both within it (neutral), or neither (unknown)."""
    d = (np.asarray(theta2, float)[1:3] - theta2_home) * np.asarray(THETA2_SIGNS[1:3])
    if np.all(np.abs(d) < threshold):
        return 'neutral'
    if np.all(d >= threshold):
        return 'cylindrical'
    if np.all(d <= -threshold):
        return 'spherical'
    return 'unknown'


def judge(p: FingerParams, q: np.ndarray, k: np.ndarray, in_contact: np.ndarray, f10: float) -> tuple[
        bool, float, np.ndarray, str]:
    """The paper's criterion on the closed contacts of a hand at rest.

    q (3, 4) rad, k (3, 4) m measured contact locations, in_contact bool (3, 4), f10 N.
    Returns (grasped, margin N, f (3, 4) N, error): grasped when at least two fingers have a closed
    contact and every closed contact has f_i >= 0 (f = J^-T T^T t with J at the measured
    locations of the closed contacts, the nominal k_i of the open ones).
    """
    k_nominal = np.array([p.k1, p.k2, p.k3, p.k4])
    kk = np.where(in_contact, k, k_nominal)
    crit = evaluate_at(p, q, kk, np.full(N_FINGERS, float(f10)))
    holding = in_contact.any(axis=1)
    errors = [f'finger {i + 1}: {reason_name(int(crit.reason[i]))}' for i in range(N_FINGERS)
              if holding[i] and not crit.valid[i]]
    closed_f = crit.f[in_contact]
    ok = not errors and bool(np.all(closed_f >= 0.0))
    margin = float(np.min(closed_f)) if closed_f.size and not errors else math.nan
    return ok and int(holding.sum()) >= 2, margin, crit.f, '; '.join(errors)


def grasp_part(params: FingerParams, part: Part, *, f10: float, sim_config: SimConfig | None = None,
               hand: HandLayout | None = None, closing: Closing | None = None) -> PartResult:
    """Close the hand of design ``params`` on ``part`` under the holding force ``f10`` (N) to rest and
    judge the grasp (module docstring). ``sim_config`` and ``hand`` default to hand_sim's defaults.

    This is the one function to replace by a faster path to rest: the rest only reads its PartResult.
    """
    closing = closing or Closing()
    sim = HandSim(params, sim_config or SimConfig(), hand or HandLayout(), part.workpiece)
    n_ramp = max(1, int(round(closing.ramp_time / closing.dt)))
    n_max = max(n_ramp + 1, int(round(closing.max_time / closing.dt)))
    st = sim.state
    at_rest = False
    for n in range(n_max):
        st = sim.step(f10 * min(1.0, (n + 1) / n_ramp), closing.dt)
        if n + 1 >= n_ramp and float(np.max(np.abs(st.qdot))) < closing.rest_speed:
            at_rest = True
            break
    grasped, margin, f, error = judge(params, st.q, st.k, st.in_contact, f10)
    return PartResult(part=part.name, grasped=grasped, margin=margin,
                      contacts=tuple(int(c) for c in st.in_contact.sum(axis=1)),
                      mode=grasp_mode(st.q[:, 1], home(params).theta2), at_rest=at_rest, time=float(st.t),
                      q=st.q.copy(), in_contact=st.in_contact.copy(), force=st.force.copy(), f=f,
                      position=st.position.copy(), k=st.k.copy(), error=error)
