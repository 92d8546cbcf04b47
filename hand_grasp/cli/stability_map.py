"""stability_map: the paper's Figure "Stability condition for f1 (N) versus theta2 and theta6", and the
same criterion over any other pair of joints (e.g. theta6, theta7: where the finger is stable when it wraps).

Joint values are in the paper's convention (home as printed, positive closing), rad; forces in N.
"""
from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

from hand_grasp.model import home, reason_names
from hand_grasp.model.limits import JOINT_NAMES
from hand_grasp.model.maps import StabilityMap, stability_map

from .common import linspace_arg, load_or_exit

QUANTITIES = ('f1', 'f2', 'f3', 'f4', 'margin')
#: default range of each joint when it is an axis of the map: offsets from home (rad) and points
DEFAULT_SPAN = {'theta1': (-0.3, 1.2), 'theta2': (-0.5, 0.5), 'theta6': (-0.3, 1.5), 'theta7': (-0.3, 1.5)}


def write_csv(m: StabilityMap, path: Path) -> None:
    """CSV header <axis0>,<axis1>,f1,f2,f3,f4,valid,reason (rad, N, 0/1, reason name)."""
    A, B = np.meshgrid(m.a, m.b, indexing='ij')
    names = reason_names(m.crit.reason)
    with open(path, 'w', newline='') as fh:
        w = csv.writer(fh)
        w.writerow([*m.axes, 'f1', 'f2', 'f3', 'f4', 'valid', 'reason'])
        f = m.crit.f.reshape(-1, 4)
        for x, y, fi, v, r in zip(A.ravel(), B.ravel(), f, m.crit.valid.ravel(), names.ravel()):
            vals = ['' if np.isnan(x_) else repr(float(x_)) for x_ in fi]
            w.writerow([repr(float(x)), repr(float(y)), *vals, int(v), r])


def quantity(m: StabilityMap, name: str) -> np.ndarray:
    """N, shape (na, nb): f1..f4 or the margin min_i f_i (NaN where undefined)."""
    return m.crit.margin if name == 'margin' else m.crit.f[..., int(name[1]) - 1]


def _uniform(x: np.ndarray) -> bool:
    """Whether x (n,) is evenly spaced (a linspace), so that its cells can be drawn as an image."""
    return len(x) > 1 and bool(np.allclose(np.diff(x), (x[-1] - x[0]) / (len(x) - 1), rtol=1e-6, atol=0.0))


def _cells(ax, m: StabilityMap, values: np.ndarray, **kw):
    """values (na, nb) as coloured cells centred on the grid points: an image on an even grid (one
    bitmap, fast at 1000 x 1000), a pcolormesh otherwise."""
    if _uniform(m.a) and _uniform(m.b):
        da, db = (m.a[-1] - m.a[0]) / (len(m.a) - 1) / 2, (m.b[-1] - m.b[0]) / (len(m.b) - 1) / 2
        return ax.imshow(np.swapaxes(values, 0, 1), origin='lower', aspect='auto', interpolation='nearest',
                         extent=(m.a[0] - da, m.a[-1] + da, m.b[0] - db, m.b[-1] + db), **kw)
    A, B = np.meshgrid(m.a, m.b, indexing='ij')
    return ax.pcolormesh(A, B, values, shading='auto', **kw)


def draw(ax, m: StabilityMap, name: str, fig=None, path: np.ndarray | None = None) -> None:
    """The map on a matplotlib axis: ``name`` in colour with its zero contour, the all-f_i >= 0 region
    hatched, undefined points in grey; ``path`` (k, 2) rad: configurations to draw on it (a trajectory)."""
    A, B = np.meshgrid(m.a, m.b, indexing='ij')
    v = quantity(m, name)
    finite = np.isfinite(v)
    if finite.any():
        lim = np.nanpercentile(np.abs(v[finite]), 98) or 1.0
        pc = _cells(ax, m, np.ma.masked_invalid(v), cmap='RdBu', vmin=-lim, vmax=lim)
        if fig is not None:
            fig.colorbar(pc, ax=ax, label=f'{name} (N)')
        if np.nanmin(v) < 0 < np.nanmax(v):
            ax.contour(A, B, np.where(finite, v, np.nan), levels=[0.0], colors='k', linewidths=1.2)
    stable = m.crit.stable
    if stable.any():
        ax.contourf(A, B, stable.astype(float), levels=[0.5, 1.5], colors='none', hatches=['///'])
        ax.plot([], [], color='k', lw=0, marker='s', mfc='none', label='all f_i >= 0 (hatched)')
    else:
        ax.text(0.02, 0.97, 'no configuration with all f_i >= 0', transform=ax.transAxes, va='top',
                bbox=dict(fc='w', ec='0.5'))
    bad = ~m.crit.valid
    if bad.any():
        _cells(ax, m, np.ma.masked_array(np.ones(bad.shape), mask=~bad), cmap='Greys', vmin=0.0, vmax=2.5)
        ax.plot([], [], color='0.6', lw=0, marker='s', label='undefined / singular')
    if path is not None and len(path):
        ax.plot(path[:, 0], path[:, 1], '-', color='tab:orange', lw=1.5, label='configurations passed')
        ax.plot(path[-1, 0], path[-1, 1], 'o', color='tab:orange', ms=5)
    ax.set_xlim(*_edges(m.a))
    ax.set_ylim(*_edges(m.b))
    ax.set_xlabel(f'{m.axes[0]} (rad)')
    ax.set_ylabel(f'{m.axes[1]} (rad)')
    fixed = ', '.join(f'{k} = {v:.4f} rad' for k, v in m.fixed.items())
    ax.set_title(f'{name} (N), {fixed}, f10 = {m.f10:g} N', fontsize=9)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc='lower right', fontsize=8)


def _edges(x: np.ndarray) -> tuple[float, float]:
    """The outer edges of cells centred on x (n,) rad (half a step beyond the ends)."""
    if len(x) < 2:
        return float(x[0]) - 0.5, float(x[0]) + 0.5
    return float(x[0] - (x[1] - x[0]) / 2), float(x[-1] + (x[-1] - x[-2]) / 2)


def write_png(m: StabilityMap, path: Path, name: str = 'f1') -> None:
    # a Figure on the Agg canvas, without pyplot (its import alone took a third of a 1000 x 1000 map's time)
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.0, 5.2), dpi=100, layout='constrained')
    FigureCanvasAgg(fig)
    draw(fig.add_subplot(), m, name, fig)
    fig.savefig(path)


def summary(m: StabilityMap) -> str:
    c = m.crit
    fixed = ', '.join(f'{k} = {v:.4f} rad' for k, v in m.fixed.items())
    lines = [f'grid: {m.axes[0]} [{m.a[0]:.4f}, {m.a[-1]:.4f}] rad x {len(m.a)}, '
             f'{m.axes[1]} [{m.b[0]:.4f}, {m.b[-1]:.4f}] rad x {len(m.b)}; {fixed}, f10 = {m.f10:g} N',
             f'valid points: {int(c.valid.sum())} of {c.valid.size}']
    for i in range(4):
        fi = c.f[..., i][c.valid]
        rng = f'[{fi.min():.4g}, {fi.max():.4g}] N' if fi.size else 'undefined'
        lines.append(f'f{i + 1}: {rng}')
    lines.append(f'fraction of valid points with all f_i >= 0: {m.stable_fraction:.4f}')
    return '\n'.join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='stability_map', description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--params', help='finger parameter YAML (default: config/hand.yaml)')
    ap.add_argument('--axes', nargs=2, default=['theta2', 'theta6'], choices=JOINT_NAMES, metavar=('A', 'B'),
                    help='the two joints of the map (default: theta2 theta6, the paper\'s figure)')
    for j in JOINT_NAMES:
        ap.add_argument(f'--{j}', nargs='+', type=float, metavar='V',
                        help=f'rad: MIN MAX N when {j} is an axis, else its fixed value (default: home)')
    ap.add_argument('--f10', type=float, help='N (default: the parameter file\'s f10)')
    ap.add_argument('--quantity', choices=QUANTITIES,
                    help='what the PNG shows (default: f1 on the paper\'s axes, the margin min f_i otherwise)')
    ap.add_argument('--csv', type=Path, help='write the grid as CSV')
    ap.add_argument('--png', type=Path, help='write the figure as PNG')
    a = ap.parse_args(argv)
    p = load_or_exit(a.params, ap.prog)
    if a.axes[0] == a.axes[1]:
        ap.error('--axes needs two different joints')
    h = dict(zip(JOINT_NAMES, home(p).q))
    grids, fixed = [], {}
    for j in JOINT_NAMES:
        v = getattr(a, j)
        if j in a.axes:
            if v is not None and len(v) != 3:
                ap.error(f'--{j} is an axis of the map: give MIN MAX N')
            lo, hi = DEFAULT_SPAN[j]
            grids.append((a.axes.index(j), linspace_arg(v, (h[j] + lo, h[j] + hi, 101), j)))
        elif v is not None:
            if len(v) != 1:
                ap.error(f'--{j} is not an axis of the map: give one value (rad)')
            fixed[j] = v[0]
    if a.f10 is not None and not (np.isfinite(a.f10) and a.f10 >= 0):
        ap.error(f'--f10 must be a finite force >= 0 N (got {a.f10})')
    ga, gb = (np.linspace(*g) for _, g in sorted(grids))
    m = stability_map(p, ga, gb, axes=tuple(a.axes), fixed=fixed, f10=a.f10)
    print(summary(m))
    if a.csv:
        write_csv(m, a.csv)
        print(f'wrote {a.csv}')
    if a.png:
        name = a.quantity or ('f1' if tuple(a.axes) == ('theta2', 'theta6') else 'margin')
        write_png(m, a.png, name)
        print(f'wrote {a.png}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
