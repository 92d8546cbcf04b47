"""The hand in MuJoCo (hand_grasp.physics, docs/physics.md): the MJCF loads with the names of our
topics, MuJoCo's sites are the model's points with every loop closed, and the paper's criterion
holds in the engine: (a) equilibrium by virtual work through MuJoCo's Jacobians, (b) the forces on
fixed pins, (c) ejection. A planted error (one link 1 mm off in the MJCF) fails the site test and (a).
Small sets; the full check is bench/bench_physics.py.
"""
from __future__ import annotations

import csv
from dataclasses import replace
from pathlib import Path

import mujoco
import numpy as np
import pytest

from hand_grasp.hand import SPRING_REST_OFFSET, SPRING_STIFFNESS, HandLayout
from hand_grasp.model import evaluate, geometry, home, load_params
from hand_grasp.model.limits import joint_limits
from hand_grasp.physics import MjcfOptions, finger_mjcf, hand_mjcf, set_configuration
from hand_grasp.physics.check import FingerRig, check_configurations, random_configurations
from hand_grasp.sim.quasistatic import SimConfig
from hand_grasp.sim.workpiece import Workpiece

ROOT = Path(__file__).resolve().parents[1]
PARAMS = {'table': ROOT / 'config' / 'hand.yaml', 'stable': ROOT / 'config' / 'hand_stable.yaml'}
POINTS = ('O1', 'O2', 'O3', 'O4', 'O5', 'O6', 'O7', 'P1', 'P2', 'P3', 'P4', 'P5', 'P6', 'P7', 'P8', 'P9', 'P11')
CLOSURES = ('O4', 'P4', 'P8', 'P11')          # points on both sides of a loop closure


@pytest.fixture(scope='module', params=sorted(PARAMS))
def params(request):
    return load_params(PARAMS[request.param])


def site_errors(rig: FingerRig, q: np.ndarray) -> tuple[float, float]:
    """(largest |site - model point| over S1..S4, the joint points and both sides of each closure (m),
    the loops' violation (m)) after setting q and closing the loops with the theta joints held."""
    viol = rig.pose(q)
    g = geometry(rig.p, q)
    d = rig.data
    err = [np.linalg.norm(d.site(f'finger_1_{k}').xpos - getattr(g, k).value()) for k in POINTS]
    err += [np.linalg.norm(d.site(f'finger_1_{k}_b').xpos - getattr(g, k).value()) for k in CLOSURES]
    err += [np.linalg.norm(d.site(f'finger_1_S{k + 1}').xpos - g.S[k].value()) for k in range(4)]
    return float(max(err)), viol


def test_the_physics_package_imports_no_rclpy_and_no_simulator_core():
    import ast
    for f in (ROOT / 'hand_grasp' / 'physics').glob('*.py'):
        names = set()
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.Import):
                names |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.module:
                names.add(node.module)
        assert not {n for n in names if n.split('.')[0] == 'rclpy'}, f
        # of the simulator only its configuration and workpieces: no second contact model
        assert not {n for n in names if n.startswith('hand_grasp.sim')} - {'hand_grasp.sim.workpiece',
                                                                          'hand_grasp.sim.quasistatic'}, f


def test_the_mjcf_loads_with_the_names_of_the_topics():
    p = load_params(PARAMS['table'])
    for wp, free in ((Workpiece.make('sphere'), False), (Workpiece.make('cylinder'), True),
                     (Workpiece.make('box'), True), (None, False)):
        m = mujoco.MjModel.from_xml_string(hand_mjcf(p, opt=MjcfOptions(joint_prefix='left_'), workpiece=wp,
                                                     free=free))
        for i in (1, 2, 3):
            for j in ('theta1', 'theta2', 'theta6', 'theta7', 'actuator'):
                assert m.joint(f'left_finger_{i}_{j}').id >= 0
            assert m.actuator(f'left_finger_{i}_actuator').id >= 0
            for k in (1, 2, 3, 4):
                assert m.site(f'left_finger_{i}_S{k}').id >= 0
        assert m.neq == 15 and m.nu == 3
        assert (m.nbody - 1 - 1 - (wp is not None and free)) == 3 * 14   # world, palm, the workpiece if free
        if free:
            assert m.joint('workpiece').type == mujoco.mjtJoint.mjJNT_FREE
    wp = Workpiece.make('cylinder')             # MuJoCo's cylinder: radius, half-length
    m = mujoco.MjModel.from_xml_string(hand_mjcf(p, workpiece=wp, free=True, mass=0.2, friction=0.5))
    np.testing.assert_allclose(m.geom('workpiece').size[:2], (wp.size[0], wp.size[1] / 2))
    assert m.body('workpiece').mass[0] == pytest.approx(0.2) and m.geom('workpiece').friction[0] == 0.5
    h, lim = home(p).q, joint_limits(p)
    for j, name in enumerate(('theta1', 'theta2', 'theta6', 'theta7')):     # docs/sim.md's springs and stops
        jnt = m.joint(f'finger_3_{name}')
        assert jnt.stiffness[0] == SPRING_STIFFNESS[j]
        assert m.qpos_spring[jnt.qposadr[0]] == pytest.approx(h[j] + SPRING_REST_OFFSET[j])
        np.testing.assert_allclose(jnt.range, lim[j])
        assert jnt.damping[0] == SimConfig().damping[j] and m.qpos0[jnt.qposadr[0]] == pytest.approx(h[j])
    m = mujoco.MjModel.from_xml_string(hand_mjcf(p, opt=MjcfOptions(joint_prefix='left_')))
    d = mujoco.MjData(m)                        # the prefixed hand takes a configuration too
    q = random_configurations(p, 1, seed=9)[0][0]
    assert set_configuration(m, d, p, q, finger=2, hand=HandLayout(), prefix='left_') < 1e-12
    assert d.joint('left_finger_2_theta6').qpos[0] == q[2]


def test_sites_equal_the_model_points_with_every_loop_closed(params):
    rig = FingerRig(params)
    q, _ = random_configurations(params, 25, seed=3)
    out = np.array([site_errors(rig, qi) for qi in q])
    print(f'site error max {out[:, 0].max():.2e} m, loop violation max {out[:, 1].max():.2e} m')
    assert out[:, 1].max() < 1e-12
    assert out[:, 0].max() < 1e-6
    th = [rig.model.joint(f'finger_1_{j}').qposadr[0] for j in ('theta1', 'theta2', 'theta6', 'theta7')]
    rig.pose(q[0])
    np.testing.assert_allclose(rig.data.qpos[th], q[0], atol=1e-12)    # the paper's angles on the joints


def test_the_three_fingers_of_the_hand_close_their_loops_mirror_image_included(params):
    hand = HandLayout()
    m = mujoco.MjModel.from_xml_string(hand_mjcf(params, hand))
    d = mujoco.MjData(m)
    q, _ = random_configurations(params, 3, seed=5)
    for qi in q:
        for i in (1, 2, 3):
            viol = set_configuration(m, d, params, qi, finger=i, hand=hand)
        G, R = hand.base(3, params)
        g = geometry(params, qi)
        for k in range(4):
            assert np.linalg.norm(d.site(f'finger_3_S{k + 1}').xpos - (G + R @ g.S[k].value())) < 1e-9
        assert viol < 1e-12


def test_a_link_1_mm_off_in_the_mjcf_fails_the_sites_and_the_equilibrium():
    p = load_params(PARAMS['table'])
    bad = FingerRig(p, mjcf_params=replace(p, b2=p.b2 + 0.001))       # the rod P7P8 1 mm long
    q, f10 = random_configurations(p, 5, seed=7)
    errs = [site_errors(bad, qi)[0] for qi in q]
    res = [bad.equilibrium(qi, evaluate(p, qi, 1.0).f, 1.0).residual for qi in q]
    print(f'planted b2 + 1 mm: site error min {min(errs):.2e} m, residual min {min(res):.2e}')
    assert min(errs) > 1e-4
    assert min(res) > 1e-6


def test_equilibrium_through_mujoco_jacobians_holds_and_a_perturbed_f_fails(params):
    rig = FingerRig(params)
    q, f10 = random_configurations(params, 200, seed=11, f10=2.0)
    crit = evaluate(params, q, f10)
    res, bad = [], []
    for qi, fi, c_f in zip(q[crit.valid], f10[crit.valid], crit.f[crit.valid]):
        e = rig.equilibrium(qi, c_f, fi)
        assert e.nullity == 6           # theta1, theta2, theta6, theta7 and the idle spins of two rods
        res.append(e.residual)
        bad.append(rig.equilibrium(qi, c_f * np.array([1.0, 1.0, 1.0 + 1e-3, 1.0]), fi).residual)
    res = np.array(res)
    print(f'residual over {len(res)}: median {np.median(res):.1e}, max {res.max():.1e}; '
          f'f3 + 0.1 %: min {min(bad):.1e}')
    assert len(res) >= 200 and res.max() <= 1e-9
    assert min(bad) > 1e-7


@pytest.fixture(scope='module')
def checked():
    p = load_params(PARAMS['stable'])
    q, f10 = random_configurations(p, 200, seed=2)
    return [r for r in check_configurations(p, q, f10) if r is not None]


def test_pin_forces_equal_the_criterion_where_every_f_is_clear_of_zero(checked):
    ok = [r for r in checked if np.all(r.f >= 0.05 * r.f10)]
    err = np.array([np.abs(r.mj_f - r.f) / r.f for r in ok])
    print(f'{len(ok)} configurations with all f_i >= 0.05 N: max relative error {err.max():.1e}')
    assert len(ok) >= 3
    assert err.max() <= 0.02


def test_the_engine_ejects_where_the_criterion_says_and_only_there(checked):
    crit = np.array([np.any(r.f < 0) for r in checked])
    eng = np.array([r.separated.any() for r in checked])
    assert crit.any() and (~crit).any()
    agree = np.mean(crit == eng)
    off = [np.min(np.abs(r.f)) for r, a in zip(checked, crit == eng) if not a]
    print(f'agreement {agree:.1%} over {len(checked)}; disagreements at min |f_i| = {off}')
    assert agree >= 0.98
    assert all(x < 0.01 for x in off)            # only near f_i = 0 (explained in docs/physics.md)
    for r in checked:                            # a stable grasp keeps every contact
        if np.all(r.f > 0.01):
            assert not r.separated.any()


def test_physics_check_cli_writes_its_table_and_picture(tmp_path):
    from hand_grasp.cli import physics_check
    p = load_params(PARAMS['stable'])
    q, _ = random_configurations(p, 4, seed=1)
    src = tmp_path / 'in.csv'
    with open(src, 'w', newline='') as fh:
        w = csv.writer(fh)
        w.writerow(['theta1', 'theta2', 'theta6', 'theta7', 'f10'])
        w.writerows([[*qi, 1.5] for qi in q] + [[float('nan'), 0, 0, 0, 1.0]])
    out, png = tmp_path / 'out.csv', tmp_path / 'map.png'
    assert physics_check.main(['--params', str(PARAMS['stable']), '--configs', str(src), '--out', str(out),
                               '--png', str(png), '--map-n', '3']) == 0
    rows = list(csv.DictReader(open(out)))
    assert tuple(rows[0]) == physics_check.COLUMNS and len(rows) == 5
    assert rows[-1]['f1'] == '' and rows[0]['agree'] in ('0', '1')
    np.testing.assert_allclose([float(rows[0][f'f{k}']) for k in (1, 2, 3, 4)], evaluate(p, q[0], 1.5).f, rtol=1e-12)
    assert png.stat().st_size > 10_000


def test_hand_description_writes_the_mjcf_of_the_parameter_file(tmp_path, capsys):
    """hand_description --format mjcf: the file's hand.* (springs, palm) reach the model, every name
    carries the prefix, and a bad parameter stops it naming the parameter."""
    import yaml

    from hand_grasp.cli import hand_description
    doc = yaml.safe_load(PARAMS['stable'].read_text())
    ros = doc['/**']['ros__parameters']
    ros['hand']['stiffness'] = [0.02, 0.03, 0.004, 0.001]
    ros['hand']['palm_radius'] = 0.031
    params = tmp_path / 'mine.yaml'
    params.write_text(yaml.safe_dump(doc))
    out = tmp_path / 'hand.xml'
    assert hand_description.main(['--params', str(params), '--prefix', 'left_', '--format', 'mjcf',
                                  '--out', str(out)]) == 0
    m = mujoco.MjModel.from_xml_path(str(out))
    for i in (1, 2, 3):
        for k, t in enumerate(('theta1', 'theta2', 'theta6', 'theta7')):
            assert m.jnt_stiffness[m.joint(f'left_finger_{i}_{t}').id] == ros['hand']['stiffness'][k]
        for s in range(1, 5):
            assert m.site(f'left_finger_{i}_S{s}').id >= 0
    assert [m.actuator(k).name for k in range(m.nu)] == [f'left_finger_{i}_actuator' for i in (1, 2, 3)]
    assert m.geom_size[m.geom('left_palm').id][0] == pytest.approx(0.031 + 0.015)
    assert m.neq > 0 and 'equality constraints' in capsys.readouterr().err
    ros['finger'] = dict(ros.get('finger', {}), b1=-0.01)
    params.write_text(yaml.safe_dump(doc))
    with pytest.raises(SystemExit) as e:
        hand_description.main(['--params', str(params), '--out', str(out)])
    assert e.value.code == 2 and 'b1' in capsys.readouterr().err
