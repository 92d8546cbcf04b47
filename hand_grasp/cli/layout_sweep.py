"""layout_sweep: how deep the fingers interpenetrate against the palm layout (docs/sim.md, "Fingers meeting").

For each palm radius and finger spacing, the scenarios of config/scenarios/ (their designs, springs and
workpieces) are closed at each force to rest (hand_sim's core, ``sim.grasp.grasp_to_rest``) and the
deepest overlap of two fingers' links measured (hand_grasp.fingers): link thickness minus the least
distance between two link axes, m; below 0 the fingers clear each other by that much. ``--png`` draws
the depth against the spacing, one line per scenario and force, one panel per radius; ``--csv`` writes
the numbers.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from hand_grasp.fingers import link_distances, link_segments
from hand_grasp.hand import HandLayout
from hand_grasp.scenario import Scenario, load_scenario, scenarios_dir
from hand_grasp.sim.grasp import grasp_to_rest
from hand_grasp.sim.quasistatic import HandSim, SimConfig

FORCES = (1.0, 3.0, 5.0)        # N, the forces issue 19 checks every scenario at


def rest_depth(sc: Scenario, hand: HandLayout, f10: float) -> float:
    """m: the deepest interpenetration of two fingers at rest under f10 N (< 0: the least clearance)."""
    cfg = SimConfig(**sc.sim)
    rest = grasp_to_rest(HandSim(sc.params, cfg, hand, sc.workpiece), f10, 0.3, max_hold=4.0)
    return float(cfg.link_thickness - link_distances(link_segments(sc.params, hand, rest.q)).min())


def sweep(scenarios: list[Scenario], radii: np.ndarray, spacings: np.ndarray,
          forces: tuple[float, ...] = FORCES) -> np.ndarray:
    """m, (radii, spacings, scenarios, forces): :func:`rest_depth` of every combination (one simulation
    each: the closing is a compiled call per layout, not vectorizable across layouts)."""
    grid = [[[[rest_depth(sc, HandLayout(float(r), float(s)), f) for f in forces] for sc in scenarios]
             for s in spacings] for r in radii]
    return np.array(grid, float)


def figure(depth: np.ndarray, names: list[str], radii: np.ndarray, spacings: np.ndarray,
           forces: tuple[float, ...] = FORCES):
    """The depth (mm) against the spacing (mm), a panel per radius, a line per scenario and force."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(radii), figsize=(5.2 * len(radii), 4.2), sharey=True, squeeze=False)
    styles = ('-', '--', ':')
    for a, (ax, r) in enumerate(zip(axes[0], radii)):
        for k, name in enumerate(names):
            for j, f in enumerate(forces):
                ax.plot(spacings * 1e3, depth[a, :, k, j] * 1e3, styles[j % 3], color=f'C{k}', marker='o', ms=3,
                        label=f'{name} {f:g} N')
        ax.axhline(0.0, color='0.3', lw=0.8)
        ax.set_title(f'hand.palm_radius {r * 1e3:g} mm', fontsize=9)
        ax.set_xlabel('hand.finger_spacing (mm)')
    axes[0, 0].set_ylabel('deepest interpenetration (mm; < 0: clearance)')
    axes[0, -1].legend(fontsize=7, loc='best')
    fig.tight_layout()
    return fig


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='layout_sweep', description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--radii', type=float, nargs='+', default=[0.035, 0.045], help='m, hand.palm_radius values')
    ap.add_argument('--spacings', type=float, nargs='+', default=[0.05, 0.055, 0.06, 0.0625, 0.065, 0.07, 0.075, 0.08],
                    help='m, hand.finger_spacing values')
    ap.add_argument('--png', type=Path, help='write the figure here')
    ap.add_argument('--csv', type=Path, help='write radius, spacing, scenario, f10, depth (m) here')
    a = ap.parse_args(argv)
    scs = [load_scenario(p) for p in sorted(scenarios_dir().glob('*.yaml'))]
    radii, spacings = np.array(a.radii), np.array(a.spacings)
    depth = sweep(scs, radii, spacings)
    rows = [(r, s, sc.name, f, depth[i, j, k, n]) for i, r in enumerate(radii) for j, s in enumerate(spacings)
            for k, sc in enumerate(scs) for n, f in enumerate(FORCES)]
    for r, s, name, f, d in rows:
        print(f'palm_radius {r:.4f} m, finger_spacing {s:.4f} m, {name} at {f:g} N: {d * 1e3:+.1f} mm')
    if a.csv:
        a.csv.write_text('palm_radius,finger_spacing,scenario,f10,depth\n'
                         + ''.join(f'{r:g},{s:g},{name},{f:g},{d:.6f}\n' for r, s, name, f, d in rows))
        print(f'wrote {a.csv}')
    if a.png:
        figure(depth, [sc.name for sc in scs], radii, spacings).savefig(a.png, dpi=100)
        print(f'wrote {a.png}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
