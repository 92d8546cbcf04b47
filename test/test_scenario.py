"""Scenario files (hand_grasp.scenario): the shipped ones load; a broken one is refused naming the field,
by the loader and by demo / grasp_figure before anything starts."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from hand_grasp.hand import MAX_ACTUATOR_FORCE
from hand_grasp.model import load_params
from hand_grasp.scenario import PHASES, ScenarioError, load_scenario, shipped_scenarios

ROOT = Path(__file__).resolve().parents[1]
GOOD = {'description': 'a test', 'params': str(ROOT / 'config' / 'hand_stable.yaml'),
        'workpiece': {'type': 'sphere', 'size': [0.03], 'pose': [0.0, 0.0, 0.04, 0.0, 0.0, 0.0]},
        'force': {'f10': 2.0, 'ramp': 0.2, 'hold': 0.5, 'release': 0.1}}


def write(tmp_path: Path, doc, name='s.yaml') -> Path:
    p = tmp_path / name
    p.write_text(doc if isinstance(doc, str) else yaml.safe_dump(doc))
    return p


def changed(path: str, value, base=GOOD) -> dict:
    """GOOD with the field at dotted ``path`` set to ``value`` (or removed when value is ...)."""
    import copy
    doc = copy.deepcopy(base)
    *parents, last = path.split('.')
    d = doc
    for k in parents:
        d = d[k]
    if value is ...:
        del d[last]
    else:
        d[last] = value
    return doc


def test_shipped_scenarios_load_with_their_design():
    files = shipped_scenarios()
    assert {f.stem for f in files} >= {'cylinder', 'sphere', 'box'}
    for f in files:
        s = load_scenario(f)
        assert s.duration > 0 and s.hold_end > 0 and max(s.f10) > 0
        assert s.params == load_params(s.params_file)
        assert s.workpiece.type == f.stem


def test_force_profile_ramp_hold_release(tmp_path):
    s = load_scenario(write(tmp_path, GOOD))
    assert s.f10_at(-0.1) == (0.0,) * 3 and s.f10_at(0.0) == (0.0,) * 3
    assert s.f10_at(0.1) == pytest.approx((1.0,) * 3)           # half the ramp
    assert s.f10_at(0.2) == s.f10_at(0.69) == (2.0,) * 3
    assert s.f10_at(0.75) == pytest.approx((1.0,) * 3)          # half the release
    assert s.f10_at(0.8) == s.f10_at(5.0) == (0.0,) * 3
    assert [s.phase_at(t) for t in (0.0, 0.19, 0.2, 0.69, 0.7, 0.79, 0.8)] == \
        ['ramp', 'ramp', 'hold', 'hold', 'release', 'release', 'done']
    assert s.duration == pytest.approx(0.8) and s.hold_end == pytest.approx(0.7)
    per_finger = load_scenario(write(tmp_path, changed('force.f10', [1.0, 2.0, 3.0])))
    assert per_finger.f10_at(0.3) == (1.0, 2.0, 3.0)
    assert per_finger.hand_sim_parameters() == {'workpiece.type': 'sphere', 'workpiece.size': [0.03],
                                                'workpiece.pose': [0.0, 0.0, 0.04, 0.0, 0.0, 0.0]}
    no_ramp = load_scenario(write(tmp_path, changed('force.ramp', ...)))       # a missing phase lasts 0 s
    assert no_ramp.f10_at(0.0) == (2.0,) * 3 and no_ramp.durations == {'ramp': 0.0, 'hold': 0.5, 'lift': 0.0, 'release': 0.1}


BROKEN = [
    (changed('force.hold', -0.5), 'force.hold', 'duration must be >= 0'),
    (changed('force.ramp', 'slow'), 'force.ramp', 'expected a finite number'),
    (changed('force.ramp', True), 'force.ramp', 'expected a finite number'),
    (changed('force.rampp', 0.3), 'force.rampp', 'unknown field'),
    (changed('colour', 'red'), 'colour', 'unknown field'),
    (changed('workpiece.radius', 0.02), 'workpiece.radius', 'unknown field'),
    (changed('workpiece.type', 'cone'), 'workpiece.type', 'must be one of'),
    (changed('workpiece.type', ...), 'workpiece.type', 'missing'),
    (changed('workpiece.size', [0.03, 0.1]), 'workpiece.size', 'a sphere takes [radius]'),
    (changed('workpiece.size', 0.03), 'workpiece.size', 'expected a list of numbers'),
    (changed('workpiece.pose', [0.0, 0.0, 0.04]), 'workpiece.pose', '6 finite values'),
    (changed('workpiece.pose', [0.0, 0.0, 'up', 0.0, 0.0, 0.0]), 'workpiece.pose[2]', 'expected a finite number'),
    (changed('force.f10', MAX_ACTUATOR_FORCE + 1), 'force.f10', 'must be in [0,'),
    (changed('force.f10', [1.0, 2.0]), 'force.f10', 'one value for every finger or 3'),
    (changed('force.f10', ...), 'force.f10', 'missing'),
    (changed('force', ...), 'force', 'missing'),
    (changed('force', {'f10': 1.0}), 'force', 'lasts 0 s'),
    (changed('params', 'no_such_file.yaml'), 'params', 'cannot read'),
    (changed('params', 3), 'params', 'expected a file name'),
    (changed('description', ['a', 'list']), 'description', 'expected a string'),
]


@pytest.mark.parametrize('doc,field,words', BROKEN, ids=[b[1] + ':' + b[2] for b in BROKEN])
def test_broken_scenario_refused_naming_the_field(tmp_path, doc, field, words):
    p = write(tmp_path, doc)
    with pytest.raises(ScenarioError) as exc:
        load_scenario(p)
    msg = str(exc.value)
    assert f"field '{field}'" in msg and words in msg and str(p) in msg, msg


def test_not_yaml_or_not_a_mapping_refused(tmp_path):
    with pytest.raises(ScenarioError, match='not valid YAML'):
        load_scenario(write(tmp_path, 'force: [1, 2'))
    with pytest.raises(ScenarioError, match="field '': expected a mapping"):
        load_scenario(write(tmp_path, '- 1\n- 2\n'))
    with pytest.raises(ScenarioError, match='cannot read'):
        load_scenario(tmp_path / 'absent.yaml')


def test_demo_refuses_a_broken_scenario_before_anything_starts(tmp_path):
    """demo --scenario: a bad field stops it at once (exit 2, the field named), nothing written or started."""
    good = write(tmp_path, GOOD, 'good.yaml')
    bad = write(tmp_path, changed('force.release', -1.0), 'bad.yaml')
    out = tmp_path / 'out'
    r = subprocess.run([sys.executable, '-m', 'hand_grasp.cli.demo', '--out', str(out), '--scenario', str(good),
                        '--scenario', str(bad)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stdout + r.stderr
    assert "field 'force.release'" in r.stderr and 'bad.yaml' in r.stderr and 'Traceback' not in r.stderr
    assert r.stdout == '' and not out.exists()      # no map, no simulation, no node: nothing printed or written


def test_grasp_figure_refuses_a_broken_scenario(tmp_path):
    bad = write(tmp_path, changed('workpiece.type', 'cone'))
    out = tmp_path / 'figs'
    r = subprocess.run([sys.executable, '-m', 'hand_grasp.cli.grasp_figure', str(bad), '--out', str(out)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode != 0 and "field 'workpiece.type'" in r.stderr and 'Traceback' not in r.stderr
    assert not out.exists()


@pytest.mark.parametrize('phase', PHASES)
def test_every_phase_duration_is_checked(tmp_path, phase):
    with pytest.raises(ScenarioError, match=f"field 'force.{phase}'"):
        load_scenario(write(tmp_path, changed(f'force.{phase}', -1e-3)))


def test_hand_and_sim_parameters_of_the_params_file_are_taken_and_checked(tmp_path):
    """The core run uses the same hand.* as the nodes given the same --params-file (layout, springs, ...)."""
    doc = yaml.safe_load((ROOT / 'config' / 'hand_stable.yaml').read_text())
    ros = doc['/**']['ros__parameters']
    ros['hand'] = {'palm_radius': 0.03, 'finger_spacing': 0.06, 'link_thickness': 0.006,
                   'stiffness': [0.02, 0.3, 0.004, 0.004]}
    params = write(tmp_path, doc, 'params.yaml')
    s = load_scenario(write(tmp_path, changed('params', str(params))))
    assert (s.hand.palm_radius, s.hand.finger_spacing) == (0.03, 0.06)
    assert s.sim == {'link_thickness': 0.006, 'stiffness': (0.02, 0.3, 0.004, 0.004)}
    ros['hand'] = {'link_thickness': -0.001}
    write(tmp_path, doc, 'params.yaml')
    with pytest.raises(ScenarioError, match="field 'params'.*hand.link_thickness"):
        load_scenario(write(tmp_path, changed('params', str(params))))


def test_a_lift_phase_holds_f10_and_its_fields_are_checked(tmp_path):
    doc = changed('force.lift', 0.4)
    doc['lift'] = {'gravity': [0.0, -9.81, 0.0]}
    doc['workpiece'].update(mass=0.2, friction=0.3)
    s = load_scenario(write(tmp_path, doc))
    assert s.durations['lift'] == 0.4 and s.duration == pytest.approx(1.2) and s.hold_end == pytest.approx(0.7)
    assert s.f10_at(0.9) == (2.0,) * 3 and s.phase_at(0.9) == 'lift' and s.phase_at(1.15) == 'release'
    assert s.lift_gravity == (0.0, -9.81, 0.0) and s.mass == 0.2 and s.friction == 0.3
    plain = load_scenario(write(tmp_path, GOOD, 'plain.yaml'))
    assert plain.durations['lift'] == 0.0 and plain.lift_gravity == (0.0, 0.0, 9.81) and plain.mass == 0.1
    for field, value, words in (('lift', {'gravity': [0.0, 9.81]}, "'lift.gravity'"),
                                ('lift', {'up': 1.0}, "'lift.up'"),
                                ('workpiece.mass', 0.0, "'workpiece.mass'"),
                                ('workpiece.friction', -0.1, "'workpiece.friction'"),
                                ('force.lift', -1.0, "'force.lift'")):
        with pytest.raises(ScenarioError, match=words):
            load_scenario(write(tmp_path, changed(field, value) if '.' in field else {**GOOD, field: value}))
