"""StepPacer: simulated time follows the clock, whatever the timer's period and jitter."""
from __future__ import annotations

import numpy as np
import pytest

from hand_grasp.sim.pacing import SimClock, StepPacer


@pytest.mark.parametrize('period', [0.0014, 0.01, 0.0333])
def test_simulated_time_follows_the_clock_with_jittered_ticks(period):
    dt = 0.001
    rng = np.random.default_rng(1)
    ticks = np.cumsum(period * (1 + 0.3 * rng.uniform(-1, 1, 3000)))   # timer late or early by 30 %
    p = StepPacer(dt)
    steps = np.cumsum([p.due(t) for t in ticks])
    sim = steps * dt
    behind = ticks - ticks[0] - sim
    # after every tick simulated time is at most one step behind the clock and never ahead
    assert behind.min() >= -1e-9 and behind.max() < dt + 1e-9
    assert p.skipped == 0.0


def test_a_period_of_1_4_steps_is_not_rounded_down():
    # a 50 Hz timer on a 70 Hz simulation: 1.4 steps per tick; rounding per tick would give 1
    p = StepPacer(1 / 70)
    n = sum(p.due(k / 50) for k in range(501))                          # 10 s of clock
    assert n in (699, 700)


def test_a_command_step_counts_towards_simulated_time():
    p = StepPacer(0.001)
    assert p.due(0.0) == 0
    assert p.due(0.0001, lead=True) == 1       # the command shows at once: simulated time 1 ms
    assert p.due(0.0005, lead=True) == 0       # already ahead of the clock: no second step
    assert p.due(0.0009) == 0                  # the timer tick that follows adds nothing
    assert p.due(0.0025) == 1                  # 2 ms simulated at 2.5 ms of clock
    # commands at 10 kHz for 1 s of clock on a 1 kHz simulation: at most one step ahead of the clock
    total = 2 + sum(p.due(0.0025 + k * 1e-4, lead=True) for k in range(1, 10_001))
    assert 0 < total * 0.001 - 1.0025 <= 0.001 + 1e-9


def test_a_long_stall_is_skipped_not_caught_up():
    p = StepPacer(0.001, max_catch_up=0.5)
    p.due(0.0)
    assert p.due(3.0) == 500                   # 0.5 s simulated, 2.5 s skipped
    assert p.skipped == pytest.approx(2.5)
    assert p.due(3.01) == 10                   # then in step with the clock again
    p.reset()
    assert p.due(100.0) == 0


def test_invalid_pacing_is_refused():
    with pytest.raises(ValueError, match='dt > 0'):
        StepPacer(0.0)
    with pytest.raises(ValueError, match='max_catch_up'):
        StepPacer(0.1, max_catch_up=0.01)


def test_sim_clock_counts_steps_and_targets_rtf_times_wall():
    c = SimClock(1e-3, 2.5)
    c.advance(1500)
    assert c.nanoseconds == 1_500_000_000 and c.seconds == 1.5
    assert c.target(4.0) == 10.0
    c.advance(10**9)                     # no drift from adding floats: one rounding of the count
    assert c.nanoseconds == (10**9 + 1500) * 10**6
    for bad in (0.0, -1.0, float('inf'), float('nan')):
        with pytest.raises(ValueError):
            SimClock(1e-3, bad)
    odd = SimClock(1e-3)
    odd.advance(1025)                    # 1025 * 1e-3 s is 1.02499999... in floating point: rounded, not cut
    assert odd.nanoseconds == 1_025_000_000
