"""hand_grasp.design without Dask: parts and spec files (errors naming the field), the grasp verdict on
the closed contacts, the grasp mode, the score, design ids, invalid designs, the sweeps."""
from __future__ import annotations

import math

import numpy as np
import pytest

from hand_grasp.design.grasp import Closing, grasp_part, judge
from hand_grasp.design.parts import Part, PartsError, family_from_document, load_parts
from hand_grasp.design.runner import MAX_BATCH, batch_sizes, de_population
from hand_grasp.design.sampling import grid_designs, lhs_designs
from hand_grasp.design.score import StudyContext, design_id, evaluate_design, objective, score_table
from hand_grasp.design.spec import SpecError, load_spec, spec_from_document
from hand_grasp.hand import HandLayout
from hand_grasp.model import FingerParams, evaluate_closed, home
from hand_grasp.model.limits import joint_limits
from hand_grasp.monitor.core import (S_EJECTION_RISK, S_NO_CONTACT, S_OK, S_UNDEFINED, FingerInput, Monitor,
                                     MonitorConfig, ParsedState)
from hand_grasp.sim.quasistatic import HandSim, SimConfig
from hand_grasp.sim.workpiece import Workpiece
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
P = FingerParams()


# -- files -------------------------------------------------------------------------------------------
def test_shipped_family_and_spec_load():
    fam = load_parts(ROOT / 'config' / 'parts' / 'machined.yaml')
    types = {p.workpiece.type for p in fam.parts}
    assert types == {'cylinder', 'sphere', 'box'} and len(fam) >= 10
    radii = [p.workpiece.size[0] for p in fam.parts if p.workpiece.type != 'box']
    assert min(radii) <= 0.02 + 1e-12 and max(radii) >= 0.045 - 1e-12
    off = [p for p in fam.parts if np.hypot(*p.workpiece.pose[:2]) >= 0.005]
    assert len(off) >= 2                                     # some parts off the palm's centre
    spec = load_spec(ROOT / 'config' / 'study.yaml')
    assert {'delta7', 'c2', 'a2'} <= set(spec.names)
    for b in spec.bounds:                                    # the Table's design lies inside the bounds
        assert b.lo <= getattr(FingerParams(), b.name) <= b.hi


def test_default_pose_is_the_workpiece_default():
    fam = family_from_document({'parts': [{'type': 'sphere', 'size': [0.03]}]})
    assert fam.parts[0].workpiece == Workpiece.make('sphere', [0.03])
    assert fam.parts[0].name == 'sphere_0' and fam.parts[0].weight == 1.0


@pytest.mark.parametrize('entry,words', [
    ({'type': 'cone', 'size': [0.03]}, "parts[0].type: unknown workpiece type 'cone'"),
    ({'type': 'sphere', 'size': [-0.03]}, 'parts[0].size: sizes must be > 0'),
    ({'type': 'sphere', 'size': [0.0]}, 'parts[0].size: sizes must be > 0'),
    ({'type': 'cylinder', 'size': [0.03]}, 'parts[0].size: a cylinder takes [radius, length]'),
    ({'type': 'box', 'size': [0.03, 0.03, 0.03], 'pose': [0, 0, 0.03]}, 'parts[0].pose: [x, y, z, roll, pitch, yaw]'),
    ({'type': 'sphere', 'size': [0.03], 'weight': 0}, 'parts[0].weight: must be a finite number > 0'),
    ({'type': 'sphere', 'size': [0.03], 'weight': -1.0}, 'parts[0].weight'),
    ({'type': 'sphere', 'size': [0.03], 'weight': 'heavy'}, 'parts[0].weight'),
    ({'type': 'sphere', 'size': [0.03], 'colour': 'red'}, 'parts[0].colour: unknown field'),
    ({'type': 'sphere'}, 'parts[0].size: missing'),
    ({'type': 'sphere', 'size': [float('nan')]}, 'parts[0].size: must be finite'),
])
def test_parts_errors_name_the_field(entry, words):
    with pytest.raises(PartsError) as e:
        family_from_document({'parts': [entry]})
    assert words in str(e.value)


def test_parts_file_errors_name_the_file(tmp_path):
    f = tmp_path / 'p.yaml'
    f.write_text('parts:\n  - {type: sphere, size: [0.03]}\n  - {type: sphere, size: [0.03], name: sphere_0}\n')
    with pytest.raises(PartsError, match=r'p\.yaml: parts\[1\]\.name: .sphere_0. is used twice'):
        load_parts(f)
    f.write_text('part: []\n')
    with pytest.raises(PartsError, match=r'p\.yaml: part: unknown field'):
        load_parts(f)
    with pytest.raises(PartsError, match='cannot read'):
        load_parts(tmp_path / 'missing.yaml')


@pytest.mark.parametrize('doc,words', [
    ({'parameters': {'zz': {'min': 0, 'max': 1}}}, 'parameters.zz: unknown finger parameter'),
    ({'parameters': {'c2': {'min': 0.02, 'max': 0.01}}}, 'parameters.c2: min must be less than max'),
    ({'parameters': {'c2': {'min': 0.01, 'max': float('inf')}}}, 'parameters.c2.max: must be a finite number'),
    ({'parameters': {'c2': {'min': float('nan'), 'max': 0.02}}}, 'parameters.c2.min: must be a finite number'),
    ({'parameters': {'c2': {'min': 0.01}}}, 'parameters.c2.max: missing'),
    ({'parameters': {'c2': {'min': 0.01, 'max': 0.02, 'step': 1}}}, 'parameters.c2.step: unknown field'),
    ({'parameters': {'c2': {'min': 0.01, 'max': 0.02, 'n': 1}}}, 'parameters.c2.n: grid points'),
    ({'parameters': {}}, 'parameters: must be a non-empty mapping'),
    ({'parameters': {'c2': {'min': 0.01, 'max': 0.02}}, 'f10': -1}, 'f10: holding force'),
    ({'parameters': {'c2': {'min': 0.01, 'max': 0.02}}, 'closing': {'dt': 0}}, 'closing.dt: must be'),
    ({'parameters': {'c2': {'min': 0.01, 'max': 0.02}}, 'closing': {'ramp_time': 5.0}}, 'closing.ramp_time'),
    ({'parameters': {'c2': {'min': 0.01, 'max': 0.02}}, 'closing': {'hold_dt_max': 0.001}}, 'closing.hold_dt_max: at least dt'),
    ({'parameters': {'c2': {'min': 0.01, 'max': 0.02}}, 'sim': {'stiffness': [1, 2]}}, 'sim.stiffness: 4 numbers'),
    ({'parameters': {'c2': {'min': 0.01, 'max': 0.02}}, 'hand': {'palm_radius': -1}}, 'hand.palm_radius'),
    ({'parameters': {'c2': {'min': 0.01, 'max': 0.02}}, 'budget': 3}, 'budget: unknown field'),
    ({'c2': {'min': 0.01, 'max': 0.02}}, 'c2: unknown field'),
])
def test_spec_errors_name_the_field(doc, words):
    with pytest.raises(SpecError) as e:
        spec_from_document(doc)
    assert words in str(e.value)


def test_spec_base_file_relative_to_the_spec(tmp_path):
    (tmp_path / 'base.yaml').write_text('/**:\n  ros__parameters:\n    finger:\n      c1: 0.018\n')
    (tmp_path / 's.yaml').write_text('base: base.yaml\nparameters:\n  c2: {min: 0.01, max: 0.02}\n')
    assert load_spec(tmp_path / 's.yaml').base.c1 == 0.018
    (tmp_path / 's.yaml').write_text('base: nothere.yaml\nparameters:\n  c2: {min: 0.01, max: 0.02}\n')
    with pytest.raises(SpecError, match=r's\.yaml: base: .*nothere\.yaml'):
        load_spec(tmp_path / 's.yaml')


# -- the verdict on the closed contacts ----------------------------------------------------------------
#: rad, a closed posture off every stop (at home theta6 and theta7 rest on theirs)
CLOSED = np.array([0.2, 0.0, 0.3, 0.3])


def _home_hand(params: FingerParams = P):
    """q (3, 4) at home + CLOSED and the links' nominal contact points (3, 4, 3) of ``params``, hand frame."""
    sim = HandSim(params, SimConfig())
    q = np.tile(home(params).q + CLOSED, (3, 1))
    sim.set_configuration(q)
    return q, sim.state.position


def _closed(*pattern):
    return np.array(pattern, bool)


def test_judge_takes_only_the_closed_contacts_and_needs_two_fingers():
    """Off the stops with S4 closed on every finger (it holds theta7) f4 = 0.48 N at f10 = 2 N: held;
    finger 2 with S3 closed too (f3 = -0.48 N: S3 pushes away) is not; one finger alone is not, none is not.
    f of each finger is the model's on its closed contacts (model.evaluate_closed, tested there)."""
    q, pos = _home_hand()
    s4 = _closed([0, 0, 0, 1], [0, 0, 0, 1], [0, 0, 0, 1])
    ok, margin, f, err, res = judge(P, q, pos, s4, 2.0)
    want = evaluate_closed(P, q, s4, 2.0).f
    np.testing.assert_allclose(f, want, rtol=1e-12)
    assert want[0, 3] > 0.4 and ok and err == '' and margin == pytest.approx(want[0, 3], rel=1e-12)
    assert all(r.status == S_OK for r in res.fingers)
    s34 = s4.copy()
    s34[1, 2] = True
    ok, margin, f, _, res = judge(P, q, pos, s34, 2.0)
    assert f[1, 2] < -0.4 and not ok and margin == pytest.approx(f[1, 2], rel=1e-12)
    assert res.fingers[1].status == S_EJECTION_RISK and res.fingers[0].status == S_OK
    one = _closed([0, 0, 0, 1], [0, 0, 0, 0], [0, 0, 0, 0])
    ok, margin, _, _, res = judge(P, q, pos, one, 2.0)
    assert not ok and margin == pytest.approx(want[0, 3], rel=1e-12)
    assert res.fingers[1].status == S_NO_CONTACT                 # at rest, f10 > 0, nothing closed
    ok, margin, _, _, _ = judge(P, q, pos, np.zeros((3, 4), bool), 2.0)
    assert not ok and math.isnan(margin)


def test_judge_uses_the_measured_contact_points():
    """S4 measured half-way along the distal link (k4 / 2): the criterion takes it there."""
    q, _ = _home_hand()
    half = FingerParams(k4=P.k4 / 2)
    _, pos = _home_hand(half)                    # k does not change the links: the points of k4 / 2
    s4 = _closed([0, 0, 0, 1], [0, 0, 0, 1], [0, 0, 0, 1])
    _, margin, f, _, _ = judge(P, q, pos, s4, 1.0)
    want = evaluate_closed(P, q, s4, 1.0, k=np.tile([P.k1, P.k2, P.k3, P.k4 / 2], (3, 1))).f
    np.testing.assert_allclose(f, want, rtol=1e-9)
    assert abs(want[0, 3] - evaluate_closed(P, q, s4, 1.0).f[0, 3]) > 1e-3      # the location matters
    assert margin == pytest.approx(want[0, 3], rel=1e-9)


def test_judge_reports_a_load_on_a_stop_as_undefined():
    """All four contacts closed with theta7 on its stop (the straight finger): S4 has no joint left to
    balance (S1, S2, S3 hold theta1, theta2, theta6), the stop takes its load: the monitor says
    UNDEFINED, the part is not grasped and the error names the stop."""
    q, pos = _home_hand()
    q[:, 3] = joint_limits(P)[3, 0]
    ok, margin, _, err, res = judge(P, q, pos, np.ones((3, 4), bool), 1.0)
    assert not ok and math.isnan(margin) and 'stop' in err
    assert all(r.status == S_UNDEFINED for r in res.fingers)


def test_grasp_part_is_hand_sim_stepped_to_rest_and_judged_by_the_monitor():
    """grasp_part's rest state is HandSim.step's, step for step (the compiled path), and its verdict the
    monitor's on that state."""
    part = Part('shaft', Workpiece.make('cylinder', [0.035, 0.12]))
    cl = Closing(hold_dt_max=Closing().dt)                  # fixed steps: HandSim.step's
    r = grasp_part(P, part, f10=2.0, closing=cl)
    sim = HandSim(P, SimConfig(), HandLayout(), part.workpiece)
    n_ramp = int(round(cl.ramp_time / cl.dt))
    for n in range(int(round(cl.max_time / cl.dt))):
        st = sim.step(2.0 * min(1.0, (n + 0.5) / n_ramp), cl.dt)
        if n + 1 >= n_ramp and np.max(np.abs(st.qdot)) < cl.rest_speed:
            break
    assert r.at_rest and r.time == pytest.approx(st.t, abs=1e-12) and r.time < cl.max_time
    np.testing.assert_allclose(r.q, st.q, rtol=0, atol=1e-12)             # rounding of the ramp's f10 only
    np.testing.assert_allclose(r.force, st.force, rtol=0, atol=1e-12)
    np.testing.assert_allclose(r.position, st.position, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(r.in_contact, st.in_contact)
    mon = Monitor(P, MonitorConfig())
    res = mon.evaluate(ParsedState([FingerInput(st.q[i], 2.0, 'effort') for i in range(3)]), st.in_contact,
                       st.position)
    holding = st.in_contact.any(axis=1)
    assert r.grasped == (holding.sum() >= 2 and all(x.stable for x, h in zip(res.fingers, holding) if h))
    assert r.mode == res.grasp_mode and r.contacts == tuple(int(c) for c in st.in_contact.sum(axis=1))
    assert r.fingers_holding >= 2 and np.all(r.force[r.in_contact] > 0) and np.all(r.force[~r.in_contact] == 0)


def test_grasp_part_5ms_steps_equal_1khz_stepping():
    """The default steps (5 ms, growing to 20 ms in the hold) reach the rest state of hand_sim's 1 kHz stepping."""
    part = Part('ball', Workpiece.make('sphere', [0.035]))
    a = grasp_part(P, part, f10=2.0)
    b = grasp_part(P, part, f10=2.0, closing=Closing(dt=1e-3, hold_dt_max=1e-3))
    assert a.at_rest and b.at_rest
    assert a.grasped == b.grasped and a.contacts == b.contacts
    np.testing.assert_array_equal(a.in_contact, b.in_contact)
    assert abs(a.margin - b.margin) < 2e-3                  # N
    np.testing.assert_allclose(a.q, b.q, atol=5e-3)         # rad


def test_the_adaptive_hold_gives_the_verdicts_of_1khz_stepping_on_the_shipped_family():
    """The default closing (hold steps up to 20 ms) against hand_sim's fixed 1 kHz stepping, the Table's
    finger on every part of config/parts/machined.yaml: the same verdict and mode on every part; the
    same contacts, joints within 1 mrad and margins within 1 mN where no finger sits on a tie between two
    rest states (at most one part: a finger on a centred ball resting on S1 alone or on S1 and S2)."""
    fam = load_parts(ROOT / 'config' / 'parts' / 'machined.yaml')
    fast, ref = Closing(), Closing(dt=1e-3, hold_dt_max=1e-3)
    ties = 0
    for part in fam.parts:
        a, b = grasp_part(P, part, f10=2.0, closing=fast), grasp_part(P, part, f10=2.0, closing=ref)
        assert a.at_rest and b.at_rest and (a.grasped, a.mode) == (b.grasped, b.mode), part.name
        if a.contacts != b.contacts:
            ties += 1
            continue
        np.testing.assert_allclose(a.q, b.q, atol=1e-3, err_msg=part.name)
        assert (math.isnan(a.margin) and math.isnan(b.margin)) or abs(a.margin - b.margin) < 1e-3, part.name
    assert ties <= 1


# -- scores --------------------------------------------------------------------------------------------
def test_score_table_is_the_weighted_fraction_and_the_least_grasped_margin():
    rng = np.random.default_rng(3)
    g = rng.random((50, 7)) < 0.5
    m = rng.normal(0.0, 0.1, (50, 7))
    w = rng.uniform(0.5, 3.0, 7)
    score, margin = score_table(g, m, w)
    for d in range(50):
        assert score[d] == pytest.approx(sum(w[p] for p in range(7) if g[d, p]) / w.sum(), rel=1e-12)
        sel = [m[d, p] for p in range(7) if g[d, p]]
        assert (math.isnan(margin[d]) if not sel else margin[d] == min(sel))


def test_objective_ranks_score_first_then_margin():
    w = [1.0, 2.0, 1.0]
    assert objective(0.5, -10.0, w) < objective(0.25, 10.0, w)            # one more part beats any margin
    assert objective(0.5, 0.2, w) < objective(0.5, 0.1, w) < objective(0.5, math.nan, w)


def test_invalid_design_scores_zero_with_its_error():
    ctx = StudyContext(P, (Part('ball', Workpiece.make('sphere', [0.03])),), 2.0)
    r = evaluate_design({'k4': 0.05}, ctx)                 # k4 > l3: not on the distal phalanx
    assert r.score == 0.0 and r.parts_grasped == 0 and math.isnan(r.margin)
    assert "parameter 'k4'" in r.error


def test_design_id_names_the_full_design_in_its_study():
    ctx = StudyContext(P, (Part('ball', Workpiece.make('sphere', [0.03])),), 2.0)
    a = design_id({'c2': 0.014}, ctx)
    assert a == design_id({'c2': 0.014}, ctx)
    assert a == design_id({'c2': 0.014, 'a2': P.a2}, ctx)                 # the same design
    assert a != design_id({'c2': 0.0140000001}, ctx)
    other = StudyContext(P, ctx.parts, 3.0)
    assert design_id({'c2': 0.014}, other)[:6] != a[:6]                    # another study (f10)


def test_grid_and_lhs_designs_are_deterministic_and_within_bounds():
    spec = spec_from_document({'parameters': {'delta7': {'min': 0.6, 'max': 1.6},
                                              'c2': {'min': 0.01, 'max': 0.02, 'n': 3}}})
    g = grid_designs(spec.bounds, 20)
    assert len(g) == 6 * 3 and {d['c2'] for d in g} == {0.01, 0.015, 0.02}
    a, b, c = lhs_designs(spec.bounds, 8, 1), lhs_designs(spec.bounds, 8, 1), lhs_designs(spec.bounds, 8, 2)
    assert a == b and a != c
    for bd in spec.bounds:
        x = np.array([d[bd.name] for d in a])
        assert np.all((x >= bd.lo) & (x <= bd.hi))
        counts = np.histogram(x, bins=8, range=(bd.lo, bd.hi))[0]
        assert np.all(counts == 1)                            # one design per stratum (Latin hypercube)
    assert de_population(4, 30) == (15, 1) and de_population(2, 10) == (10, 0)


def test_design_imports_the_cores_only_and_dask_lazily():
    """design/layout.md: design/ calls sim/, model/ and the monitor's core (its verdict is the monitor's),
    never nodes/, testing/ or rclpy; cli/ and bench/ do not import testing/; the serial path does not
    import Dask."""
    import subprocess
    import sys
    code = ('import sys, hand_grasp.design.runner, hand_grasp.design.plot, hand_grasp.cli.design_study\n'
            'print("\\n".join(m for m in sys.modules if m.startswith(("hand_grasp", "distributed", "rclpy"))))')
    r = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    mods = set(r.stdout.split())
    assert {'hand_grasp.sim.quasistatic', 'hand_grasp.model', 'hand_grasp.monitor.core', 'hand_grasp.design.grasp'} <= mods
    assert not {m for m in mods if m.split('.')[1:2] in (['nodes'], ['testing']) or m.startswith('rclpy')}, sorted(mods)
    assert not {m for m in mods if m.startswith('distributed')}, sorted(mods)
    assert 'hand_grasp.testing' not in (ROOT / 'bench' / 'bench_study.py').read_text()


@pytest.mark.parametrize('n,workers', [(0, 2), (1, 2), (3, 2), (24, 1), (24, 2), (96, 2), (1000, 3)])
def test_batches_cover_every_design_largest_first_single_designs_last(n, workers):
    """Guided self-scheduling: every design in exactly one task, sizes non-increasing within 1..MAX_BATCH,
    the last 2 x workers tasks single designs (the workers end together)."""
    sizes = batch_sizes(n, workers)
    assert sum(sizes) == n and all(1 <= s <= MAX_BATCH for s in sizes)
    assert sizes == sorted(sizes, reverse=True)
    assert sizes[-2 * workers:] == [1] * min(n, 2 * workers)
    if n >= 8 * workers * MAX_BATCH:
        assert sizes[0] == MAX_BATCH                   # large first: few tasks for most of the work


def test_a_part_held_with_two_fingers_interpenetrating_is_not_grasped():
    """Issue 19: the default cylinder at 4 N is grasped on the default layout; the same rest state on a
    layout where fingers 2 and 3 stand 2 mm apart (their links pass through each other) is not."""
    from hand_grasp.hand import HandLayout
    from hand_grasp.model import load_params
    from hand_grasp.sim.grasp import grasp_to_rest
    from hand_grasp.sim.quasistatic import HandSim
    from hand_grasp.sim.workpiece import Workpiece
    p = load_params('config/hand_stable.yaml')
    rs = grasp_to_rest(HandSim(p, workpiece=Workpiece.make('cylinder')), 4.0, 0.3, max_hold=4.0)
    ok, _, _, _, res = judge(p, rs.q, rs.position, rs.in_contact, 4.0)
    assert ok and res.overlaps == []
    ok, _, _, _, res = judge(p, rs.q, rs.position, rs.in_contact, 4.0, HandLayout(finger_spacing=0.002))
    assert not ok and res.overlaps
