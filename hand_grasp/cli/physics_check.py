"""physics_check: the paper's criterion against MuJoCo (docs/physics.md).

For each configuration (theta1, theta2, theta6, theta7 in the paper's convention, rad; f10 in N) one
finger alone, springs, stops and gravity off as in the paper: (a) the virtual-work residual of f10 and
the criterion's f through MuJoCo's Jacobians on the null space of its loop constraints; (b) the
contact forces of four fixed pins at S1..S4 at rest, against f; (c) the contacts that separate when
the finger is let go against the pins, against the criterion's verdict (some f_i < 0).
"""
from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

from hand_grasp.model import FingerParams, home
from hand_grasp.model.maps import stability_map
from hand_grasp.physics.check import CheckRow, FingerRig, check_configurations, random_configurations

from .common import load_or_exit

COLUMNS = ('theta1', 'theta2', 'theta6', 'theta7', 'f10', 'f1', 'f2', 'f3', 'f4', 'mj_f1', 'mj_f2', 'mj_f3', 'mj_f4',
           'residual', 'separated', 'agree')
#: N per N of f10: forces are compared where every f_i is at least this (issue 21, (b))
FORCE_FLOOR = 0.05
MAP_SPAN = {'theta2': (-0.5, 0.5), 'theta6': (-0.3, 1.5)}


def read_configs(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """q (N, 4) rad and f10 (N,) N from a CSV with the columns theta1,theta2,theta6,theta7,f10."""
    with open(path, newline='') as fh:
        rows = list(csv.DictReader(fh))
    need = ('theta1', 'theta2', 'theta6', 'theta7', 'f10')
    if not rows or any(k not in rows[0] for k in need):
        raise SystemExit(f'physics_check: error: {path} needs the columns {",".join(need)}')
    a = np.array([[float(r[k]) for k in need] for r in rows])
    return a[:, :4], a[:, 4]


def _row(q: np.ndarray, f10: float, r: CheckRow | None) -> list[str]:
    vals = [repr(float(x)) for x in (*q, f10)]
    if r is None:                                            # the criterion is undefined there
        return vals + [''] * (len(COLUMNS) - 5)
    sep = ';'.join(str(k + 1) for k in np.flatnonzero(r.separated))
    return vals + [repr(float(x)) for x in (*r.f, *r.mj_f, r.residual)] + [sep, str(int(r.agree))]


def write_csv(path: Path, q: np.ndarray, f10: np.ndarray, rows: list[CheckRow | None]) -> None:
    """One line per input configuration, columns :data:`COLUMNS` (empty where the criterion is undefined)."""
    with open(path, 'w', newline='') as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        for qi, fi, r in zip(q, f10, rows):
            w.writerow(_row(qi, fi, r))


def force_errors(rows: list[CheckRow]) -> np.ndarray:
    """Relative errors |mj_f - f| / f (k, 4) where every f_i >= FORCE_FLOOR f10."""
    ok = [r for r in rows if np.all(r.f >= FORCE_FLOOR * r.f10)]
    return np.array([np.abs(r.mj_f - r.f) / r.f for r in ok]).reshape(-1, 4)


def confusion(rows: list[CheckRow]) -> np.ndarray:
    """(2, 2) counts: [criterion stable, criterion ejects] x [engine holds, engine separates]."""
    m = np.zeros((2, 2), dtype=int)
    for r in rows:
        m[int(np.any(r.f < 0.0)), int(r.separated.any())] += 1
    return m


def summary(rows: list[CheckRow], n_in: int) -> str:
    """The figures of the check, as printed."""
    res = np.array([r.residual for r in rows])
    err = force_errors(rows)
    m = confusion(rows)
    agree = m[0, 0] + m[1, 1]
    lines = [f'{n_in} configurations, {len(rows)} with the criterion defined',
             f'(a) equilibrium residual: median {np.median(res):.2e}, max {res.max():.2e} (relative)',
             f'(b) pin forces, {len(err)} configurations with every f_i >= {FORCE_FLOOR} N per N of f10: '
             + (f'max relative error {err.max():.2e}, median {np.median(err):.2e}' if len(err) else 'none'),
             '(c) criterion \\ engine   holds  separates',
             f'    stable (all f_i >= 0) {m[0, 0]:6d} {m[0, 1]:10d}',
             f'    ejects (some f_i < 0) {m[1, 0]:6d} {m[1, 1]:10d}',
             f'    agreement {agree}/{len(rows)} = {agree / max(len(rows), 1):.2%}']
    for r in rows:
        if not r.agree:
            lines.append(f'    disagree at q = {np.round(r.q, 4).tolist()}: f = {np.round(r.f, 4).tolist()} N, '
                         f'min |f_i| = {np.min(np.abs(r.f)):.4f} N, engine separated '
                         f'{(np.flatnonzero(r.separated) + 1).tolist()}')
    return '\n'.join(lines)


def verdict_map(p: FingerParams, rig: FingerRig, n: int, f10: float, fixed: tuple[float, float] | None = None):
    """The criterion's map over theta2 x theta6 (theta1, theta7 at ``fixed``, rad, None: home, the
    paper's figure) and the engine's verdict on an n x n grid of it: (StabilityMap, q (n*n, 4),
    separated (n*n,) bool, valid (n*n,) bool)."""
    h = home(p)
    t1, t7 = (h.theta1, h.theta7) if fixed is None else fixed
    a = h.theta2 + np.linspace(*MAP_SPAN['theta2'], 81)
    b = h.theta6 + np.linspace(*MAP_SPAN['theta6'], 81)
    m = stability_map(p, a, b, fixed={'theta1': t1, 'theta7': t7}, f10=f10)
    ga = h.theta2 + np.linspace(*MAP_SPAN['theta2'], n)
    gb = h.theta6 + np.linspace(*MAP_SPAN['theta6'], n)
    A, B = np.meshgrid(ga, gb, indexing='ij')
    q = np.stack([np.full(A.size, t1), A.ravel(), B.ravel(), np.full(A.size, t7)], -1)
    rows = check_configurations(p, q, np.full(len(q), f10), rig)
    valid = np.array([r is not None for r in rows])
    sep = np.array([r is not None and bool(r.separated.any()) for r in rows])
    return m, q, sep, valid


def write_png(path: Path, p: FingerParams, rig: FingerRig, rows: list[CheckRow], a: argparse.Namespace) -> None:
    """Three panels: the stability map with the engine's verdict (``a.map_n``, ``a.map_fixed``,
    ``a.f10``), the residuals, the force errors."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    from .stability_map import draw
    m, q, sep, valid = verdict_map(p, rig, a.map_n, a.f10, a.map_fixed)
    fig, axs = plt.subplots(1, 3, figsize=(17, 5.2), dpi=100)
    draw(axs[0], m, 'margin', fig)
    held = valid & ~sep
    axs[0].plot(q[held, 1], q[held, 2], 'o', mfc='none', mec='tab:green', ms=6, label='MuJoCo: held')
    axs[0].plot(q[sep, 1], q[sep, 2], 'x', color='tab:red', ms=6, label='MuJoCo: a contact separated')
    axs[0].legend(loc='lower right', fontsize=8)
    res = np.array([r.residual for r in rows])
    axs[1].hist(np.log10(np.maximum(res, 1e-18)), bins=30, color='tab:blue')
    axs[1].axvline(-9, color='k', ls='--', label='1e-9 (the test)')
    axs[1].set(xlabel='log10 equilibrium residual (relative)', ylabel='configurations',
               title=f'(a) virtual work through MuJoCo, {len(rows)} configurations')
    axs[1].legend(fontsize=8)
    err = force_errors(rows).ravel()
    if len(err):
        axs[2].hist(np.log10(np.maximum(err, 1e-12)), bins=30, color='tab:purple')
    axs[2].axvline(np.log10(0.02), color='k', ls='--', label='2 % (the test)')
    c = confusion(rows)
    axs[2].set(xlabel='log10 |mj_f - f| / f', ylabel='contact forces')
    axs[2].set_title(f'(b) pins, where all f_i >= {FORCE_FLOOR} N per N of f10; (c) confusion {c.tolist()}',
                     fontsize=9)
    axs[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='physics_check', description=__doc__.split('\n\n')[0])
    ap.add_argument('--params', help='finger parameter file (default config/hand.yaml)')
    ap.add_argument('--configs', help='CSV with theta1,theta2,theta6,theta7,f10 (rad, N); default: a random set')
    ap.add_argument('--out', help='CSV of the results, one line per configuration')
    ap.add_argument('--png', help='picture: the stability map with the engine verdict, residuals, force errors')
    ap.add_argument('--n', type=int, default=200, help='size of the random set (default 200)')
    ap.add_argument('--seed', type=int, default=0)
    ap.add_argument('--f10', type=float, default=1.0, help='N, actuator force of the random set and the map')
    ap.add_argument('--map-n', type=int, default=12, help='engine verdicts per axis on the map (default 12)')
    ap.add_argument('--map-fixed', type=float, nargs=2, metavar=('THETA1', 'THETA7'),
                    help='rad, theta1 and theta7 of the map (default: home, as the paper\'s figure)')
    a = ap.parse_args(argv)
    p = load_or_exit(a.params, 'physics_check')
    q, f10 = read_configs(Path(a.configs)) if a.configs else random_configurations(p, a.n, a.seed, a.f10)
    rig = FingerRig(p)
    rows = check_configurations(p, q, f10, rig)
    done = [r for r in rows if r is not None]
    if not done:
        print('physics_check: no configuration where the criterion is defined', file=sys.stderr)
        return 1
    print(summary(done, len(q)))
    if a.out:
        write_csv(Path(a.out), q, f10, rows)
    if a.png:
        write_png(Path(a.png), p, rig, done, a)
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
