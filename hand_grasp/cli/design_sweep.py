"""design_sweep: sweep design parameters; for each design, the stable fraction of a configuration window.

The paper's stated future work ("optimize the design parameters"). Each design is validated (an
invalid combination is reported, not skipped silently); the window is theta1 at home, theta2 within
+-0.4 rad of home, theta6 and theta7 from home to 1.2 rad closed (hand_grasp.model.maps.default_window).

This scores the finger alone, without simulation or parts; to score designs on a family of parts
(each closed on each part to rest, then judged), use design_study.
"""
from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np
import yaml

from hand_grasp.model.maps import DesignResult, sweep_designs
from hand_grasp.model.params import KEYS, unit

from .common import load_or_exit


def parse_ranges(sweeps: list[list[str]], spec: Path | None) -> dict[str, np.ndarray]:
    ranges: dict[str, np.ndarray] = {}
    if spec is not None:
        doc = yaml.safe_load(spec.read_text()) or {}
        for name, v in (doc.get('sweep') or {}).items():
            ranges[name] = np.linspace(float(v['min']), float(v['max']), int(v['n']))
    for name, lo, hi, n in sweeps:
        ranges[name] = np.linspace(float(lo), float(hi), int(n))
    for name in ranges:
        if name not in KEYS:
            raise SystemExit(f'design_sweep: error: unknown parameter {name!r} (known: {", ".join(KEYS)})')
    if not ranges:
        raise SystemExit('design_sweep: error: nothing to sweep (use --sweep NAME MIN MAX N or --spec FILE)')
    return ranges


def write_csv(results: list[DesignResult], names: list[str], path: Path) -> None:
    with open(path, 'w', newline='') as fh:
        w = csv.writer(fh)
        w.writerow([*names, 'stable_fraction', 'valid_fraction', 'best_margin', 'error'])
        for r in results:
            w.writerow([repr(r.values[k]) for k in names]
                       + [repr(r.stable_fraction), repr(r.valid_fraction), repr(r.best_margin), r.error])


def write_png(results: list[DesignResult], names: list[str], path: Path) -> None:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 5), dpi=100)
    x = np.array([r.values[names[0]] for r in results])
    s = np.array([r.stable_fraction for r in results])
    if len(names) >= 2:
        y = np.array([r.values[names[1]] for r in results])
        sc = ax.scatter(x, y, c=s, cmap='viridis', s=60, marker='s', vmin=0)
        fig.colorbar(sc, ax=ax, label='stable fraction of the window')
        ax.set_ylabel(f'{names[1]} ({unit(names[1])})')
    else:
        ax.plot(x, s, 'o-')
        ax.set_ylabel('stable fraction of the window')
    ax.set_xlabel(f'{names[0]} ({unit(names[0])})')
    ax.set_title('design sweep: fraction of configurations with all f_i >= 0')
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def progress_line(i: int, n: int, tty: bool) -> None:
    """'design i/n' on stderr: rewritten in place on a terminal; in a log (not a TTY) one line each,
    every twentieth of the sweep and at its end, so that the lines do not run together."""
    if tty:
        print(f'\rdesign {i}/{n}', end='' if i < n else '\n', file=sys.stderr, flush=True)
    elif i == n or i % max(1, n // 20) == 0:
        print(f'design {i}/{n}', file=sys.stderr, flush=True)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='design_sweep', description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--params', help='base finger parameter YAML (default: config/hand.yaml)')
    ap.add_argument('--sweep', nargs=4, action='append', default=[], metavar=('NAME', 'MIN', 'MAX', 'N'),
                    help='sweep parameter NAME (SI units) over N values; repeat for a grid')
    ap.add_argument('--spec', type=Path, help='YAML with sweep: {NAME: {min:, max:, n:}}')
    ap.add_argument('--window-n', type=int, default=9, help='points per axis of the configuration window')
    ap.add_argument('--csv', type=Path)
    ap.add_argument('--png', type=Path)
    ap.add_argument('--save-best', type=Path, help='write the best design as a parameter YAML')
    ap.add_argument('--quiet', action='store_true', help='no progress line')
    a = ap.parse_args(argv)
    base = load_or_exit(a.params, ap.prog)
    ranges = parse_ranges(a.sweep, a.spec)
    names = list(ranges)

    tty = sys.stderr.isatty()

    def progress(i: int, n: int) -> None:
        if not a.quiet:
            progress_line(i, n, tty)

    results = sweep_designs(base, ranges, window_n=a.window_n, progress=progress)
    ok = [r for r in results if not r.error]
    print(f'designs: {len(results)} ({len(results) - len(ok)} invalid); window {a.window_n}^3 configurations')
    base_r = sweep_designs(base, {names[0]: [getattr(base, names[0])]}, window_n=a.window_n)[0]
    print(f'base design: stable fraction {base_r.stable_fraction:.4f}, best margin {base_r.best_margin:.4g} N')
    best = max(ok, key=lambda r: (r.stable_fraction, r.best_margin), default=None)
    if best is not None:
        vals = ', '.join(f'{k}={v:.6g}' for k, v in best.values.items())
        print(f'best design: {vals}: stable fraction {best.stable_fraction:.4f}, '
              f'best margin {best.best_margin:.4g} N')
    if a.csv:
        write_csv(results, names, a.csv)
        print(f'wrote {a.csv}')
    if a.png:
        write_png(results, names, a.png)
        print(f'wrote {a.png}')
    if a.save_best:
        if best is None or best.stable_fraction == 0.0:
            print('no design with a stable configuration: nothing saved', file=sys.stderr)
            return 1
        p = base.with_(**best.values)
        doc = {'/**': {'ros__parameters': {'finger': p.as_dict()}}}
        header = (f'# Found by: design_sweep {" ".join(sys.argv[1:] if argv is None else argv)}\n'
                  f'# stable fraction {best.stable_fraction:.4f} of the window, best margin '
                  f'{best.best_margin:.4g} N (SI units)\n')
        a.save_best.write_text(header + yaml.safe_dump(doc, sort_keys=False))
        print(f'wrote {a.save_best}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
