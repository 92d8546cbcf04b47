"""stability_map and design_sweep write files whose numbers equal the library's."""
from __future__ import annotations

import csv

import numpy as np
import yaml

from hand_grasp.cli import design_sweep, stability_map
from hand_grasp.model import FingerParams, evaluate, home, load_params


def test_stability_map_csv_and_png_equal_library(tmp_path, capsys):
    p = FingerParams()
    h = home(p)
    out_csv, out_png = tmp_path / 'm.csv', tmp_path / 'm.png'
    rc = stability_map.main(['--theta2', str(h.theta2 - 0.3), str(h.theta2 + 0.3), '7',
                             '--theta6', str(h.theta6), str(h.theta6 + 1.0), '5', '--f10', '2.0',
                             '--csv', str(out_csv), '--png', str(out_png)])
    assert rc == 0
    text = capsys.readouterr().out
    assert 'fraction of valid points with all f_i >= 0' in text
    rows = list(csv.reader(out_csv.open()))
    assert rows[0] == ['theta2', 'theta6', 'f1', 'f2', 'f3', 'f4', 'valid', 'reason']
    assert len(rows) == 1 + 7 * 5
    data = rows[1:]
    q = np.array([[h.theta1, float(r[0]), float(r[1]), h.theta7] for r in data])
    c = evaluate(p, q, f10=2.0)
    for r, fi, v in zip(data, c.f, c.valid):
        assert int(r[6]) == int(v)
        if v:
            np.testing.assert_allclose([float(x) for x in r[2:6]], fi, rtol=0, atol=0)
        else:
            assert r[2:6] == ['', '', '', ''] and r[7] != 'ok'
    assert out_png.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and out_png.stat().st_size > 10_000


def test_stability_map_over_theta6_theta7_at_a_given_theta2(tmp_path, capsys):
    """--axes theta6 theta7 maps the wrapping finger (theta2 fixed by --theta2 V); the CSV's numbers are
    the library's, and the Table's finger is stable where the distal phalanx has closed."""
    p = FingerParams()
    h = home(p)
    out_csv = tmp_path / 'w.csv'
    rc = stability_map.main(['--axes', 'theta6', 'theta7', '--theta6', str(h.theta6), str(h.theta6 + 1.2), '5',
                             '--theta7', str(h.theta7), str(h.theta7 + 1.5), '6', '--theta2', str(h.theta2 + 0.1),
                             '--csv', str(out_csv), '--png', str(tmp_path / 'w.png')])
    assert rc == 0
    rows = list(csv.reader(out_csv.open()))
    assert rows[0][:2] == ['theta6', 'theta7'] and len(rows) == 1 + 5 * 6
    q = np.array([[h.theta1, h.theta2 + 0.1, float(r[0]), float(r[1])] for r in rows[1:]])
    c = evaluate(p, q)
    np.testing.assert_allclose(np.array([[float(x) for x in r[2:6]] for r in rows[1:]]), c.f, rtol=0, atol=0)
    assert c.stable.any() and not c.stable[q[:, 3] == h.theta7].any()
    assert 'theta1 = ' in capsys.readouterr().out


def test_stability_map_rejects_bad_grid(capsys):
    import pytest
    with pytest.raises(SystemExit):
        stability_map.main(['--theta2', '1', '0', '5'])
    with pytest.raises(SystemExit):
        stability_map.main(['--axes', 'theta6', 'theta6'])
    with pytest.raises(SystemExit):
        stability_map.main(['--theta1', '0.1', '0.2', '3'])          # theta1 is not an axis: one value


def test_design_sweep_finds_and_saves_a_stable_design(tmp_path, capsys):
    out = tmp_path / 'best.yaml'
    rc = design_sweep.main(['--sweep', 'delta7', '0.75', '1.5708', '2', '--sweep', 'c2', '0.012', '0.016', '2',
                            '--csv', str(tmp_path / 'd.csv'), '--png', str(tmp_path / 'd.png'),
                            '--save-best', str(out), '--quiet', '--window-n', '7'])
    assert rc == 0
    rows = list(csv.reader((tmp_path / 'd.csv').open()))
    assert rows[0][:3] == ['delta7', 'c2', 'stable_fraction'] and len(rows) == 5
    table = [r for r in rows[1:] if np.isclose(float(r[0]), 1.5708) and np.isclose(float(r[1]), 0.016)]
    # the Table's design is stable on part of the window (distal closed), the sweep finds a better one
    assert 0.05 < float(table[0][2]) < max(float(r[2]) for r in rows[1:])
    p = load_params(out)
    assert yaml.safe_load(out.read_text())['/**']['ros__parameters']['finger']['delta7'] == p.delta7
    assert p.delta7 == 0.75 and p.c2 == 0.012


def test_design_sweep_unknown_parameter():
    import pytest
    with pytest.raises(SystemExit, match='unknown parameter'):
        design_sweep.main(['--sweep', 'zz', '0', '1', '2'])


def test_demo_writes_its_files_and_records_the_ros_session_to_a_bag(tmp_path):
    """The README's main job end to end: maps, sweep, core simulation, then the nodes over DDS into a bag."""
    import subprocess
    import sys

    from rclpy.serialization import deserialize_message

    from hand_grasp.bag.format import open_bag
    from hand_grasp_msgs.msg import GraspStability
    r = subprocess.run([sys.executable, '-m', 'hand_grasp.cli.demo', '--out', str(tmp_path)], capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    for name in ('map_hand', 'map_hand_stable', 'design_sweep'):
        assert (tmp_path / f'{name}.csv').stat().st_size > 0 and (tmp_path / f'{name}.png').stat().st_size > 0
    assert 'lost 0' in r.stdout and 'lost 1' not in r.stdout
    bag = open_bag(tmp_path / 'demo_bag')
    assert set(bag.topics) == {'/actuator_force', '/joint_states', '/contact_forces', '/grasp_stability',
                               '/diagnostics'}
    verdicts = [deserialize_message(m.data, GraspStability) for m in bag.messages(['/grasp_stability'])]
    assert len(verdicts) > 100 and all(len(v.fingers) == 3 for v in verdicts)
    assert f'{len(verdicts)} grasp_stability verdicts recorded' in r.stdout
    # how it went: open and stable before the command, then contacts closing on the cylinder
    assert 'actuator_force f10 = 2 N from' in r.stdout
    runs = [ln for ln in r.stdout.splitlines() if ln.startswith('  from ')]
    assert runs and ('per finger [0, 0, 0]' in runs[0] or 'per finger [4, 4, 4]' in runs[0]), runs
    assert any('[0, 0, 0]' not in ln and '[4, 4, 4]' not in ln for ln in runs), runs
    assert sum(int(ln.split(' x')[1].split()[0]) for ln in runs) == len(verdicts) or '... ' in r.stdout
