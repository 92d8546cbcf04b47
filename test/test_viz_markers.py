"""Marker content (hand_grasp.viz, no ROS node): every link, the palm, the workpiece, force arrows only at
closed contacts and as long as the simulator's forces, the monitor's colours, stable ids."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from hand_grasp.hand import HandLayout
from hand_grasp.model import FingerParams, geometry, home
from hand_grasp.monitor.core import (S_EJECTION_RISK, S_NO_DATA, S_OK, S_SINGULAR, S_UNDEFINED, Monitor,
                                     MonitorConfig, joint_name, parse_joint_state)
from hand_grasp.sim.quasistatic import HandSim
from hand_grasp.sim.workpiece import Workpiece, rpy_matrix
from hand_grasp.viz.links import LINK_NAMES
from hand_grasp.viz.markers import (MarkerSpec, contact_id, hand_markers, palm_radius, quaternion_rpy,
                                    quaternion_z_to, workpiece_marker)
from hand_grasp.viz.stability_markers import (OK_COLOUR, RISK_COLOUR, UNDEFINED_COLOUR, status_colour,
                                              stability_markers)

P = FingerParams()
HAND = HandLayout()
SCALE = 0.05                      # m/N, not the default, so that the scale is seen to be applied


def rotation(q) -> np.ndarray:
    """Rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def ends(m: MarkerSpec) -> tuple[np.ndarray, np.ndarray]:
    """The two end points of a cylinder marker, from its pose and length (its z axis)."""
    axis = rotation(m.orientation) @ np.array([0.0, 0.0, 1.0])
    c = np.array(m.position)
    return c - axis * m.scale[2] / 2, c + axis * m.scale[2] / 2


def closing_state(wp: Workpiece, max_steps: int = 3000):
    """HandSim closing on wp with 2 N until some contact closed and 50 steps more."""
    sim = HandSim(P, workpiece=wp)
    for n in range(max_steps):
        st = sim.step(2.0, 1e-3)
        if st.in_contact.any():
            break
    for _ in range(50):
        st = sim.step(2.0, 1e-3)
    assert st.in_contact.any() and not st.in_contact.all()
    return sim, st


def markers_of(sim, st, scale=SCALE):
    wp = sim.workpiece
    return hand_markers(P, HAND, st.q, st.force, st.in_contact, st.position, st.normal, (wp.type, wp.size, wp.pose),
                        link_thickness=sim.config.link_thickness, force_scale=scale)


def by_key(specs):
    keys = [(m.ns, m.id) for m in specs]
    assert len(keys) == len(set(keys)), 'a (namespace, id) twice in one message'
    return dict(zip(keys, specs))


@pytest.fixture(scope='module')
def cylinder():
    return closing_state(Workpiece.make('cylinder'))


def test_every_link_present_with_its_length_thickness_and_chain(cylinder):
    sim, st = cylinder
    m = by_key(markers_of(sim, st))
    chord_eta = 2 * P.r * math.sin(P.eta / 2)
    lengths = {'O2O3': P.l1, 'O5O4': P.l1, 'O3O4': chord_eta, 'O2O5': chord_eta, 'O6O7': P.l2, 'distal': P.l3}
    g = geometry(P, st.q)
    G, R = HAND.bases(P)
    for i in range(3):
        links = [m[(f'finger_{i + 1}', j)] for j in range(len(LINK_NAMES))]
        assert all(x.kind == 'cylinder' for x in links)
        for x, name in zip(links, LINK_NAMES):
            assert x.scale[2] == pytest.approx(lengths[name], rel=1e-9), name
            d = 0.008 / 2 if name in ('O3O4', 'O2O5') else 0.008
            assert x.scale[:2] == (d, d)
        e = {name: ends(x) for name, x in zip(LINK_NAMES, links)}
        to_h = lambda v: G[i] + R[i] @ v[i]            # noqa: E731
        O2, O3, O4, O5, O6, O7 = (to_h(v.value()) for v in (g.O2, g.O3, g.O4, g.O5, g.O6, g.O7))
        np.testing.assert_allclose(e['O2O3'], [O2, O3], atol=1e-12)
        np.testing.assert_allclose(e['O5O4'], [O5, O4], atol=1e-12)
        np.testing.assert_allclose(e['O3O4'], [O3, O4], atol=1e-12)
        np.testing.assert_allclose(e['O2O5'], [O2, O5], atol=1e-12)
        np.testing.assert_allclose(e['O6O7'][0], (O3 + O4) / 2, atol=1e-12)     # O6 = midpoint of O3O4
        np.testing.assert_allclose(e['O6O7'][1], O7, atol=1e-12)
        np.testing.assert_allclose(e['distal'][0], O7, atol=1e-12)
        np.testing.assert_allclose(e['distal'][1], O7 + P.l3 * (R[i] @ g.d7.value()[i]), atol=1e-12)
    palm = m[('palm', 0)]
    assert palm.kind == 'cylinder' and palm.position[2] + palm.scale[2] / 2 == pytest.approx(0.0, abs=1e-12)
    assert palm.scale[0] / 2 == pytest.approx(palm_radius(P, HAND)) and palm.scale[0] / 2 > 0.05
    wp = m[('workpiece', 0)]
    assert wp.kind == 'cylinder' and wp.scale == (0.06, 0.06, 0.12)
    np.testing.assert_allclose(wp.position, sim.workpiece.pose[:3])
    # the cylinder's axis (local z) along y_H, as the default pose says
    np.testing.assert_allclose(rotation(wp.orientation) @ [0, 0, 1], sim.workpiece.rotation @ [0, 0, 1], atol=1e-12)


def test_arrows_only_at_closed_contacts_as_long_as_the_forces(cylinder):
    sim, st = cylinder
    m = by_key(markers_of(sim, st))
    for i in range(3):
        for k in range(4):
            a = m[('contact_forces', contact_id(i + 1, k + 1))]
            if not st.in_contact[i, k]:
                assert a.kind == 'delete'
                continue
            assert a.kind == 'arrow'
            start, end = np.array(a.points)
            np.testing.assert_allclose(start, st.position[i, k], atol=0)
            assert np.linalg.norm(end - start) == pytest.approx(SCALE * st.force[i, k], rel=1e-9)
            np.testing.assert_allclose((end - start) / np.linalg.norm(end - start), st.normal[i, k], atol=1e-9)
    # the same state at another scale: lengths proportional
    m2 = by_key(markers_of(sim, st, scale=2 * SCALE))
    for key, a in m.items():
        if a.kind == 'arrow':
            s1, e1 = np.array(a.points)
            s2, e2 = np.array(m2[key].points)
            assert np.linalg.norm(e2 - s2) == pytest.approx(2 * np.linalg.norm(e1 - s1), rel=1e-9)


def test_ids_and_kinds_stable_across_states():
    sim = HandSim(P, workpiece=Workpiece.make('sphere'))
    seen = []
    for _ in range(6):
        for _ in range(150):
            st = sim.step(2.0, 1e-3)
        seen.append([(x.ns, x.id) for x in markers_of(sim, st)])
    assert all(s == seen[0] for s in seen)                 # same markers, same order, every message
    assert len(seen[0]) == 1 + 18 + 1 + 12


@pytest.mark.parametrize('type_', ['sphere', 'cylinder', 'box', 'none'])
def test_workpiece_marker_size_and_pose(type_):
    wp = Workpiece.make(type_, pose=None if type_ == 'none' else [0.01, -0.02, 0.04, 0.3, -0.2, 0.5])
    m = workpiece_marker(wp.type, wp.size, wp.pose)
    if type_ == 'none':
        assert m.kind == 'delete'
        return
    np.testing.assert_allclose(rotation(m.orientation), wp.rotation, atol=1e-12)
    assert m.position == wp.pose[:3]
    s = wp.size
    want = {'sphere': lambda: (2 * s[0],) * 3, 'cylinder': lambda: (2 * s[0], 2 * s[0], s[1]),
            'box': lambda: s}[type_]()
    np.testing.assert_allclose(m.scale, want)


def test_quaternions():
    rng = np.random.default_rng(3)
    for _ in range(20):
        rpy = rng.uniform(-3, 3, 3)
        np.testing.assert_allclose(rotation(quaternion_rpy(*rpy)), rpy_matrix(*rpy), atol=1e-12)
        d = rng.normal(size=3)
        np.testing.assert_allclose(rotation(quaternion_z_to(d)) @ [0, 0, 1], d / np.linalg.norm(d), atol=1e-12)
    np.testing.assert_allclose(rotation(quaternion_z_to([0, 0, -2.0])) @ [0, 0, 1], [0, 0, -1], atol=1e-12)


@dataclass
class Verdict:
    finger: int
    f: np.ndarray
    considered: np.ndarray
    margin: float
    status: int
    q: np.ndarray | None


def test_stability_markers_colour_by_verdict_only_considered_contacts():
    q = home(P).q + np.array([0.3, 0.0, 0.4, 0.4])
    f = np.array([0.2, -0.1, 0.3, 0.0])
    cons = np.array([True, True, False, True])
    fingers = [Verdict(1, f, cons, -0.1, S_EJECTION_RISK, q), Verdict(2, f, cons, 0.2, S_OK, q),
               Verdict(3, np.zeros(4), cons, 0.0, S_SINGULAR, q)]
    m = by_key(stability_markers(P, HAND, fingers, None, force_scale=SCALE))
    G, R = HAND.bases(P)
    g = geometry(P, np.stack([q] * 3))
    for i, v in enumerate(fingers):
        for k in range(4):
            a = m[('stability_forces', contact_id(i + 1, k + 1))]
            if not cons[k]:
                assert a.kind == 'delete'
                continue
            S = G[i] + R[i] @ g.S[k].value()[i]              # nominal contact: no contact_forces given
            n = R[i] @ g.n[k].value()[i]
            if v.status == S_SINGULAR:
                assert a.kind == 'sphere' and a.color == UNDEFINED_COLOUR
                np.testing.assert_allclose(a.position, S, atol=1e-12)
                continue
            assert a.kind == 'arrow' and a.color == (RISK_COLOUR if v.status == S_EJECTION_RISK else OK_COLOUR)
            start, end = np.array(a.points)
            np.testing.assert_allclose(start, S, atol=1e-12)
            np.testing.assert_allclose(end - start, SCALE * f[k] * n, atol=1e-12)   # f < 0 points back
        t = m[('stability_text', i)]
        assert t.kind == 'text' and t.color == status_colour(v.status)
        assert {S_OK: 'OK', S_EJECTION_RISK: 'EJECTION_RISK', S_SINGULAR: 'SINGULAR'}[v.status] in t.text
    # no usable joint state: every arrow deleted, the text says so
    gone = by_key(stability_markers(P, HAND, [Verdict(i, np.zeros(4), np.ones(4, bool), 0.0, S_NO_DATA, None)
                                              for i in (1, 2, 3)]))
    assert all(x.kind == 'delete' for (ns, _), x in gone.items() if ns == 'stability_forces')
    assert all('NO_DATA' in x.text for (ns, _), x in gone.items() if ns == 'stability_text')
    assert status_colour(S_UNDEFINED) == UNDEFINED_COLOUR


def test_closing_and_no_contact_have_their_own_colours_and_names():
    """CLOSING draws the closed contacts' forces in blue; NO_CONTACT (nothing closed) only an amber text."""
    from hand_grasp.monitor.core import S_CLOSING, S_NO_CONTACT
    from hand_grasp.viz.stability_markers import CLOSING_COLOUR, NO_CONTACT_COLOUR
    q = home(P).q + np.array([0.3, 0.0, 0.4, 0.4])
    cons = np.array([False, True, True, False])
    f = np.array([0.0, 0.3, -0.1, 0.0])
    vs = [Verdict(1, f, cons, -0.1, S_CLOSING, q), Verdict(2, np.zeros(4), np.zeros(4, bool), 0.0, S_NO_CONTACT, q),
          Verdict(3, f, cons, -0.1, S_CLOSING, q)]
    m = by_key(stability_markers(P, HAND, vs))
    for i in (1, 3):
        for k in range(4):
            a = m[('stability_forces', contact_id(i, k + 1))]
            assert a.kind == ('arrow' if cons[k] else 'delete')
            if cons[k]:
                assert a.color == CLOSING_COLOUR
        assert 'CLOSING' in m[('stability_text', i - 1)].text and m[('stability_text', i - 1)].color == CLOSING_COLOUR
    assert all(m[('stability_forces', contact_id(2, k))].kind == 'delete' for k in range(1, 5))
    t = m[('stability_text', 1)]
    assert 'NO_CONTACT' in t.text and t.color == NO_CONTACT_COLOUR
    assert len({OK_COLOUR, RISK_COLOUR, UNDEFINED_COLOUR, CLOSING_COLOUR, NO_CONTACT_COLOUR}) == 5


def test_stability_markers_of_the_monitor_at_the_measured_contacts(cylinder):
    """The monitor's own verdicts on a closing grasp: arrows at the sim's contact points, its f, its colours."""
    sim, st = cylinder
    names = [joint_name(i, j) for i in (1, 2, 3) for j in ('theta1', 'theta2', 'theta6', 'theta7')]
    parsed = parse_joint_state(names, st.q.ravel().tolist(), [], [], actuator_force=[2.0], nominal_f10=2.0)
    res = Monitor(P, MonitorConfig(), hand=HAND).evaluate(parsed, st.in_contact, st.position)
    m = by_key(stability_markers(P, HAND, res.fingers, st.position, force_scale=SCALE))
    for r in res.fingers:
        for k in range(4):
            a = m[('stability_forces', contact_id(r.finger, k + 1))]
            assert (a.kind != 'delete') == bool(st.in_contact[r.finger - 1, k])
            if a.kind == 'arrow':
                start, end = np.array(a.points)
                np.testing.assert_allclose(start, st.position[r.finger - 1, k], atol=0)
                assert np.linalg.norm(end - start) == pytest.approx(SCALE * abs(r.f[k]), rel=1e-9)
                assert a.color == status_colour(r.status)


def test_a_joint_prefix_prefixes_every_namespace_but_deleteall(cylinder):
    """Issue 23: two hands in one viewer: with joint_prefix 'left_' every namespace starts with it, the
    rest of each marker unchanged; a DELETEALL (namespace '') clears its topic whatever the namespaces."""
    from hand_grasp.viz.markers import delete_all, with_prefix
    sim, st = cylinder
    wp = sim.workpiece
    plain = markers_of(sim, st)
    left = hand_markers(P, HAND, st.q, st.force, st.in_contact, st.position, st.normal, (wp.type, wp.size, wp.pose),
                        link_thickness=sim.config.link_thickness, force_scale=SCALE, prefix='left_')
    assert [m.ns for m in left] == ['left_' + m.ns for m in plain]
    assert [m.__class__(**{**vars(m), 'ns': m.ns[5:]}) for m in left] == plain
    fingers = [Verdict(i, np.full(4, 0.1), np.ones(4, bool), 0.1, S_OK, home(P).q) for i in (1, 2, 3)]
    assert {m.ns for m in stability_markers(P, HAND, fingers, prefix='right_')} == {'right_stability_forces',
                                                                                    'right_stability_text'}
    assert with_prefix(delete_all(), 'left_') == delete_all()
