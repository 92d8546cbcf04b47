"""layout_figure: top view of the hand layout (fingers, closing directions, grasp modes) as a PNG.

Draws, seen from z_H, the three fingers' base points, their points C (G1, G2, G3) and closing directions
in the neutral posture and with theta2 turned by -+0.25 rad (towards the cylindrical and the spherical
arrangements); then, seen from -y_H, the hand closed on the default cylinder (r 30 mm) and sphere
(r 35 mm) with f10 ramped to 5 N (scenario_table's grasps). Used for docs/sim.md.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from hand_grasp.model import FingerParams, geometry, home
from hand_grasp.hand import THETA2_SIGNS, HandLayout
from hand_grasp.sim.grasp import ForceProfile, close_on
from hand_grasp.sim.quasistatic import HandSim
from hand_grasp.sim.workpiece import Workpiece


def finger_polyline(p: FingerParams, hand: HandLayout, i: int, q: np.ndarray) -> np.ndarray:
    """Hand-frame points O1 (the base), O6, O7, tip of finger i at q, shape (4, 3)."""
    g = geometry(p, q)
    tip = g.O7.value() + p.l3 * g.d7.value()
    pts_f = np.stack([g.O1.value(), g.O6.value(), g.O7.value(), tip])
    G, R = hand.base(i, p)
    return G + pts_f @ R.T


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='layout_figure', description=__doc__)
    ap.add_argument('png', type=Path)
    a = ap.parse_args(argv)
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    p, hand = FingerParams(), HandLayout()
    h = home(p)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.6), dpi=100)
    ax = axes[0]
    for mode, d, style in (('neutral', 0.0, '-'), ('cylindrical', 0.25, '--'), ('spherical', -0.25, ':')):
        for i in (1, 2, 3):
            q = h.q.copy()
            if i != 1:                  # sign * (theta2 - home) > 0: towards cylindrical
                q[1] += d * THETA2_SIGNS[i - 1]
            G, R = hand.base(i, p)
            n = R @ geometry(p, q).n[3].value()          # the closing direction of the distal phalanx
            if i == 1 and d:
                continue
            end = G + 0.045 * n
            ax.plot([G[0] * 1e3, end[0] * 1e3], [G[1] * 1e3, end[1] * 1e3], style, color=f'C{i - 1}',
                    label=f'finger {i}, {mode}' if i == 2 or d == 0 else None)
            ax.plot(end[0] * 1e3, end[1] * 1e3, '>', color=f'C{i - 1}', ms=4,
                    transform=ax.transData)
    for i in (1, 2, 3):
        G, R = hand.base(i, p)
        B = finger_polyline(p, hand, i, h.q)[0]
        ax.plot(G[0] * 1e3, G[1] * 1e3, 'ko')
        ax.plot(B[0] * 1e3, B[1] * 1e3, 'ks', mfc='none')
        ax.annotate(f'G{i}', (G[0] * 1e3, G[1] * 1e3), textcoords='offset points', xytext=(5, 5))
    ax.set_title('top view: bases (squares), G_i = C (dots), closing directions;\ntheta2 -+0.25 rad turns those of '
                 'fingers 2, 3', fontsize=9)
    ax.legend(fontsize=7, loc='lower left')
    for ax, wp in zip(axes[1:], (Workpiece.make('cylinder'), Workpiece.make('sphere'))):
        rec = close_on(HandSim(p, workpiece=wp), ForceProfile(release=0.0))
        st = rec.held
        for i in (1, 2, 3):
            line = finger_polyline(p, hand, i, st.q[i - 1])
            ax.plot(line[:, 0] * 1e3, line[:, 2] * 1e3, '-o', color=f'C{i - 1}', ms=3, label=f'finger {i}')
            pts = st.position[i - 1][st.in_contact[i - 1]]
            ax.plot(pts[:, 0] * 1e3, pts[:, 2] * 1e3, 'k*', ms=9)
        ax.add_patch(plt.Circle((wp.pose[0] * 1e3, wp.pose[2] * 1e3), wp.size[0] * 1e3, fill=False, color='0.4'))
        ax.axhline(0.0, color='0.3', lw=2)
        d2 = (st.q[:, 1] - h.theta2) * np.asarray(THETA2_SIGNS)
        ax.set_title(f'closed on the {wp.type} r {wp.size[0] * 1e3:.0f} mm (f10 5 N), seen from -y; contacts *\n'
                     f'theta2 towards cylindrical: {np.round(d2, 3).tolist()} rad', fontsize=9)
        ax.set_xlabel('x_H (mm)')
        ax.set_ylabel('z_H (mm)')
        ax.legend(fontsize=7, loc='lower left')
    axes[0].set_xlabel('x_H (mm)')
    axes[0].set_ylabel('y_H (mm)')
    for ax in axes:
        ax.set_aspect('equal')
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.png)
    print(f'wrote {a.png}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
