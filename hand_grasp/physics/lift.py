"""A scenario's lift in MuJoCo: close on the free workpiece (gravity off: it rests on a table), hold,
then switch gravity on in the hand frame (the hand lifts it, turned as lift.gravity says) and judge
whether the grasp holds it: held / slipped (mm) / dropped (docs/physics.md)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hand_grasp.scenario import Scenario
from hand_grasp.sim.quasistatic import SimConfig

from .engine import MujocoHandSim, PhysicsConfig

#: m: a part that moves less than this in the hand frame during the lift is held
HELD = 0.002
#: s, the engine's step of a scenario (MuJoCo's own is 0.2 ms)
DT = 1e-3


@dataclass(frozen=True)
class LiftResult:
    """What the lift did (SI)."""

    verdict: str                 # 'held', 'slipped' (still touched by a finger), 'dropped' (no finger touches it)
    moved: float                 # m, the workpiece's displacement in the hand frame during the lift
    closed: int                  # contacts finger link - workpiece at the end of the hold
    left: int                    # the same at the end of the lift
    force: float                 # N, their normal forces summed at the end of the hold

    def label(self) -> str:
        """'held', 'slipped (12.3 mm)', 'dropped'."""
        return f'slipped ({self.moved * 1000:.1f} mm)' if self.verdict == 'slipped' else self.verdict


def verdict(moved: float, touching: int) -> str:
    """held (moved < HELD m and touched), slipped (touched), dropped (no finger link touches it)."""
    if touching == 0:
        return 'dropped'
    return 'held' if moved < HELD else 'slipped'


def lift(scn: Scenario, lift_time: float | None = None) -> LiftResult:
    """Run the scenario's ramp and hold with f10 on the free workpiece, then its lift (``lift_time``
    s, default force.lift, else 1 s) with gravity ``scn.lift_gravity`` (m/s^2, hand frame)."""
    physics = PhysicsConfig(free=True, mass=scn.mass, friction=scn.friction, gravity=(0.0, 0.0, 0.0))
    sim = MujocoHandSim(scn.params, SimConfig(**scn.sim), scn.hand, scn.workpiece, physics)
    n_close = int(round(scn.hold_end / DT))
    for k in range(0, n_close, 10):             # the ramp resolved to 10 ms, the state observed as often
        sim.steps(np.asarray(scn.f10_at(k * DT)), DT, min(10, n_close - k))
    closed = sim.state
    x0 = sim.workpiece_position()
    sim.set_gravity(scn.lift_gravity)
    t = lift_time if lift_time is not None else (scn.durations['lift'] or 1.0)
    end = sim.steps(np.asarray(scn.f10), DT, int(round(t / DT)))
    moved = float(np.linalg.norm(sim.workpiece_position() - x0))
    touching = int(end.in_contact.sum())
    return LiftResult(verdict(moved, touching), moved, int(closed.in_contact.sum()), touching,
                      float(closed.force.sum()))
