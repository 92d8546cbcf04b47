"""scenario_table: the hand closing on the scenario workpieces, as a table (docs/sim.md, "What the hand does").

Per design, workpiece and finger: the order in which S1..S4 closed (times), the contacts closed at the
end of the hold, the posture (the paper's convention, rad) and the simulator's contact forces there,
the monitor's verdict on the same state (with the springs neglected, as the paper, and with the
simulator's springs), the grasp mode, and what decided the outcome where a finger does not wrap.
``--write FILE`` replaces the table between the markers of FILE, ``--check FILE`` exits 1 if it differs.
``--lift``: instead, the lift scenarios (config/scenarios/lift/*.yaml) in MuJoCo with a free workpiece:
held / slipped (mm) / dropped (hand_grasp.physics.lift; its table lives in docs/physics.md).
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hand_grasp.fingers import finger_overlaps, link_segments, overlap_text
from hand_grasp.hand import LINK_THICKNESS, SPRING_REST_OFFSET, SPRING_STIFFNESS, HandLayout
from hand_grasp.model import FingerParams, default_params_path, home, load_params
from hand_grasp.monitor.core import FingerInput, Monitor, MonitorConfig, ParsedState
from hand_grasp.sim.grasp import ForceProfile, GraspRecord, close_on
from hand_grasp.sim.quasistatic import HandSim, SimConfig
from hand_grasp.sim.workpiece import Workpiece, default_pose

LIFT_BEGIN, LIFT_END = ('<!-- lift table: begin (scenario_table --lift --write docs/physics.md) -->',
                        '<!-- lift table: end -->')
BEGIN, END = '<!-- scenario table: begin (scenario_table --write docs/sim.md) -->', '<!-- scenario table: end -->'
STATUS = {0: 'stable', 1: 'ejection risk', 2: 'singular', 3: 'undefined', 4: 'no data', 5: 'closing', 6: 'no contact'}
OFF_CENTRE = 0.010      # m, along x_H (towards fingers 2 and 3)


@dataclass(frozen=True)
class Scenario:
    name: str
    type: str
    size: tuple[float, ...]
    offset: float = 0.0  # m along x_H

    def workpiece(self) -> Workpiece:
        pose = list(default_pose(self.type, self.size))
        pose[0] += self.offset
        return Workpiece.make(self.type, self.size, pose)


def scenarios() -> list[Scenario]:
    """Cylinders r 20, 30, 40 mm (120 mm long, axis along y_H), spheres r 25, 35, 45 mm, a 50 mm cube;
    each centred and 10 mm off-centre; 5 mm above the palm."""
    base = ([('cylinder', (r, 0.12)) for r in (0.020, 0.030, 0.040)] + [('sphere', (r,)) for r in (0.025, 0.035, 0.045)]
            + [('box', (0.05, 0.05, 0.05))])
    out = []
    for t, size in base:
        label = f'{t} {size[0] * 1000:.0f} mm' if t != 'box' else 'box 50 mm'
        out.append(Scenario(label, t, size))
        out.append(Scenario(label + ', +10 mm', t, size, OFF_CENTRE))
    return out


def run(p: FingerParams, sc: Scenario, profile: ForceProfile = ForceProfile()) -> GraspRecord:
    return close_on(HandSim(p, SimConfig(), HandLayout(), sc.workpiece()), profile)


def monitor_verdicts(p: FingerParams, rec: GraspRecord, springs: bool) -> list:
    """The monitor's result (core, no ROS) on the state at the end of the hold."""
    st = rec.held
    cfg = MonitorConfig(spring_stiffness=SPRING_STIFFNESS if springs else None, spring_rest_offset=SPRING_REST_OFFSET)
    parsed = ParsedState([FingerInput(st.q[i].copy(), float(st.f10[i]), 'effort', qdot=st.qdot[i].copy())
                          for i in range(3)])
    return Monitor(p, cfg).evaluate(parsed, st.in_contact, st.position)


def verdict(r) -> str:
    if r.status == 0:
        return f'stable ({r.margin:.2f} N)'
    if r.status == 1:
        low = ', '.join(f'f{n + 1} {r.f[n]:.2f}' for n in range(4) if r.considered[n] and r.f[n] < 0)
        return f'ejection risk ({low} N)'
    return STATUS[r.status]


def note(p: FingerParams, rec: GraspRecord, finger: int) -> str:
    """Why a finger does not end on two phalanges or more, with the number that decides it."""
    h = home(p)
    st = rec.held
    closed = st.in_contact[finger - 1]
    parts = []
    for e in rec.opened_under_load():
        if e.finger == finger:
            j = int(np.argmin(np.abs(rec.t - e.t)))
            flex = rec.q[j, finger - 1] - h.q
            parts.append(f'S{e.contact} unloaded at {e.t:.2f} s ({e.f10:.2f} N; flexion theta6 {flex[2]:+.2f}, '
                         f'theta7 {flex[3]:+.2f} rad)')
    phalanges = int(closed[:2].any()) + int(closed[2]) + int(closed[3])
    if phalanges < 2:
        if not closed[:2].any():
            gap = float(np.min(st.gap[finger - 1, :2])) * 1000
            parts.append(f'proximal {gap:.1f} mm short of the workpiece')
        if not closed[3]:
            parts.append(f'distal {float(st.gap[finger - 1, 3]) * 1000:.1f} mm short' if np.isfinite(st.gap[finger - 1, 3])
                         else 'distal open')
    return '; '.join(parts)


def designs() -> list[tuple[str, FingerParams]]:
    """(label, parameters) of the designs of the table: the Table and config/hand_stable.yaml."""
    cfg = default_params_path().parent
    return [('The Table (config/hand.yaml)', load_params(cfg / 'hand.yaml')),
            ('config/hand_stable.yaml', load_params(cfg / 'hand_stable.yaml'))]


def table(p: FingerParams, label: str, profile: ForceProfile = ForceProfile(),
          records: dict[str, GraspRecord] | None = None) -> str:
    """Markdown rows for one design; ``records`` (scenario name -> record) reuses grasps already run."""
    h = home(p)
    lines = [f'**{label}**, f10 ramped to {profile.hold:g} N in {profile.ramp:g} s, held {profile.hold_time:g} s, '
             f'released {profile.release:g} s:', '',
             '| workpiece | finger | contacts in order (s) | closed at the end | θ1, θ2, θ6, θ7 (rad) | f1..f4 (N) '
             '| monitor (paper) | monitor (springs) | mode | note |',
             '|---|---|---|---|---|---|---|---|---|---|']
    rest = HandSim(p).q_rest
    back: list[float] = []
    back2: list[float] = []
    pressed: list[str] = []
    meet: list[str] = []
    for sc in scenarios():
        rec = records[sc.name] if records is not None else run(p, sc, profile)
        paper, sprung = monitor_verdicts(p, rec, False), monitor_verdicts(p, rec, True)
        st = rec.held
        free = ~rec.released.in_contact.any(-1)          # fingers the workpiece does not hold open
        back.append(float(np.max(np.abs(rec.released.q - rest)[free], initial=0.0)))
        back2.append(float(np.max(np.abs(rec.released.q[free, 1] - h.theta2), initial=0.0)))
        pressed += [f'{sc.name} (finger {i + 1})' for i in np.nonzero(~free)[0]]
        if ov := finger_overlaps(link_segments(p, HandLayout(), st.q), LINK_THICKNESS):
            meet.append(f'| {sc.name} | {len(ov)} | {overlap_text(ov[:2])} |')
        for i in range(3):
            fc = rec.first_contact[i]
            order = ' → '.join(f'S{k} {fc[k - 1]:.2f}' for k in rec.order(i + 1)) or '—'
            closed = ', '.join(f'S{k + 1}' for k in range(4) if st.in_contact[i, k]) or '—'
            q = ', '.join(f'{x:.2f}' for x in st.q[i])
            f = ', '.join(f'{x:.2f}' for x in st.force[i])
            lines.append(f'| {sc.name if i == 0 else ""} | {i + 1} | {order} | {closed} | {q} | {f} | '
                         f'{verdict(paper.fingers[i])} | {verdict(sprung.fingers[i])} | '
                         f'{sprung.grasp_mode if i == 0 else ""} | {note(p, rec, i + 1)} |')
    lines += ['', f'Released, every finger that the workpiece does not hold is back at its open posture within '
              f'{max(back) * 1000:.2f} mrad (theta2 within {max(back2) * 1000:.2f} mrad of neutral) after '
              f'{profile.release:g} s' + (f'; the open hand touches the workpiece in {", ".join(pressed)}'
                                          if pressed else '') + '.']
    lines += ['', 'Fingers meeting at the end of the hold: link axes of two fingers closer than the link thickness '
              f'({LINK_THICKNESS * 1000:g} mm; hand_grasp.fingers). The quasi-static simulator has no finger-finger '
              'contact: they pass through each other, and the monitor does not call such a grasp stable '
              '("fingers interpenetrate").', '',
              '| workpiece | link pairs | the deepest two |', '|---|---|---|'] + (meet or ['| none | 0 | |'])
    return '\n'.join(lines)


def document(records: dict[str, dict[str, GraspRecord]] | None = None) -> str:
    """The whole generated section (both designs); ``records``: design label -> scenario name -> record."""
    return '\n\n'.join(table(p, label, records=None if records is None else records[label])
                       for label, p in designs())


def lift_scenarios() -> list[Path]:
    """config/scenarios/lift/*.yaml, sorted by name."""
    from hand_grasp.scenario import scenarios_dir
    return sorted((scenarios_dir() / 'lift').glob('*.yaml'))


def lift_table(files: list[Path] | None = None) -> str:
    """Markdown: per lift scenario, the grasp closed at the end of the hold and the lift's verdict."""
    from hand_grasp.physics.lift import HELD, lift
    from hand_grasp.scenario import load_scenario
    lines = [f'Free workpiece, gravity off while the hand closes, then on in the hand frame (`lift.gravity`) for '
             f'`force.lift`; held: it moved < {HELD * 1000:g} mm in the hand frame; dropped: no finger link '
             'touches it.',
             '', '| scenario | workpiece | f10 (N) | friction | gravity (m/s², hand frame) | contacts closed (ΣN) '
             '| contacts after the lift | moved (mm) | verdict |', '|---|---|---|---|---|---|---|---|---|']
    for f in files if files is not None else lift_scenarios():
        scn = load_scenario(f)
        r = lift(scn)
        g = ', '.join(f'{x:g}' for x in scn.lift_gravity)
        lines.append(f'| `{f.stem}` | {scn.workpiece.type} {scn.mass * 1000:g} g | {max(scn.f10):g} | {scn.friction:g} '
                     f'| [{g}] | {r.closed} ({r.force:.2f}) | {r.left} | {r.moved * 1000:.1f} | {r.label()} |')
    return '\n'.join(lines)


def replace_section(text: str, section: str, begin: str = BEGIN, end: str = END) -> str:
    if begin not in text or end not in text:
        raise ValueError(f'markers not found: {begin} ... {end}')
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return f'{head}{begin}\n{section}\n{end}{tail}'


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='scenario_table', description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    g = ap.add_mutually_exclusive_group()
    g.add_argument('--write', type=Path, metavar='FILE', help='replace the table between the markers of FILE')
    g.add_argument('--check', type=Path, metavar='FILE', help='exit 1 if the table of FILE differs')
    ap.add_argument('--lift', action='store_true', help='the lift scenarios in MuJoCo (held / slipped / dropped)')
    a = ap.parse_args(argv)
    section = lift_table() if a.lift else document()
    marks = (LIFT_BEGIN, LIFT_END) if a.lift else (BEGIN, END)
    if a.write:
        a.write.write_text(replace_section(a.write.read_text(), section, *marks))
        print(f'wrote the {"lift" if a.lift else "scenario"} table into {a.write}')
    elif a.check:
        same = replace_section(a.check.read_text(), section, *marks) == a.check.read_text()
        print(f'{a.check}: the scenario table is {"up to date" if same else "out of date (scenario_table --write)"}')
        return 0 if same else 1
    else:
        print(section)
    return 0


if __name__ == '__main__':
    sys.exit(main())
