"""stability_map: the paper's Figure "Stability condition for f1 (N) versus theta2 and theta6"."""
from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

from hand_grasp.model import home, reason_names
from hand_grasp.model.maps import StabilityMap, stability_map

from .common import linspace_arg, load_or_exit


def write_csv(m: StabilityMap, path: Path) -> None:
    """CSV header theta2,theta6,f1,f2,f3,f4,valid,reason (rad, N, 0/1, reason name)."""
    T2, T6 = np.meshgrid(m.theta2, m.theta6, indexing='ij')
    names = reason_names(m.crit.reason)
    with open(path, 'w', newline='') as fh:
        w = csv.writer(fh)
        w.writerow(['theta2', 'theta6', 'f1', 'f2', 'f3', 'f4', 'valid', 'reason'])
        f = m.crit.f.reshape(-1, 4)
        for t2, t6, fi, v, r in zip(T2.ravel(), T6.ravel(), f, m.crit.valid.ravel(), names.ravel()):
            vals = ['' if np.isnan(x) else repr(float(x)) for x in fi]
            w.writerow([repr(float(t2)), repr(float(t6)), *vals, int(v), r])


def write_png(m: StabilityMap, path: Path) -> None:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    T2, T6 = np.meshgrid(m.theta2, m.theta6, indexing='ij')
    f1 = m.crit.f[..., 0]
    fig, ax = plt.subplots(figsize=(7.0, 5.2), dpi=100)
    finite = np.isfinite(f1)
    if finite.any():
        lim = np.nanpercentile(np.abs(f1[finite]), 98) or 1.0
        pc = ax.pcolormesh(T2, T6, np.ma.masked_invalid(f1), shading='auto', cmap='RdBu', vmin=-lim, vmax=lim)
        fig.colorbar(pc, ax=ax, label='f1 (N)')
        if np.nanmin(f1) < 0 < np.nanmax(f1):
            ax.contour(T2, T6, np.where(finite, f1, np.nan), levels=[0.0], colors='k', linewidths=1.2)
    stable = m.crit.stable
    if stable.any():
        ax.contourf(T2, T6, stable.astype(float), levels=[0.5, 1.5], colors='none', hatches=['///'])
        ax.plot([], [], color='k', lw=0, marker='s', mfc='none', label='all f_i >= 0 (hatched)')
    else:
        ax.text(0.02, 0.97, 'no configuration with all f_i >= 0', transform=ax.transAxes, va='top',
                bbox=dict(fc='w', ec='0.5'))
    bad = ~m.crit.valid
    if bad.any():
        ax.plot(T2[bad], T6[bad], 'x', color='0.4', ms=3, label='undefined / singular')
    ax.set_xlabel('theta2 (rad)')
    ax.set_ylabel('theta6 (rad)')
    ax.set_title(f'f1 (N), theta1 = {m.theta1:.4f} rad, theta7 = {m.theta7:.4f} rad, f10 = {m.f10:g} N')
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc='lower right', fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def summary(m: StabilityMap) -> str:
    c = m.crit
    lines = [f'grid: theta2 [{m.theta2[0]:.4f}, {m.theta2[-1]:.4f}] rad x {len(m.theta2)}, '
             f'theta6 [{m.theta6[0]:.4f}, {m.theta6[-1]:.4f}] rad x {len(m.theta6)}; '
             f'theta1 = {m.theta1:.4f} rad, theta7 = {m.theta7:.4f} rad, f10 = {m.f10:g} N',
             f'valid points: {int(c.valid.sum())} of {c.valid.size}']
    for i in range(4):
        fi = c.f[..., i][c.valid]
        rng = f'[{fi.min():.4g}, {fi.max():.4g}] N' if fi.size else 'undefined'
        lines.append(f'f{i + 1}: {rng}')
    lines.append(f'fraction of valid points with all f_i >= 0: {m.stable_fraction:.4f}')
    return '\n'.join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='stability_map', description=__doc__)
    ap.add_argument('--params', help='finger parameter YAML (default: config/hand.yaml)')
    ap.add_argument('--theta2', nargs=3, type=float, metavar=('MIN', 'MAX', 'N'), help='rad, rad, count')
    ap.add_argument('--theta6', nargs=3, type=float, metavar=('MIN', 'MAX', 'N'), help='rad, rad, count')
    ap.add_argument('--theta1', type=float, help='rad (default: home, Eq. theta1)')
    ap.add_argument('--theta7', type=float, help='rad (default: home, Eq. theta7)')
    ap.add_argument('--f10', type=float, help='N (default: the parameter file\'s f10)')
    ap.add_argument('--csv', type=Path, help='write the grid as CSV')
    ap.add_argument('--png', type=Path, help='write the figure as PNG')
    a = ap.parse_args(argv)
    p = load_or_exit(a.params, ap.prog)
    h = home(p)
    t2 = linspace_arg(a.theta2, (h.theta2 - 0.5, h.theta2 + 0.5, 101), 'theta2')
    t6 = linspace_arg(a.theta6, (h.theta6 - 0.3, h.theta6 + 1.5, 101), 'theta6')
    if a.f10 is not None and not (np.isfinite(a.f10) and a.f10 >= 0):
        ap.error(f'--f10 must be a finite force >= 0 N (got {a.f10})')
    m = stability_map(p, np.linspace(*t2), np.linspace(*t6), theta1=a.theta1, theta7=a.theta7, f10=a.f10)
    print(summary(m))
    if a.csv:
        write_csv(m, a.csv)
        print(f'wrote {a.csv}')
    if a.png:
        write_png(m, a.png)
        print(f'wrote {a.png}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
