"""Simulator tests that kill mutants test_sim.py lets live (./run.sh mutate sim)."""
from __future__ import annotations

import numpy as np
import pytest

from hand_grasp.hand import HandLayout
from hand_grasp.model import FingerParams, kernel
from hand_grasp.model.geometry import block
from hand_grasp.model.links import links_from_points
from hand_grasp.sim.quasistatic import HandSim
from hand_grasp.sim.workpiece import Workpiece

P = FingerParams()


@pytest.mark.parametrize('kind', ['cylinder', 'sphere'])
def test_contact_location_is_the_minimum_of_the_gap_along_the_face(kind):
    """Each closed contact sits where the workpiece's distance along its link's face is least: a
    dense search of wp.sdf along the face line, around the published point, finds its minimum
    within 0.1 mm of it (the face is sampled every L/32, about 2 mm: the location is refined
    between the samples)."""
    wp = Workpiece.make(kind)
    sim = HandSim(P, workpiece=wp)
    for _ in range(1500):
        st = sim.step(2.0, 1e-3)
    G, R = HandLayout().bases(P)
    links = links_from_points(P, kernel.run(block(P), st.q, full=True)[0])
    d = np.einsum('fij,fkj->fki', R, links.dir[..., 0])                 # link directions, hand frame
    delta = np.linspace(-3e-3, 3e-3, 1201)
    checked = 0
    for f, k in zip(*np.nonzero(st.in_contact)):
        if not 3e-3 < st.k[f, k] < links.length[k] - 3e-3:
            continue
        pts = st.position[f, k] + delta[:, None] * d[f, k]
        best = delta[np.argmin(wp.sdf(pts))]
        assert abs(best) < 1e-4, (f, k, best)
        checked += 1
    assert checked >= 2


def test_grasp_to_rest_is_sim_step_in_a_python_loop():
    """sim.grasp.grasp_to_rest (one compiled call) against HandSim.step driven by the same f10 ramp:
    the same rest time, configuration, forces, contact locations, points and first closings."""
    from hand_grasp.sim.grasp import grasp_to_rest
    hold, ramp, dt = 2.0, 0.2, 1e-3
    a = HandSim(P, workpiece=Workpiece.make('cylinder'))
    rs = grasp_to_rest(a, hold, ramp, max_hold=2.0, dt=dt)
    assert rs.at_rest and ramp < rs.t < ramp + 2.0
    b = HandSim(P, workpiece=Workpiece.make('cylinder'))
    first = np.full((3, 4), np.nan)
    n_ramp = int(round(ramp / dt))
    for s in range(int(round((ramp + 2.0) / dt))):
        st = b.step(hold * min(1.0, (s + 0.5) * dt / ramp), dt)
        first[np.isnan(first) & (st.force > 0)] = (s + 1) * dt
        if s + 1 >= n_ramp and np.all(np.abs(st.qdot) < b.config.rest_speed):
            break
    assert rs.t == pytest.approx((s + 1) * dt, abs=1e-12)
    np.testing.assert_allclose(rs.q, st.q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(rs.force, st.force, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(rs.k, st.k, rtol=0, atol=1e-12)
    np.testing.assert_allclose(rs.position, st.position, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(rs.in_contact, st.in_contact)
    np.testing.assert_allclose(rs.first_contact, first, rtol=0, atol=1e-12)
    assert np.isfinite(first).any() and np.isnan(first).any()


@pytest.mark.parametrize('shape, size', [('cylinder', [0.03, 0.1]), ('sphere', [0.035]), ('box', [0.05, 0.05, 0.05]),
                                         ('none', [])])
def test_screening_far_faces_changes_no_state_of_a_grasp(shape, size):
    """grasp_to_rest with the far faces sampled coarsely (screen, the default) and with every face sampled:
    bitwise the same rest time, joints, forces, first closings, and (the last state being exact) contact
    locations, points and gaps; fixed and growing hold steps alike."""
    from hand_grasp.sim.grasp import grasp_to_rest
    for dt_max in (None, 0.02):
        runs = [grasp_to_rest(HandSim(P, workpiece=Workpiece.make(shape, size)), 2.0, 0.2, 2.0, 5e-3, None, dt_max,
                              0.005, screen) for screen in (True, False)]
        a, b = runs
        assert a.t == b.t and a.at_rest == b.at_rest
        for name in ('q', 'force', 'k', 'gap', 'first_contact', 'position'):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=f'{name}, dt_max {dt_max}')
    assert shape == 'none' or a.in_contact.any()


def test_close_on_records_the_order_of_first_closings_as_its_events_say():
    """GraspRecord.order(finger): contacts 1..4 in the order of their first closing events; the
    events' times are the record's first_contact."""
    from hand_grasp.sim.grasp import ForceProfile, close_on
    r = close_on(HandSim(P, workpiece=Workpiece.make('cylinder')),
                 ForceProfile(hold=2.0, ramp=0.3, hold_time=0.6, release=0.3))
    for finger in (1, 2, 3):
        firsts: dict[int, float] = {}
        for e in r.events:
            if e.finger == finger and e.closed and e.contact not in firsts:
                firsts[e.contact] = e.t
        assert r.order(finger) == sorted(firsts, key=lambda c: (firsts[c], c))
        for c, t in firsts.items():
            assert r.first_contact[finger - 1, c - 1] == t
        assert len(firsts) >= 1 and all(1 <= c <= 4 for c in firsts)
    assert any(len(r.order(f)) >= 2 for f in (1, 2, 3))


def test_grasp_record_order_and_openings_under_load():
    from hand_grasp.sim.grasp import ContactEvent, GraspRecord
    ev = [ContactEvent(1, 1, 0.05, True, 0.0, 0.2),           # a closing
          ContactEvent(1, 2, 0.10, False, 0.3, 0.5),          # opened while f10 = 0.5 N pushed
          ContactEvent(2, 3, 0.20, False, 0.1, 0.0),          # opened in the release (f10 = 0)
          ContactEvent(3, 4, 0.30, False, 0.2, 4.0)]          # opened under 4 N
    fc = np.array([[0.3, 0.1, np.nan, 0.2], [np.nan] * 4, [0.0, 0.0, 0.5, np.nan]])
    r = GraspRecord(t=None, f10=None, q=None, qdot=None, force=None, in_contact=None, states=[], events=ev,
                    held=None, released=None, spring_torque_held=None, first_contact=fc)
    assert r.opened_under_load() == [ev[1], ev[3]]
    assert r.order(1) == [2, 4, 1] and r.order(2) == [] and r.order(3) == [1, 2, 3]


def test_force_profile_ramps_linearly_then_holds_then_releases():
    """f10 = hold t / ramp during the ramp (exact at these binary fractions), hold until hold_end, then 0."""
    from hand_grasp.sim.grasp import ForceProfile
    fp = ForceProfile(hold=5.0, ramp=2.0, hold_time=1.5, release=3.0)
    ts = (0.0, 0.5, 1.0, 1.5, 2.0, 3.25, 3.5, 6.0)
    assert [fp.f10(t) for t in ts] == [0.0, 1.25, 2.5, 3.75, 5.0, 5.0, 0.0, 0.0]
    assert (fp.duration, fp.hold_end) == (6.5, 3.5)


def test_close_on_records_the_steps_of_a_python_loop_sampled_every_kth_from_its_own_start():
    """close_on against HandSim.step in a loop on a twin simulator: the samples are the states of
    steps 0, every, 2 every, ... and the last, their times counted from close_on's start (both sims
    stepped 7 ms before it), held = the state of the last step of the hold with its spring torque,
    released = the last state."""
    from hand_grasp.sim.grasp import ForceProfile, close_on
    prof, dt, every = ForceProfile(hold=2.0, ramp=0.2, hold_time=0.3, release=0.2), 1e-3, 10
    a, b = (HandSim(P, workpiece=Workpiece.make('cylinder')) for _ in range(2))
    for sim in (a, b):
        for _ in range(7):
            sim.step(0.0, dt)
    t0 = b.t
    rec = close_on(a, prof, dt=dt, every=every)
    n, hold_step = 700, 500
    states, tau_held = [], None
    for s in range(n):
        states.append(b.step(prof.f10((s + 0.5) * dt), dt))
        if s == hold_step - 1:
            tau_held = b.spring_torque.copy()
    idx = [s for s in range(n) if s % every == 0 or s == n - 1]
    assert t0 > 0 and len(rec.states) == len(idx) == 71
    np.testing.assert_array_equal(rec.t, [states[s].t - t0 for s in idx])
    np.testing.assert_array_equal(rec.f10, [states[s].f10[0] for s in idx])
    np.testing.assert_array_equal(rec.q, np.stack([states[s].q for s in idx]))
    np.testing.assert_array_equal(rec.held.q, states[hold_step - 1].q)
    np.testing.assert_array_equal(rec.spring_torque_held, tau_held)
    np.testing.assert_array_equal(rec.released.q, states[-1].q)


def test_a_finger_exactly_closed_tol_from_the_open_posture_has_not_closed():
    """finger_status at rest, no contact, f10 > 0: CLOSED_EMPTY only farther than CLOSED_TOL (rad)
    from the open posture; exactly CLOSED_TOL (1e-3 - 0 is exact) is still OPEN."""
    from hand_grasp.sim.quasistatic import CLOSED_EMPTY, CLOSED_TOL, OPEN, finger_status
    q = np.zeros((3, 4))
    q[0, 2], q[1, 2] = CLOSED_TOL, np.nextafter(CLOSED_TOL, 1.0)
    status = finger_status(np.zeros((3, 4), bool), np.zeros((3, 4)), np.full(3, 1.0), q, np.zeros(4), 0.01)
    assert status.tolist() == [OPEN, CLOSED_EMPTY, OPEN]


def test_sim_config_is_frozen():
    """A SimConfig is a value (shared by simulators, a default argument): its fields cannot be set."""
    import dataclasses

    from hand_grasp.sim.quasistatic import SimConfig
    with pytest.raises(dataclasses.FrozenInstanceError):
        SimConfig().rest_speed = 1.0


def test_the_palm_check_samples_the_whole_palm_disc_and_refuses_only_beyond_the_tolerance():
    """workpiece_problem: a sphere sunk 35 mm into the palm is refused naming the palm and the depth;
    a sphere of radius INTERSECTION_TOL centred on the palm's centre (a grid point, 0.0: its depth is
    exactly the tolerance) is not refused, one a float wider is."""
    from hand_grasp.sim.quasistatic import INTERSECTION_TOL, SimConfig, workpiece_problem

    def problem(wp: Workpiece) -> str:
        return workpiece_problem(P, SimConfig(), HandLayout(), wp)
    deep = problem(Workpiece.make('sphere', [0.035], [0.0] * 6))
    assert 'intersects the palm by 35.0 mm' in deep, deep
    assert problem(Workpiece.make('sphere', [INTERSECTION_TOL], [0.0] * 6)) == ''
    wider = problem(Workpiece.make('sphere', [np.nextafter(INTERSECTION_TOL, 1.0)], [0.0] * 6))
    assert 'intersects the palm by 0.1 mm' in wider, wider


@pytest.mark.parametrize('kind', ['cylinder', 'sphere', 'box'])
def test_every_contact_location_lies_on_its_link_open_or_closed(kind):
    """HandState.k (m along the link) of every contact, open or closed, is within [0, L] of its
    link, at the open posture and while closing: the closest sample may be a face's end (k = 0 or
    L exactly), where no parabola refines it."""
    from hand_grasp.model.links import lengths
    L = lengths(P)
    sim = HandSim(P, workpiece=Workpiece.make(kind))
    states = [sim.state] + [sim.step(2.0, 1e-3) for _ in range(400)]
    ends = 0
    for st in states:
        assert np.all(st.k >= 0.0) and np.all(st.k <= L), (st.t, st.k)
        ends += int(np.sum((st.k == 0.0) | (st.k == L)))
    assert ends > 0          # the ends are reached (the test sees them)
