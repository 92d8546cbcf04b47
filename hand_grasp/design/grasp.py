"""One design closing on one part, judged as stability_monitor judges it.

:func:`grasp_part` is the only place that knows how the hand reaches rest: hand_sim's core stepped in
one compiled call (``hand_grasp.sim.grasp.grasp_to_rest``, the steps of ``HandSim.step``): f10
ramps from 0 to the holding force over ``Closing.ramp_time`` in steps of ``Closing.dt``, is then held
until every joint speed is below ``Closing.rest_speed`` (or ``Closing.max_time`` passes), in steps that
grow up to ``Closing.hold_dt_max`` while no joint moves more than ``Closing.step_motion`` in one: the
springs relax over 0.2 s or more, so most of the hold is a slow approach that short steps only
repeat (test_design_core: the verdicts of 1 kHz stepping on the shipped family; the closing in 1.7x
less time). The rest state is then judged by the monitor's core (``hand_grasp.monitor.core.Monitor``, default MonitorConfig) given the closed contacts
and their points, as hand_sim's contact_forces give them to stability_monitor: each finger's closed
contacts balance the joints they hold (model.evaluate_closed, the paper's f = J^-T T^T t when all four
are closed). Everything downstream (scores, studies, files) takes only the :class:`PartResult`.

The result is a pure function of the arguments (no clock, no randomness, no global state), so a
design scored in-process, on a local cluster or on a remote one gives the same numbers.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hand_grasp.hand import N_FINGERS, HandLayout
from hand_grasp.model import FingerParams
from hand_grasp.monitor.core import S_EJECTION_RISK, S_OK, FingerInput, GraspResult, Monitor, MonitorConfig, ParsedState
from hand_grasp.sim.grasp import grasp_to_rest
from hand_grasp.sim.quasistatic import HandSim, SimConfig

from .parts import Part

#: bumped whenever grasp_part's numbers change (a results file of an older evaluator is not resumed)
GRASP_METHOD = 'rest-monitor-4'
#: the monitor's statuses of a finger whose criterion was evaluated (others: undefined, singular, ...)
_JUDGED = (S_OK, S_EJECTION_RISK)


@dataclass(frozen=True)
class Closing:
    """How the stepping path reaches rest (s, rad/s). Only :func:`grasp_part` reads it."""

    dt: float = 5e-3            # s, time step of the ramp (and the shortest of the hold): fixed 5 ms steps
                                #    reach the rest state of 1 kHz stepping (hand_sim) at a fifth of the cost
    ramp_time: float = 0.2      # s, f10 rises linearly from 0 to the holding force
    max_time: float = 4.0       # s, bound of the closing (ramp included) when rest is not reached
    rest_speed: float = 1e-3    # rad/s: at rest when every |qdot| is below it (after the ramp)
    hold_dt_max: float = 0.02   # s, the longest step of the hold (dt: fixed steps, hand_sim's stepping)
    step_motion: float = 0.005  # rad, a hold step is as long as no joint moves by more than this in it

    def problem(self) -> str:
        """Why the settings are unusable ('' when they are fine); the message names the field."""
        for name in ('dt', 'ramp_time', 'max_time', 'rest_speed', 'hold_dt_max', 'step_motion'):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
                return f'{name}: must be a finite number > 0 (got {v!r})'
        if self.dt > 0.01:
            return f'dt: at most 0.01 s for the stepping to resolve the contacts (got {self.dt!r})'
        if self.hold_dt_max < self.dt:
            return f'hold_dt_max: at least dt = {self.dt!r} s (got {self.hold_dt_max!r})'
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


def judge(p: FingerParams, q: np.ndarray, position: np.ndarray, in_contact: np.ndarray, f10: float,
          hand: HandLayout | None = None) -> tuple[bool, float, np.ndarray, str, GraspResult]:
    """stability_monitor's verdict on a hand at rest.

    q (3, 4) rad, position (3, 4, 3) m contact points in the hand frame, in_contact bool (3, 4), f10 N.
    Returns (grasped, margin N, f (3, 4) N, error, the monitor's GraspResult): grasped when at least
    two fingers have a closed contact and the monitor finds each of them stable (every closed f_i >= 0,
    the configuration defined) and no two fingers interpenetrating; margin, the least f_i over the closed contacts (NaN when none closed
    or a holding finger is not defined); error, the messages of the holding fingers whose criterion
    is undefined ('' when none).
    """
    mon = Monitor(p, MonitorConfig(), hand=hand or HandLayout())
    state = ParsedState([FingerInput(np.asarray(q[i], float), float(f10), 'effort') for i in range(N_FINGERS)])
    res = mon.evaluate(state, np.asarray(in_contact, bool), np.asarray(position, float))
    holding = np.asarray(in_contact, bool).any(axis=1)
    f = np.stack([r.f for r in res.fingers])
    undefined = [res.fingers[i].message for i in range(N_FINGERS) if holding[i] and res.fingers[i].status
                 not in _JUDGED]
    closed_f = f[np.asarray(in_contact, bool)]
    # and no two fingers interpenetrating (the monitor's GraspResult.overlaps, at rest: issue 19)
    ok = bool(holding.sum() >= 2 and all(res.fingers[i].stable for i in range(N_FINGERS) if holding[i])
              and not res.overlaps)
    margin = float(np.min(closed_f)) if closed_f.size and not undefined else math.nan
    return ok, margin, f, '; '.join(undefined), res


def grasp_part(params: FingerParams, part: Part, *, f10: float, sim_config: SimConfig | None = None,
               hand: HandLayout | None = None, closing: Closing | None = None) -> PartResult:
    """Close the hand of design ``params`` on ``part`` under the holding force ``f10`` (N) to rest and
    judge the grasp (module docstring). ``sim_config`` and ``hand`` default to hand_sim's defaults."""
    closing = closing or Closing()
    hand = hand or HandLayout()
    sim = HandSim(params, sim_config or SimConfig(), hand, part.workpiece)
    rs = grasp_to_rest(sim, float(f10), closing.ramp_time, closing.max_time - closing.ramp_time, closing.dt,
                       closing.rest_speed, closing.hold_dt_max, closing.step_motion)
    in_contact = rs.in_contact
    grasped, margin, f, error, res = judge(params, rs.q, rs.position, in_contact, f10, hand)
    return PartResult(part=part.name, grasped=grasped, margin=margin,
                      contacts=tuple(int(c) for c in in_contact.sum(axis=1)), mode=res.grasp_mode, at_rest=rs.at_rest,
                      time=rs.t, q=rs.q, in_contact=in_contact, force=rs.force, f=f, position=rs.position, k=rs.k,
                      error=error)
