"""demo: the main job of the README. Evaluates the paper's finger and a stable design found by the sweep.

Writes under --out (default ./out): stability maps (CSV + PNG) of config/hand.yaml (the paper's
Table, at home theta1, theta7) and of config/hand_stable.yaml (distal closed by 0.8 rad, where its
stable region crosses the map), and a design sweep around the Table; prints the figures.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hand_grasp.model import default_params_path, home, load_params

from . import design_sweep, stability_map


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='demo', description=__doc__)
    ap.add_argument('--out', type=Path, default=Path('out'), help='output folder (created)')
    a = ap.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    cfg = default_params_path().parent
    stable_theta7 = home(load_params(cfg / 'hand_stable.yaml')).theta7 + 0.8   # distal 0.8 rad closed
    for name, extra in (('hand', []), ('hand_stable', ['--theta7', repr(stable_theta7)])):
        print(f'== stability map, {name}.yaml ==')
        stability_map.main(['--params', str(cfg / f'{name}.yaml'), '--csv', str(a.out / f'map_{name}.csv'),
                            '--png', str(a.out / f'map_{name}.png'), *extra])
    print('== design sweep around the Table (delta7 x c2) ==')
    design_sweep.main(['--params', str(cfg / 'hand.yaml'), '--sweep', 'delta7', '0.5', '2.0', '7',
                       '--sweep', 'c2', '0.008', '0.024', '5', '--csv', str(a.out / 'design_sweep.csv'),
                       '--png', str(a.out / 'design_sweep.png'), '--quiet'])
    return 0


if __name__ == '__main__':
    sys.exit(main())
