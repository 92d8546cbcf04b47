"""Pacing a fixed-step simulation against a clock (plain Python, no ROS).

A node's timer fires at its own period, late or early; the simulator steps by a fixed dt. The pacer
says how many steps are due so that simulated time follows the clock exactly over time: the
fraction of a step left over at one tick is carried to the next, never dropped.
"""
from __future__ import annotations

import math


class StepPacer:
    """How many fixed steps of ``dt`` (s) bring simulated time up to a clock reading ``now`` (s).

    After a stall longer than ``max_catch_up`` (s) only that much is simulated and the rest of the
    gap is skipped (counted in ``skipped``, s): a simulator that tried to catch up a long stall at
    once would block its node.
    """

    def __init__(self, dt: float, max_catch_up: float = 0.5) -> None:
        if not dt > 0 or not max_catch_up >= dt:
            raise ValueError(f'StepPacer needs dt > 0 and max_catch_up >= dt, got {dt}, {max_catch_up}')
        self.dt = dt
        self.max_steps = int(max_catch_up / dt)
        self.anchor: float | None = None   # clock time that the simulated time corresponds to (s)
        self.skipped = 0.0

    def reset(self) -> None:
        """Forget the clock: the next call starts from its own reading."""
        self.anchor = None

    def due(self, now: float, lead: bool = False) -> int:
        """Steps to take now; the caller takes exactly that many.

        ``lead=False``: simulated time ends in (now - dt, now]. ``lead=True`` (a new command that must
        show at once): one step more unless already ahead, so it ends in (now, now + dt].
        """
        if self.anchor is None:
            self.anchor = now
        behind = now - self.anchor
        if behind < 0:
            return 0
        # 1e-9 of a step: a clock reading on the step grid must not lose that step to rounding
        n = math.floor(behind / self.dt + 1e-9) + (1 if lead else 0)
        if n > self.max_steps:
            self.skipped += behind - self.max_steps * self.dt
            self.anchor = now - self.max_steps * self.dt
            n = self.max_steps
        self.anchor += n * self.dt
        return n


class SimClock:
    """The simulated time of a simulator that publishes its own clock (/clock): the steps it has taken
    times ``dt`` (s), never reset (a reset of the hand does not send the clock back), and the reading
    ``target(wall)`` = real_time_factor × wall (s) that a StepPacer follows, so that simulated time
    runs real_time_factor times as fast as the wall clock (as far as the stepping keeps up: a pacer
    that skips leaves the simulated time behind, it never jumps).
    """

    def __init__(self, dt: float, real_time_factor: float = 1.0) -> None:
        if not dt > 0 or not real_time_factor > 0 or not math.isfinite(real_time_factor):
            raise ValueError(f'SimClock needs dt > 0 and a finite real_time_factor > 0, got {dt}, {real_time_factor}')
        self.dt = dt
        self.real_time_factor = real_time_factor
        self.steps = 0

    def advance(self, n: int) -> None:
        """``n`` steps were taken."""
        self.steps += n

    @property
    def nanoseconds(self) -> int:
        """Simulated time, ns (rounded once from the step count: no drift over a long run)."""
        return round(self.steps * self.dt * 1e9)

    @property
    def seconds(self) -> float:
        return self.nanoseconds * 1e-9

    def target(self, wall: float) -> float:
        """The pacer's clock reading (s) at wall-clock time ``wall`` (s)."""
        return self.real_time_factor * wall
