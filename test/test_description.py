"""The robot description (hand_grasp.description, issue 20): the URDF parses with yourdfpy, and its
forward kinematics, with the joint values hand_sim publishes, puts every link frame where the model
puts the point (O1..O7, P1..P11, S1..S4, the closures' twins, the contact faces) to 1e-9 m, over
random configurations in the joint limits, for the Table and config/hand_stable.yaml, with and
without a prefix. Also: the passive joints' velocities, the monitor with the extra joint names, the
installed URDF, the CLI and the MuJoCo model's joint values."""
from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
import yourdfpy

from hand_grasp.description import ACTIVE, PASSIVE, joint_names, passive_joint_state, tree_joint_values
from hand_grasp.description.urdf import hand_urdf, joint_values
from hand_grasp.hand import N_FINGERS
from hand_grasp.model import geometry, home, load_params
from hand_grasp.model.limits import joint_limits
from hand_grasp.scenario import hand_from_params
from hand_grasp.sim.quasistatic import HandSim, SimConfig

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = {'table': ROOT / 'config' / 'hand.yaml', 'stable': ROOT / 'config' / 'hand_stable.yaml'}
POINTS = ('O1', 'O2', 'O3', 'O4', 'O5', 'O6', 'O7', 'P1', 'P2', 'P3', 'P4', 'P5', 'P6', 'P7', 'P8', 'P9', 'P11')
TWINS = {'O4_b': 'O4', 'P4_b': 'P4', 'P8_b': 'P8', 'P11_b': 'P11'}
N_RANDOM = 64


def design(name: str):
    p = load_params(CONFIGS[name])
    hand, sim = hand_from_params(CONFIGS[name])
    return p, hand, SimConfig(**sim)


def random_q(p, n: int, seed: int) -> np.ndarray:
    """(n + 1, 3, 4) rad: home, then n configurations uniform in the joint limits, each finger its own."""
    lim = joint_limits(p)
    rng = np.random.default_rng(seed)
    q = lim[:, 0] + rng.random((n, N_FINGERS, 4)) * (lim[:, 1] - lim[:, 0])
    return np.concatenate([np.broadcast_to(home(p).q, (1, N_FINGERS, 4)), q])


def root_link(robot: yourdfpy.URDF) -> str:
    """The one link that is no joint's child."""
    children = {j.child for j in robot.robot.joints}
    roots = [lk.name for lk in robot.robot.links if lk.name not in children]
    assert len(roots) == 1, roots
    return roots[0]


def fk(robot: yourdfpy.URDF, cfg: dict[str, np.ndarray], n: int) -> dict[str, np.ndarray]:
    """(n, 4, 4) pose in the root frame of every link, from the parsed joints (origin, axis, type),
    vectorised over the n configurations ``cfg`` (joint name -> (n,))."""
    T = {root_link(robot): np.broadcast_to(np.eye(4), (n, 4, 4))}
    todo = list(robot.robot.joints)
    while todo:
        rest = []
        for j in todo:
            if j.parent not in T:
                rest.append(j)
                continue
            M = np.broadcast_to(np.eye(4), (n, 4, 4)).copy()
            if j.type in ('revolute', 'continuous'):
                a, t = np.asarray(j.axis, float), cfg[j.name]
                K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
                M[:, :3, :3] = (np.eye(3) + np.sin(t)[:, None, None] * K
                                + (1 - np.cos(t))[:, None, None] * (K @ K))
            elif j.type == 'prismatic':
                M[:, :3, 3] = cfg[j.name][:, None] * np.asarray(j.axis, float)
            T[j.child] = T[j.parent] @ j.origin @ M
        assert len(rest) < len(todo), 'joints not connected to the root'
        todo = rest
    return T


def model_frames(p, hand, sim: HandSim, q: np.ndarray) -> dict[tuple[int, str], tuple[np.ndarray, np.ndarray | None]]:
    """(finger, frame) -> (position (n, 3) m, z axis (n, 3) or None) the model and the simulator give."""
    out = {}
    for i in range(1, N_FINGERS + 1):
        G, R = hand.base(i, p)
        g = geometry(p, q[:, i - 1])
        for k in POINTS:
            out[(i, k)] = (G + getattr(g, k).value() @ R.T, None)
        for c in range(1, 5):
            out[(i, f'S{c}')] = (G + g.S[c - 1].value() @ R.T, g.n[c - 1].value() @ R.T)
        for twin, k in TWINS.items():
            out[(i, twin)] = out[(i, k)]
    faces = [sim._links(qk) for qk in q]                 # the simulator's contact faces (nominal points)
    for i in range(1, N_FINGERS + 1):
        for c in range(1, 5):
            out[(i, f'S{c}_face')] = (np.array([f['nominal'][i - 1, c - 1] for f in faces]), out[(i, f'S{c}')][1])
    return out


@pytest.fixture(scope='module', params=[('table', ''), ('stable', ''), ('table', 'left_'), ('stable', 'right_')],
                ids=lambda x: f'{x[0]}-{x[1] or "noprefix"}')
def case(request):
    name, prefix = request.param
    p, hand, cfg = design(name)
    text = hand_urdf(p, hand, prefix=prefix, link_thickness=cfg.link_thickness)
    robot = yourdfpy.URDF.load(io.StringIO(text), build_scene_graph=False, load_meshes=False)
    return name, prefix, p, hand, cfg, text, robot


def test_urdf_parses_with_every_published_joint_and_the_hand_frame_as_root(case):
    name, prefix, p, hand, cfg, text, robot = case
    assert root_link(robot) == f'{prefix}hand'
    assert yourdfpy.URDF.load(io.StringIO(text), load_meshes=False).validate()      # yourdfpy's own checks
    movable = [j.name for j in robot.robot.joints if j.type != 'fixed']
    assert sorted(movable) == sorted(joint_names(prefix)) and len(movable) == N_FINGERS * (len(ACTIVE) + len(PASSIVE))
    assert joint_names(prefix)[:5] == [f'{prefix}finger_1_{j}' for j in ('theta1', 'theta2', 'theta6', 'theta7',
                                                                           'actuator')]
    assert all(j.name.startswith(prefix) for j in robot.robot.joints) and all(
        lk.name.startswith(prefix) for lk in robot.robot.links)
    lim = joint_limits(p)
    for j in robot.robot.joints:
        if j.name.endswith('_theta2'):
            assert (j.limit.lower, j.limit.upper) == tuple(lim[1])
    boxes = [v.geometry.box.size for lk in robot.robot.links for v in lk.collisions]
    assert len(boxes) == 12 and all(b[1] == b[2] == cfg.link_thickness for b in boxes)


def test_forward_kinematics_puts_every_frame_where_the_model_does(case):
    name, prefix, p, hand, cfg, text, robot = case
    q = random_q(p, N_RANDOM, seed=len(name) + len(prefix))
    cfg_values = joint_values(p, hand, q, prefix)
    T = fk(robot, cfg_values, len(q))
    sim = HandSim(p, cfg, hand)
    worst = 0.0
    for (i, frame), (pos, z) in model_frames(p, hand, sim, q).items():
        pose = T[f'{prefix}finger_{i}_{frame}']
        err = np.max(np.abs(pose[:, :3, 3] - pos))
        worst = max(worst, err)
        assert err < 1e-9, (frame, i, err)
        if z is not None:
            assert np.max(np.abs(pose[:, :3, 2] - z)) < 1e-9, (frame, i)
    assert worst > 0.0                                      # the comparison compared numbers
    # the link frames at their anchors (O7 carries the distal phalanx, P11 the piston)
    for i in range(1, N_FINGERS + 1):
        g = geometry(p, q[:, i - 1])
        G, R = hand.base(i, p)
        for link, point in (('distal', 'O7'), ('intermediate', 'O6'), ('actuator_piston', 'P11'), ('lever', 'P2')):
            np.testing.assert_allclose(T[f'{prefix}finger_{i}_{link}'][:, :3, 3], G + getattr(g, point).value() @ R.T,
                                       atol=1e-9, rtol=0)


def test_yourdfpy_forward_kinematics_agrees_with_the_vectorised_one(case):
    """The library's own scene graph, for two configurations, against fk() above."""
    name, prefix, p, hand, cfg, text, robot = case
    full = yourdfpy.URDF.load(io.StringIO(text), load_meshes=False)
    q = random_q(p, 1, seed=7)
    values = joint_values(p, hand, q, prefix)
    T = fk(robot, values, len(q))
    for k in range(len(q)):
        full.update_cfg({n: float(v[k]) for n, v in values.items()})
        for frame in ('finger_1_S4_face', 'finger_2_P8_b', 'finger_3_O4_b', 'finger_3_P11_b'):
            np.testing.assert_allclose(full.get_transform(prefix + frame, full.base_link), T[prefix + frame][k],
                                       atol=1e-12)


def test_the_values_are_the_paper_angles_and_d0_and_zero_at_home():
    p, hand, cfg = design('table')
    q = random_q(p, 8, seed=3)
    v = tree_joint_values(p, hand, q)
    np.testing.assert_array_equal(v[..., :4], q)
    d0 = np.stack([geometry(p, q[:, i]).d0.v for i in range(3)], 1)
    np.testing.assert_allclose(v[..., 4], d0, rtol=0, atol=1e-15)
    assert np.max(np.abs(v[0, :, 5:])) < 1e-12                # home: every passive joint at 0
    assert np.min(np.max(np.abs(v[1:, :, 5:]), axis=(0, 1))) > 1e-3    # and each of them moves


def test_passive_velocities_are_the_derivatives_along_qdot():
    p, hand, _ = design('stable')
    q = random_q(p, 1, seed=11)[1]
    qdot = np.random.default_rng(5).normal(size=(3, 4))
    pos, vel = passive_joint_state(p, hand, q, qdot)
    dt = 1e-5
    num = (tree_joint_values(p, hand, q + dt * qdot) - tree_joint_values(p, hand, q - dt * qdot))[..., 5:] / (2 * dt)
    np.testing.assert_allclose(pos, tree_joint_values(p, hand, q)[..., 5:], atol=0)
    np.testing.assert_allclose(vel, num, atol=1e-5)
    assert np.max(np.abs(vel)) > 0.1
    assert not np.any(passive_joint_state(p, hand, q, np.zeros((3, 4)))[1])


def test_the_hinges_turn_as_the_mujoco_model_turns_them():
    """The passive hinges' values equal the qpos (from home) MuJoCo's model gets from
    hand_grasp.physics.pose at the same configuration: one tree, two descriptions."""
    mujoco = pytest.importorskip('mujoco')
    from hand_grasp.physics.mjcf import hand_mjcf
    from hand_grasp.physics.pose import set_configuration
    p, hand, _ = design('table')
    m = mujoco.MjModel.from_xml_string(hand_mjcf(p, hand))
    d = mujoco.MjData(m)
    q = random_q(p, 2, seed=1)[1:]
    v = tree_joint_values(p, hand, q)
    hinges = [j for j in PASSIVE if j in ('coupler', 'alpha_b', 'psi1', 'psi2', 'psi6', 'psi5', 'rod_p3')]
    for k in range(len(q)):
        for i in range(1, 4):
            set_configuration(m, d, p, q[k, i - 1], finger=i, hand=hand)
            for j in hinges:
                jt = m.joint(f'finger_{i}_{j}')
                adr = int(jt.qposadr[0])
                assert d.qpos[adr] - m.qpos0[adr] == pytest.approx(v[k, i - 1, len(ACTIVE) + PASSIVE.index(j)],
                                                                   abs=1e-9), (i, j)


def test_the_monitor_takes_the_extra_joints_and_judges_the_same():
    from hand_grasp.monitor.core import parse_joint_state
    p, hand, _ = design('table')
    q = random_q(p, 1, seed=2)[1]
    v = tree_joint_values(p, hand, q)
    for prefix in ('', 'left_'):
        names = joint_names(prefix)
        pos = np.concatenate([v[..., :5].ravel(), v[..., 5:].ravel()]).tolist()
        full = parse_joint_state(names, pos, [], [1.0] * len(names), actuator_force=None, nominal_f10=1.0,
                                 prefix=prefix)
        short = parse_joint_state(names[:15], pos[:15], [], [1.0] * 15, actuator_force=None, nominal_f10=1.0,
                                  prefix=prefix)
        assert full.error == short.error == ''
        np.testing.assert_array_equal(full.q, short.q)
        np.testing.assert_array_equal(full.q, q)
        assert [f.f10 for f in full.fingers] == [1.0] * 3 and all(f.error == '' for f in full.fingers)
        other = parse_joint_state(names + ['finger_1_wrist'], pos + [0.0], [], [], actuator_force=None,
                                  nominal_f10=1.0, prefix=prefix)
        assert 'unknown joint names: finger_1_wrist' in other.error


def same_urdf(a: str, b: str, atol: float = 1e-9) -> str:
    """'' when the URDF texts a and b have the same elements and attributes, numbers equal to ``atol``
    (m, rad: the last bits of numpy's trigonometry differ between CPUs); else the first difference."""
    import xml.etree.ElementTree as ET
    ea, eb = list(ET.fromstring(a).iter()), list(ET.fromstring(b).iter())
    if len(ea) != len(eb):
        return f'{len(ea)} elements against {len(eb)}'
    for x, y in zip(ea, eb):
        if x.tag != y.tag or sorted(x.attrib) != sorted(y.attrib):
            return f'<{x.tag} {x.attrib}> against <{y.tag} {y.attrib}>'
        for key, u in x.attrib.items():
            v = y.attrib[key]
            try:
                nu, nv = np.array(u.split(), float), np.array(v.split(), float)
            except ValueError:
                nu = nv = None
            if nu is None or nu.size == 0:
                if u != v:
                    return f'<{x.tag}> {key}: {u!r} against {v!r}'
            elif nu.shape != nv.shape or not np.allclose(nu, nv, rtol=0.0, atol=atol):
                return f'<{x.tag} {x.attrib.get("name", "")}> {key}: {u} against {v}'
    return ''


def test_urdf_comparison_sees_a_moved_origin_a_renamed_link_and_not_the_last_bits():
    p, hand, cfg = design('table')
    text = hand_urdf(p, hand, link_thickness=cfg.link_thickness)
    assert same_urdf(text, text) == ''
    first = text.index('xyz="') + len('xyz="')
    value = text[first:text.index('"', first)].split()
    nudged = ' '.join([repr(float(value[0]) + 1e-15)] + value[1:])
    assert same_urdf(text, text[:first] + nudged + text[first + len(' '.join(value)):]) == ''
    moved = ' '.join([repr(float(value[0]) + 1e-6)] + value[1:])
    assert 'xyz' in same_urdf(text, text[:first] + moved + text[first + len(' '.join(value)):])
    assert same_urdf(text, text.replace('finger_2_distal"', 'finger_2_distl"', 1)) != ''


def test_the_installed_urdf_is_the_generated_one_of_the_table():
    from ament_index_python.packages import get_package_share_directory
    p, hand, cfg = design('table')
    text = hand_urdf(p, hand, link_thickness=cfg.link_thickness)
    committed = ROOT / 'urdf' / 'hand.urdf'
    diff = same_urdf(committed.read_text(), text)
    assert diff == '', (f'urdf/hand.urdf is stale ({diff}): ./run.sh exec '
                        'install/hand_grasp/lib/hand_grasp/hand_description --out urdf/hand.urdf')
    installed = Path(get_package_share_directory('hand_grasp')) / 'urdf' / 'hand.urdf'
    assert same_urdf(installed.read_text(), text) == ''


def test_cli_writes_the_urdf_by_default(tmp_path, capsys):
    from hand_grasp.cli import hand_description
    out = tmp_path / 'left.urdf'
    assert hand_description.main(['--params', str(CONFIGS['stable']), '--prefix', 'left_', '--out', str(out)]) == 0
    p, hand, cfg = design('stable')
    assert out.read_text() == hand_urdf(p, hand, prefix='left_', link_thickness=cfg.link_thickness)
    assert 'root left_hand' in capsys.readouterr().err


def test_urdf_from_a_parameter_file_is_the_launch_files_description(tmp_path):
    """urdf_from_file (what the launch file gives robot_state_publisher): the file's design, layout and
    link thickness, the prefix on every name; a bad parameter names itself."""
    import yaml

    from hand_grasp.description.urdf import urdf_from_file
    from hand_grasp.model import ParameterError
    from hand_grasp.scenario import ScenarioError
    p, hand, cfg = design('stable')
    assert urdf_from_file(CONFIGS['stable'], 'left_') == hand_urdf(p, hand, prefix='left_',
                                                                   link_thickness=cfg.link_thickness)
    doc = yaml.safe_load(CONFIGS['table'].read_text())
    doc['/**']['ros__parameters']['hand']['link_thickness'] = 0.006
    doc['/**']['ros__parameters']['hand']['palm_radius'] = 0.03
    mine = tmp_path / 'mine.yaml'
    mine.write_text(yaml.safe_dump(doc))
    robot = yourdfpy.URDF.load(io.StringIO(urdf_from_file(mine)), build_scene_graph=False, load_meshes=False)
    assert {tuple(v.geometry.box.size)[1] for lk in robot.robot.links for v in lk.collisions} == {0.006}
    base = next(j for j in robot.robot.joints if j.name == 'finger_1_theta1')
    assert base.origin[0, 3] == pytest.approx(-0.03)              # B_1 = (-palm_radius, 0, 0)
    doc['/**']['ros__parameters']['hand']['palm_radius'] = -1.0
    mine.write_text(yaml.safe_dump(doc))
    with pytest.raises((ScenarioError, ParameterError, ValueError), match='palm_radius'):
        urdf_from_file(mine)
