"""grasp_figure: pictures of a grasp from a bag (hand_sim + stability_monitor recorded) or a scenario file.

Writes to --out (PNG):
  grasp<g>_hand.png          the hand at the end of grasp g (end of the hold, before a release), side and
                             top views, with the workpiece and the contact forces as arrows
  t<T>_hand.png              the same at each time of --times (s from the start)
  time_plots.png             per finger: joint angles from home, contact forces and f10, the monitor's
                             margin with its warning spans shaded
  grasp<g>_stability_map.png per finger: the stability map (margin min f_i) over two joints (--map-axes),
                             the other two at their values at the end of grasp g, with the
                             configurations the finger went through during grasp g drawn on it

A scenario (config/scenarios/*.yaml) is run in the simulation core (no ROS), judged by the monitor's
core as the node would. A bag does not hold the design: --params must be the one it was recorded
with (it places the links from the joint angles); the contact arrows are the bag's contact_forces as
recorded, the workpiece the one hand_sim's markers show (or --workpiece).
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hand_grasp.hand import N_FINGERS, HandLayout
from hand_grasp.model import home
from hand_grasp.model.limits import JOINT_NAMES
from hand_grasp.model.maps import stability_map
from hand_grasp.viz.figures import ARROW_LENGTH, Arrow, auto_force_scale, hand_figure, time_figure
from hand_grasp.viz.markers import FORCE_SCALE
from hand_grasp.viz.recording import Recording

from . import stability_map as map_cli
from .common import load_or_exit

MAP_POINTS = 41


@dataclass
class Picture:
    """A hand picture written: its file, the sample drawn and the arrows drawn on it."""

    path: Path
    index: int
    time: float            # s
    arrows: list[Arrow]


@dataclass
class Figures:
    """What grasp_figure wrote: (path, what it shows) in order, and the hand pictures' data."""

    files: list[tuple[Path, str]] = field(default_factory=list)
    pictures: list[Picture] = field(default_factory=list)


def grasp_start(rec: Recording, end: int) -> int:
    """First sample of the run of f10 > 0 that ends the grasp at ``end``."""
    on = np.max(rec.f10, axis=1) > 0
    s = end
    while s > 0 and on[s - 1]:
        s -= 1
    return s


def map_figure(rec: Recording, end: int, axes: tuple[str, str] = ('theta2', 'theta6'), n: int = MAP_POINTS):
    """(figure, paths): per finger the stability map over ``axes`` at the finger's other joints at sample
    ``end``, and the finger's (k, 2) path over the grasp ending there (rad)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    h = dict(zip(JOINT_NAMES, home(rec.params).q))
    cols = [JOINT_NAMES.index(a) for a in axes]
    start = grasp_start(rec, end)
    fig, axs = plt.subplots(1, N_FINGERS, figsize=(16, 5.0), dpi=100)
    paths = []
    for f in range(N_FINGERS):
        path = rec.q[start:end + 1, f][:, cols]
        grids = []
        for c, a in enumerate(axes):
            lo, hi = map_cli.DEFAULT_SPAN[a]
            lo, hi = min(h[a] + lo, path[:, c].min() - 0.05), max(h[a] + hi, path[:, c].max() + 0.05)
            grids.append(np.linspace(lo, hi, n))
        fixed = {j: float(rec.q[end, f, JOINT_NAMES.index(j)]) for j in JOINT_NAMES if j not in axes}
        f10 = float(np.max(rec.f10[start:end + 1, f])) or rec.params.f10
        m = stability_map(rec.params, grids[0], grids[1], axes=axes, fixed=fixed, f10=f10)
        map_cli.draw(axs[f], m, 'margin', fig, path)
        axs[f].set_title(f'finger {f + 1}: ' + axs[f].get_title(), fontsize=8)
        paths.append(path)
    fig.suptitle(f'{rec.name}: the stability map at the end of the grasp (t = {rec.t[end]:.3f} s, model f at the '
                 f'nominal contacts), the configurations passed from t = {rec.t[start]:.3f} s', fontsize=9)
    fig.tight_layout()
    return fig, paths


def write_figures(rec: Recording, out: Path, times: list[float] = (), force_scale: float | None = None,
                  map_axes: tuple[str, str] = ('theta2', 'theta6')) -> Figures:
    """Every figure of the module docstring into ``out`` (created). force_scale m/N of the arrows, None
    for auto_force_scale (the largest force of the recording ARROW_LENGTH long)."""
    if force_scale is None:
        force_scale = auto_force_scale(rec)
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    res = Figures()
    ends = rec.grasp_ends()
    shots = [(e, out / f'grasp{g + 1}_hand.png', f'the hand at the end of grasp {g + 1}') for g, e in enumerate(ends)]
    if not ends:
        shots.append((len(rec.t) - 1, out / 'end_hand.png', 'the hand at the end (no grasp: f10 stayed 0)'))
    for t in times:
        shots.append((rec.sample_at(t), out / f't{t:.3f}_hand.png', f'the hand at t = {t:g} s'))
    for i, path, what in shots:
        fig, arrows = hand_figure(rec, i, force_scale, title=f'{rec.name}: {what}')
        fig.savefig(path)
        plt.close(fig)
        res.files.append((path, f'{what} (t = {rec.t[i]:.3f} s), {len(arrows)} contact force(s)'))
        res.pictures.append(Picture(path, i, float(rec.t[i]), arrows))
    fig, _ = time_figure(rec)
    path = out / 'time_plots.png'
    fig.savefig(path)
    plt.close(fig)
    res.files.append((path, 'joint angles, contact forces, margins with warning spans'))
    for g, e in enumerate(ends):
        fig, _ = map_figure(rec, e, map_axes)
        path = out / f'grasp{g + 1}_stability_map.png'
        fig.savefig(path)
        plt.close(fig)
        res.files.append((path, f'stability maps ({" x ".join(map_axes)}) with the configurations of grasp {g + 1}'))
    return res


def load_recording(source: Path, a: argparse.Namespace, prog: str) -> Recording:
    """A scenario file is run in the core; a directory is read as a bag."""
    if source.is_dir():
        from hand_grasp.bag import BagError
        from hand_grasp.sim.workpiece import Workpiece, WorkpieceError
        from hand_grasp.viz.recording import RecordingError, from_bag
        params = load_or_exit(a.params, prog)
        try:
            hand = HandLayout(a.palm_radius, a.finger_spacing)
            hand.validate()
            wp = Workpiece.make(a.workpiece, a.workpiece_size, a.workpiece_pose) if a.workpiece else None
            return from_bag(source, params, hand, namespace=a.namespace, workpiece=wp)
        except (BagError, RecordingError, WorkpieceError, ValueError) as exc:
            raise SystemExit(f'{prog}: error: {exc}') from None
    from hand_grasp.scenario import ScenarioError, load_scenario
    from hand_grasp.viz.recording import from_scenario
    try:
        scn = load_scenario(source)
    except ScenarioError as exc:
        raise SystemExit(f'{prog}: error: {exc}') from None
    return from_scenario(scn)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='grasp_figure', description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('source', type=Path, metavar='BAG_OR_SCENARIO', help='a bag directory or a scenario file (YAML)')
    ap.add_argument('--out', type=Path, required=True, help='output folder (created)')
    ap.add_argument('--times', type=float, nargs='+', default=[], metavar='T',
                    help='s from the start: also draw the hand at these times')
    ap.add_argument('--force-scale', type=float, default=None,
                    help=f'm/N of the arrows (default: the largest force of the recording {ARROW_LENGTH * 1e3:g} mm '
                         f'long; the markers use {FORCE_SCALE})')
    ap.add_argument('--map-axes', nargs=2, default=['theta2', 'theta6'], choices=JOINT_NAMES, metavar=('A', 'B'),
                    help='the two joints of the stability maps (default theta2 theta6)')
    g = ap.add_argument_group('bags only (a scenario names its own)')
    g.add_argument('--params', help='the finger parameter file the bag was recorded with (default config/hand.yaml)')
    g.add_argument('--palm-radius', type=float, default=HandLayout().palm_radius, help='m, hand.palm_radius')
    g.add_argument('--finger-spacing', type=float, default=HandLayout().finger_spacing, help='m, hand.finger_spacing')
    g.add_argument('--namespace', default='', help="the nodes' namespace in the bag, e.g. left_hand")
    g.add_argument('--workpiece', help='type, when the bag has no markers (none, sphere, cylinder, box)')
    g.add_argument('--workpiece-size', type=float, nargs='+', help='m, as workpiece.size')
    g.add_argument('--workpiece-pose', type=float, nargs=6, help='m, rad, as workpiece.pose')
    a = ap.parse_args(argv)
    if not a.source.exists():
        ap.error(f'{a.source}: no such bag directory or scenario file')
    if a.map_axes[0] == a.map_axes[1]:
        ap.error('--map-axes needs two different joints')
    if a.force_scale is not None and not (np.isfinite(a.force_scale) and a.force_scale > 0):
        ap.error(f'--force-scale must be > 0 m/N (got {a.force_scale})')
    rec = load_recording(a.source, a, ap.prog)
    try:
        for t in a.times:
            rec.sample_at(t)
    except ValueError as exc:
        ap.error(f'--times: {exc}')
    res = write_figures(rec, a.out, a.times, a.force_scale, tuple(a.map_axes))
    for path, what in res.files:
        print(f'wrote {path}: {what}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
