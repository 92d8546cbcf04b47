"""A grasp as a time history: the hand closing on a workpiece under a force profile (no ROS).

The same stepping as hand_sim (HandSim.step at 1/sim_rate), recorded: which contact closed when, which
opened while the actuator pushed, the posture and the forces at the end of the hold, the return to
neutral after the release. docs/make_scenarios.py builds the scenario table of docs/sim.md from it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hand_grasp.hand import N_FINGERS

from .quasistatic import HandSim, HandState


@dataclass(frozen=True)
class ForceProfile:
    """f10 (N) over time: a linear ramp from 0 to ``hold`` in ``ramp`` s, held for ``hold_time`` s,
    then 0 for ``release`` s."""

    hold: float = 5.0
    ramp: float = 2.0
    hold_time: float = 1.5
    release: float = 3.0

    def validate(self) -> None:
        for name in ('hold', 'ramp', 'hold_time', 'release'):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"force profile '{name}': must be a finite number >= 0 (got {v!r})")

    @property
    def duration(self) -> float:
        """s, the whole profile."""
        return self.ramp + self.hold_time + self.release

    @property
    def hold_end(self) -> float:
        """s, when the release starts."""
        return self.ramp + self.hold_time

    def f10(self, t: float) -> float:
        """N at time t (s)."""
        if t < self.ramp:
            return self.hold * t / self.ramp
        return self.hold if t < self.hold_end else 0.0


@dataclass(frozen=True)
class ContactEvent:
    """A contact closing or opening: finger 1..3, contact 1..4 (S1..S4), time (s), force before (N)."""

    finger: int
    contact: int
    t: float
    closed: bool
    force_before: float
    f10: float


@dataclass
class GraspRecord:
    """What happened in a grasp; arrays sampled every ``every`` steps."""

    t: np.ndarray                     # s, (n,)
    f10: np.ndarray                   # N, (n,)
    q: np.ndarray                     # rad, (n, 3, 4)
    qdot: np.ndarray                  # rad/s, (n, 3, 4)
    force: np.ndarray                 # N, (n, 3, 4)
    in_contact: np.ndarray            # bool, (n, 3, 4)
    states: list[HandState]           # the sampled states themselves
    events: list[ContactEvent]        # every closing and opening, in time order (all steps)
    held: HandState                   # the state at the end of the hold
    released: HandState               # the state at the end of the release
    spring_torque_held: np.ndarray    # N m, (3, 4): -K (q - q_free) at the end of the hold
    first_contact: np.ndarray = field(default=None)  # s, (3, 4): first closing of each contact (nan: never)

    def order(self, finger: int) -> list[int]:
        """Contacts 1..4 of finger 1..3 in the order they first closed."""
        fc = self.first_contact[finger - 1]
        return [int(k) + 1 for k in np.argsort(fc, kind='stable') if np.isfinite(fc[k])]

    def opened_under_load(self) -> list[ContactEvent]:
        """Contacts that opened while the actuator pushed (f10 > 0): the transmission unloaded them."""
        return [e for e in self.events if not e.closed and e.f10 > 0]


def close_on(sim: HandSim, profile: ForceProfile = ForceProfile(), dt: float = 1e-3, every: int = 10) -> GraspRecord:
    """Run ``profile`` on ``sim`` (from its current state, normally open) with steps of dt s; record
    every ``every``-th state (hand_sim publishes at 100 Hz with steps of 1 ms: every = 10)."""
    profile.validate()
    n = int(round(profile.duration / dt))
    hold_step = int(round(profile.hold_end / dt))
    t0 = sim.t
    events: list[ContactEvent] = []
    first = np.full((N_FINGERS, 4), np.nan)
    prev = sim.state
    samples: list[HandState] = []
    held = prev
    tau_held = np.zeros((N_FINGERS, 4))
    for s in range(n):
        f = profile.f10((s + 0.5) * dt)
        st = sim.step(f, dt)
        t = st.t - t0
        changed = st.in_contact != prev.in_contact
        for i, k in zip(*np.nonzero(changed)):
            events.append(ContactEvent(int(i) + 1, int(k) + 1, t, bool(st.in_contact[i, k]),
                                       float(prev.force[i, k]), f))
            if st.in_contact[i, k] and not np.isfinite(first[i, k]):
                first[i, k] = t
        if s % every == 0 or s == n - 1:
            samples.append(st)
        if s == hold_step - 1:
            held, tau_held = st, sim.spring_torque.copy()
        prev = st
    return GraspRecord(t=np.array([x.t - t0 for x in samples]), f10=np.array([x.f10[0] for x in samples]),
                       q=np.stack([x.q for x in samples]), qdot=np.stack([x.qdot for x in samples]),
                       force=np.stack([x.force for x in samples]), in_contact=np.stack([x.in_contact for x in samples]),
                       states=samples, events=events, held=held, released=prev, spring_torque_held=tau_held,
                       first_contact=first)


@dataclass
class RestState:
    """A grasp stepped to rest in one compiled call (engine.grasp_to_rest)."""

    t: float                          # s, when it came to rest (or the time bound)
    q: np.ndarray                     # rad, (3, 4)
    force: np.ndarray                 # N, (3, 4)
    k: np.ndarray                     # m, (3, 4) contact locations along the links
    gap: np.ndarray                   # m, (3, 4)
    first_contact: np.ndarray         # s, (3, 4), nan: never
    position: np.ndarray              # m, (3, 4, 3) hand frame: contact points (the link's nominal point when open)
    at_rest: bool                     # every joint slower than rest_speed at t (else the time bound ended it)

    @property
    def in_contact(self) -> np.ndarray:
        """bool (3, 4): the closed contacts."""
        return self.force > 0.0


def grasp_to_rest(sim: HandSim, hold: float, ramp: float, max_hold: float = 2.0, dt: float = 1e-3,
                  rest_speed: float | None = None, dt_max: float | None = None,
                  step_motion: float = 0.01, screen: bool = True) -> RestState:
    """The grasp of ``sim`` (from its current state, at rest) with f10 ramped from 0 to ``hold`` N in
    ``ramp`` s, then held until every joint moves slower than rest_speed (rad/s; default the
    simulator's) or for ``max_hold`` s: the same steps as ``sim.step``, without Python in the loop.

    dt_max (s, default dt: fixed steps): during the hold, steps grow up to dt_max as long as no joint
    moves by more than ``step_motion`` rad in one (engine.grasp_to_rest). screen: the faces far from the
    workpiece sampled coarsely during the steps (engine._screened_gaps; the same states, faster)."""
    from .engine import Closing, new_links, new_rest, grasp_to_rest as run
    nf = sim.q.shape[0]
    plan = Closing(dt=float(dt), hold=float(hold), ramp=float(ramp), max_hold=float(max_hold),
                   rest_speed=float(sim.config.rest_speed if rest_speed is None else rest_speed),
                   dt_max=float(dt if dt_max is None else max(dt, dt_max)), step_motion=float(step_motion),
                   screen=bool(screen))
    out = new_rest(nf)
    t = run(sim.engine_hand, sim._wp, sim.engine_joints, plan, np.ascontiguousarray(sim.q), sim._buf, new_links(nf), out)
    n_ramp, n_hold = int(round(ramp / dt)), int(round(max_hold / dt))
    return RestState(float(t), out.q, out.force, out.k, out.gap, out.first, out.position,
                     bool(t < (n_ramp + n_hold - 0.5) * dt))
