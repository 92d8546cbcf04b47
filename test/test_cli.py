"""stability_map and design_sweep write files whose numbers equal the library's."""
from __future__ import annotations

import csv

import numpy as np
import pytest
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


def test_design_sweep_progress_lines_end_in_a_log_and_axes_have_units(tmp_path, capsys, monkeypatch):
    """Issue 23: in a log (stderr not a terminal) 'design 1/30design 2/30...' ran together; the axes
    said '(SI)'. Each progress line ends with a newline there (at most about 20 of them), and the axes
    carry each parameter's unit."""
    import matplotlib.pyplot as plt
    saved = []
    monkeypatch.setattr(plt.Figure, 'savefig', lambda fig, path, **kw: saved.append(
        (fig.axes[0].get_xlabel(), fig.axes[0].get_ylabel())))
    rc = design_sweep.main(['--sweep', 'delta7', '0.75', '1.5708', '3', '--sweep', 'c2', '0.012', '0.016', '2',
                            '--window-n', '3', '--png', str(tmp_path / 'd.png')])
    err = capsys.readouterr().err
    assert rc == 0 and '\r' not in err
    lines = [ln for ln in err.splitlines() if ln.startswith('design ')]
    assert lines == [f'design {i}/6' for i in range(1, 7)], err
    assert saved == [('delta7 (rad)', 'c2 (m)')]
    for i in range(1, 101):                         # a long sweep: every twentieth, and the end
        design_sweep.progress_line(i, 100, tty=False)
    assert capsys.readouterr().err.split('\n')[:-1] == [f'design {i}/100' for i in range(5, 101, 5)]
    design_sweep.progress_line(1, 2, tty=True)
    assert capsys.readouterr().err == '\rdesign 1/2'


def test_design_sweep_unknown_parameter():
    import pytest
    with pytest.raises(SystemExit, match='unknown parameter'):
        design_sweep.main(['--sweep', 'zz', '0', '1', '2'])


def test_demo_takes_the_users_ros_domain_id(monkeypatch):
    """Issue 23: the demo picked its own domain even when the user had set ROS_DOMAIN_ID."""
    from hand_grasp.cli import demo
    monkeypatch.setenv('ROS_DOMAIN_ID', '42')
    assert demo.demo_domain(lambda: 7) == (42, 'your ROS_DOMAIN_ID')
    monkeypatch.setenv('ROS_DOMAIN_ID', 'x')
    with pytest.raises(SystemExit, match='ROS_DOMAIN_ID'):
        demo.demo_domain(lambda: 7)
    monkeypatch.delenv('ROS_DOMAIN_ID')
    assert demo.demo_domain(lambda: 7)[0] == 7


@pytest.fixture(scope='module')
def demo_run(tmp_path_factory):
    """``demo --out DIR --ros-hold 0.5`` once for the tests below: (DIR, the finished process). The ROS
    session's profile runs in real time: 0.5 s of hold instead of the cylinder's 2 s is enough for what
    they check (the verdicts before, during and after the grasp), and less to extend on a loaded machine."""
    import subprocess
    import sys
    out = tmp_path_factory.mktemp('demo')
    r = subprocess.run([sys.executable, '-m', 'hand_grasp.cli.demo', '--out', str(out), '--ros-hold', '0.5'],
                       capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    return out, r


def test_demo_writes_its_files_and_records_the_ros_session_to_a_bag(demo_run):
    """The README's main job end to end: maps, the shipped scenarios in the core with their figures, the
    sweep, then the cylinder scenario over DDS into a bag (markers included) and its figures."""
    import re
    from pathlib import Path

    from rclpy.serialization import deserialize_message

    from hand_grasp.bag.format import open_bag
    from hand_grasp.scenario import shipped_scenarios
    from hand_grasp_msgs.msg import GraspStability
    tmp_path, r = demo_run
    for name in ('map_hand', 'map_hand_stable', 'design_sweep'):
        assert (tmp_path / f'{name}.csv').stat().st_size > 0 and (tmp_path / f'{name}.png').stat().st_size > 0
    session = r.stdout[r.stdout.index('== ROS 2: '):]          # what the demo printed of the ROS session
    recorded = re.findall(r'^(/\S+): received (\d+), written (\d+), lost (\d+)', session, re.M)
    assert len(recorded) == 7 and all(lost == '0' for *_, lost in recorded), session
    bag = open_bag(tmp_path / 'demo_bag')
    assert set(bag.topics) == {'/actuator_force', '/joint_states', '/contact_forces', '/grasp_stability',
                               '/diagnostics', '/markers', '/stability_markers'}
    verdicts = [deserialize_message(m.data, GraspStability) for m in bag.messages(['/grasp_stability'])]
    # one verdict per joint state, stamped as it (how many depends on the machine: on a loaded one
    # hand_sim cannot simulate 1 kHz in real time and publishes less often). The recorder and the
    # monitor start listening at slightly different times, so only the span both saw is compared
    from sensor_msgs.msg import JointState
    st = sorted((m.header.stamp.sec, m.header.stamp.nanosec)
                for m in (deserialize_message(x.data, JointState) for x in bag.messages(['/joint_states'])))
    vs = sorted((v.header.stamp.sec, v.header.stamp.nanosec) for v in verdicts)
    assert len(verdicts) >= 5 and all(len(v.fingers) == 3 for v in verdicts)
    both = [s for s in st if vs[0] <= s <= vs[-1]]
    answered = set(vs) & set(both)
    assert set(v for v in vs if st[0] <= v <= st[-1]) <= set(st)        # no verdict on an unknown state
    assert len(answered) >= 0.9 * len(both), (len(answered), len(both), session)
    assert f'stability_monitor answered {len(answered)} of the {len(both)} joint states' in session, session
    assert f'{len(verdicts)} grasp_stability verdicts recorded' in r.stdout
    # how it went: open and stable before the command, then contacts closing on the cylinder
    assert 'actuator_force: scenario cylinder, f10 up to 4 N, from' in r.stdout
    runs = [ln for ln in r.stdout.splitlines() if ln.startswith('  from ')]
    assert runs and ('per finger [0, 0, 0]' in runs[0] or 'per finger [4, 4, 4]' in runs[0]), runs
    assert any('[0, 0, 0]' not in ln and '[4, 4, 4]' not in ln for ln in runs), runs
    assert sum(int(ln.split(' x')[1].split()[0]) for ln in runs) == len(verdicts) or '... ' in r.stdout
    # progress of every scenario while it runs, a few lines each, not one per sample
    for name in [f.stem for f in shipped_scenarios()]:
        lines = [ln for ln in r.stdout.splitlines() if ln.startswith(f'  [{name}] t ')]
        assert 4 <= len(lines) <= 60, (name, len(lines))
        assert {'ramp', 'hold', 'release'} <= {ln.split()[4] for ln in lines}, lines
    # the summary lists every file written, the grasp figures included, and each is there
    listed = [Path(m.group(1)) for m in re.finditer(r'^  (/\S+): ', r.stdout.split('== summary')[1], re.M)]
    assert all(p.exists() for p in listed), [p for p in listed if not p.exists()]
    for sub in [f'scenario_{f.stem}' for f in shipped_scenarios()] + ['demo_bag_figures']:
        for name in ('grasp1_hand.png', 'time_plots.png', 'grasp1_stability_map.png'):
            assert tmp_path / sub / name in listed, (sub, name)


def test_demo_bag_markers_read_back_with_rosbags_and_mcap(demo_run):
    """The demo's bag with markers and stability_markers, as rosbags (AnyReader) and mcap-ros2-support read it:
    the hand's links, palm and workpiece on markers; the monitor's texts on stability_markers."""
    from pathlib import Path

    from mcap_ros2.reader import read_ros2_messages
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    out, _ = demo_run
    bag = out / 'demo_bag'
    ts = get_typestore(Stores.ROS2_JAZZY)
    for f in sorted((Path(__file__).resolve().parents[1] / 'msg_defs' / 'msg').glob('*.msg')):
        ts.register(get_types_from_msg(f.read_text(), f'hand_grasp_msgs/msg/{f.stem}'))
    namespaces: dict[str, set] = {'/markers': set(), '/stability_markers': set()}
    with AnyReader([bag], default_typestore=ts) as rd:
        conns = [c for c in rd.connections if c.topic in namespaces]
        assert {c.msgtype for c in conns} == {'visualization_msgs/msg/MarkerArray'} and len(conns) == 2
        for c, _, raw in rd.messages(connections=conns):
            for m in rd.deserialize(raw, c.msgtype).markers:
                namespaces[c.topic].add(m.ns)
    assert {'palm', 'workpiece', 'finger_1', 'finger_2', 'finger_3', 'contact_forces'} <= namespaces['/markers']
    assert {'stability_forces', 'stability_text'} <= namespaces['/stability_markers']
    texts = []
    n = {'/markers': 0, '/stability_markers': 0}
    for f in sorted(bag.glob('*.mcap')):
        for m in read_ros2_messages(str(f), topics=list(n)):
            n[m.channel.topic] += 1
            texts += [x.text for x in m.ros_msg.markers if x.ns == 'stability_text']
            if m.channel.topic == '/markers':
                wp = [x for x in m.ros_msg.markers if x.ns == 'workpiece']
                assert wp and wp[0].type == 3 and abs(wp[0].scale.z - 0.12) < 1e-12     # CYLINDER, 120 mm long
    assert n['/markers'] > 5 and n['/stability_markers'] > 5
    assert any(t.startswith('finger 1: ') for t in texts)


def test_demo_runs_the_scenario_it_is_given(tmp_path):
    """demo --scenario FILE --no-ros: that scenario instead of the shipped ones, its progress and figures."""
    import subprocess
    import sys
    from pathlib import Path

    import yaml
    root = Path(__file__).resolve().parents[1]
    scn = tmp_path / 'quick_box.yaml'
    scn.write_text(yaml.safe_dump({'params': str(root / 'config' / 'hand.yaml'), 'workpiece': {'type': 'box'},
                                   'force': {'f10': 2.5, 'ramp': 0.1, 'hold': 0.3, 'release': 0.1}}))
    out = tmp_path / 'out'
    r = subprocess.run([sys.executable, '-m', 'hand_grasp.cli.demo', '--out', str(out), '--no-ros', '--scenario',
                        str(scn)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    assert '== scenario quick_box' in r.stdout and '== scenario cylinder' not in r.stdout
    assert any(ln.startswith('  [quick_box] t ') and 'f10  2.50 N' in ln for ln in r.stdout.splitlines())
    assert (out / 'scenario_quick_box' / 'grasp1_hand.png').stat().st_size > 10_000
    assert not (out / 'demo_bag').exists() and not (out / 'scenario_cylinder').exists()


def test_layout_sweep_finds_the_cylinder_crossing_at_50_mm_and_none_at_75(tmp_path, capsys):
    """docs/sim.md's sweep: fingers 2 and 3 cross on the cylinder at 3 N on the old 50 mm spacing (by
    the full link thickness), clear at the default 75 mm; the CLI writes its numbers and figure."""
    from hand_grasp.cli import layout_sweep
    from hand_grasp.scenario import load_scenario, scenarios_dir
    cyl = load_scenario(scenarios_dir() / 'cylinder.yaml')
    d = layout_sweep.sweep([cyl], np.array([0.035]), np.array([0.05, 0.075]), (3.0,))
    assert d.shape == (1, 2, 1, 1)
    assert d[0, 0, 0, 0] == pytest.approx(0.008, abs=1e-4) and d[0, 1, 0, 0] < -0.005
    csv, png = tmp_path / 's.csv', tmp_path / 's.png'
    assert layout_sweep.main(['--radii', '0.035', '--spacings', '0.075', '--csv', str(csv), '--png', str(png)]) == 0
    rows = csv.read_text().splitlines()
    assert rows[0] == 'palm_radius,finger_spacing,scenario,f10,depth' and len(rows) == 1 + 3 * 3
    cyl_rows = [r.split(',') for r in rows[1:] if ',cylinder,' in r]
    assert len(cyl_rows) == 3 and all(float(r[4]) < 0 for r in cyl_rows)      # the default layout: clear
    assert png.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and 'cylinder at 3 N' in capsys.readouterr().out
