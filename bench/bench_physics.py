"""Benchmark and full check of the criterion against MuJoCo (figures printed; nothing asserted).

For each design (config/hand.yaml, the Table; config/hand_stable.yaml) --n random configurations in
the joint limits at f10 = 1 N, and the same at f10 = 5 N: (a) the equilibrium residual, (b) the pin
forces where every f_i >= 0.05 N per N of f10, (c) the confusion matrix and its disagreements; the
site error of the loops closed; the MuJoCo step rate of one finger and of the hand (three fingers).
"""
from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

os.environ.setdefault('MUJOCO_GL', 'egl')            # off-screen rendering of --hand-png, no display needed
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from hand_grasp.cli.physics_check import force_errors, summary  # noqa: E402
from hand_grasp.hand import HandLayout  # noqa: E402
from hand_grasp.model import FingerParams, geometry, home, load_params  # noqa: E402
from hand_grasp.physics import hand_mjcf, set_configuration  # noqa: E402
from hand_grasp.physics.check import FingerRig, check_configurations, random_configurations  # noqa: E402
from hand_grasp.sim.workpiece import Workpiece  # noqa: E402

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


def hand_png(p: FingerParams, path: Path, f10: float = 5.0, seconds: float = 0.5) -> None:
    """The MJCF hand rendered by MuJoCo at home and after ``seconds`` of f10 (N) on a fixed cylinder."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    hand = HandLayout()
    model = mujoco.MjModel.from_xml_string(hand_mjcf(p, hand, workpiece=Workpiece.make('cylinder')))
    data = mujoco.MjData(model)
    for i in (1, 2, 3):
        set_configuration(model, data, p, home(p).q, finger=i, hand=hand)
    opt = mujoco.MjvOption()
    opt.geomgroup[:] = 1                              # the contact capsules (group 3) too
    renderer = mujoco.Renderer(model, 480, 640)
    images = []
    for phase in ('home', f'f10 = {f10:g} N for {seconds:g} s'):
        if phase != 'home':
            data.ctrl[:] = f10
            for _ in range(int(round(seconds / model.opt.timestep))):
                mujoco.mj_step(model, data)
        for azimuth, elevation in ((90, -10), (150, -35)):
            cam = mujoco.MjvCamera()
            cam.lookat[:], cam.distance, cam.azimuth, cam.elevation = (0, 0, 0.03), 0.35, azimuth, elevation
            renderer.update_scene(data, cam, opt)
            images.append((phase, renderer.render()))
    fig, axs = plt.subplots(2, 2, figsize=(12, 9))
    for ax, (title, im) in zip(axs.ravel(), images):
        ax.imshow(im)
        ax.set_title(f'{title}: {data.ncon if title != "home" else 0} contacts' if ax in axs[1] else title)
        ax.axis('off')
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--n', type=int, default=1000, help='configurations per design and force (default 1000)')
    ap.add_argument('--hand-png', help='also render the MJCF hand closing on a cylinder (EGL) to this PNG')
    a = ap.parse_args()
    if a.hand_png:
        hand_png(load_params(ROOT / 'config' / 'hand.yaml'), Path(a.hand_png))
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
