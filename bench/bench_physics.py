"""Benchmark and full check of the criterion against MuJoCo (figures printed; nothing asserted).

For each design (config/hand.yaml, the Table; config/hand_stable.yaml) --n random configurations in
the joint limits at f10 = 1 N, and the same at f10 = 5 N: (a) the equilibrium residual, (b) the pin
forces where every f_i >= 0.05 N per N of f10, (c) the confusion matrix and its disagreements; the
site error of the loops closed; the MuJoCo step rate of one finger and of the hand (three fingers).
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import mujoco
import numpy as np

from hand_grasp.cli.physics_check import force_errors, summary
from hand_grasp.model import geometry, load_params
from hand_grasp.physics import hand_mjcf
from hand_grasp.physics.check import FingerRig, check_configurations, random_configurations

ROOT = Path(__file__).resolve().parents[1]


def site_error(rig: FingerRig, q: np.ndarray) -> float:
    """m, the largest |site - model point| of S1..S4 after setting q with the loops closed."""
    rig.pose(q)
    g = geometry(rig.p, q)
    return max(float(np.linalg.norm(rig.data.site(f'finger_1_S{k + 1}').xpos - g.S[k].value())) for k in range(4))


def steps_per_second(model: mujoco.MjModel, seconds: float = 2.0) -> float:
    """MuJoCo steps per second of ``model`` from its home configuration, actuators at 1 N."""
    data = mujoco.MjData(model)
    data.ctrl[:] = 1.0
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for _ in range(100):
            mujoco.mj_step(model, data)
        n += 100
    return n / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--n', type=int, default=1000, help='configurations per design and force (default 1000)')
    a = ap.parse_args()
    for name in ('hand.yaml', 'hand_stable.yaml'):
        p = load_params(ROOT / 'config' / name)
        rig = FingerRig(p)
        for f10 in (1.0, 5.0):
            q, f = random_configurations(p, a.n, seed=21, f10=f10)
            t0 = time.perf_counter()
            rows = [r for r in check_configurations(p, q, f, rig) if r is not None]
            dt = time.perf_counter() - t0
            err = force_errors(rows)
            print(f'== {name}, f10 = {f10:g} N: {len(rows)} configurations in {dt:.1f} s '
                  f'({dt / max(len(rows), 1) * 1e3:.1f} ms each); forces compared on {len(err)}')
            print(summary(rows, a.n))
        se = max(site_error(rig, qi) for qi in random_configurations(p, 200, seed=4)[0])
        print(f'== {name}: site error S1..S4 over 200 configurations: max {se:.2e} m')
        print(f'   steps/s: one finger {steps_per_second(rig.model):,.0f} '
              f'(timestep {rig.model.opt.timestep * 1e3:g} ms), '
              f'the hand {steps_per_second(mujoco.MjModel.from_xml_string(hand_mjcf(p))):,.0f}')


if __name__ == '__main__':
    main()
