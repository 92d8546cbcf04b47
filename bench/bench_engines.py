"""Benchmark of hand_sim's two engines in-process (figures printed; nothing asserted): hand steps of
1 ms (hand_sim's default sim_rate) per second of wall time, the three fingers closing with 5 N on the
default cylinder (config/hand_stable.yaml), and the real-time factor at 1 kHz.

* quasistatic: HandSim.step, the state observed every step (as the node does);
* mujoco: MujocoHandSim.steps of 10 ms observed once (as the node at publish_rate 100 Hz), and
  observed every step; and MuJoCo's own mj_step per second (0.2 ms steps, 5 per hand step).

    ./run.sh exec python bench/bench_engines.py [--seconds 2]
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import mujoco

ROOT = Path(__file__).resolve().parents[1]


def rate(run, n: int) -> float:
    """Calls of ``run`` per second over n calls, after 5 warm-up calls."""
    for _ in range(5):
        run()
    t0 = time.perf_counter()
    for _ in range(n):
        run()
    return n / (time.perf_counter() - t0)


def main() -> None:
    from hand_grasp.model import load_params
    from hand_grasp.physics.engine import MujocoHandSim, PhysicsConfig
    from hand_grasp.sim.quasistatic import HandSim
    from hand_grasp.sim.workpiece import Workpiece
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--seconds', type=float, default=2.0, help='simulated seconds per measure (default 2)')
    a = ap.parse_args()
    p, wp = load_params(ROOT / 'config' / 'hand_stable.yaml'), Workpiece.make('cylinder')
    n = int(a.seconds / 1e-3)
    # each measure from the open hand, over the same closing (the contacts make the later steps dearer)
    qs = HandSim(p, workpiece=wp)
    q_rate = rate(lambda: qs.step(5.0, 1e-3), n)

    def fresh() -> MujocoHandSim:
        return MujocoHandSim(p, workpiece=wp, physics=PhysicsConfig(free=True))
    mj = fresh()
    batch = rate(lambda: mj.steps(5.0, 1e-3, 10), n // 10) * 10
    mj = fresh()
    each = rate(lambda: mj.step(5.0, 1e-3), n)
    mj = fresh()
    mj.data.ctrl[:3] = 5.0
    raw = rate(lambda: mujoco.mj_step(mj.model, mj.data), n * 5)
    print(f'quasistatic: {q_rate:,.0f} hand steps/s of 1 ms ({q_rate / 1000:.1f} x real time)')
    print(f'mujoco:      {batch:,.0f} hand steps/s of 1 ms observed every 10 ms ({batch / 1000:.2f} x real time), '
          f'{each:,.0f} observed every step; MuJoCo {raw:,.0f} mj_step/s of {mj.dt_engine * 1e3:g} ms '
          f'(nv {mj.model.nv}, 3 x 5 connects)')
    print(f'mujoco costs {q_rate / batch:.1f} x the quasistatic engine per simulated second')


if __name__ == '__main__':
    main()
