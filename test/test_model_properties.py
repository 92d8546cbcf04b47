"""Property-based tests (hypothesis) of the finger model over random valid designs.

The invariants of test_model_invariants.py, for designs drawn around the Table (lengths x0.8 ... x1.25,
angles x0.9 ... x1.1) and configurations drawn in the closing range: every loop closes, the analytic
derivatives are central differences of the points, the criterion balances the actuator's power by
finite differences of S_i and d0 (not J and T), the neutral finger is mirror-symmetric, and home is
the planar three-phalanx finger. Each oracle comes from the points, not from the model's J or T.
Examples are derandomized: the same cases on every run (CI reproducible).
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from hand_grasp.model import FingerParams, ParameterError, evaluate, geometry, home, layout

from test_model_invariants import planar_J

TABLE = FingerParams()
LENGTHS = ('l1', 'l2', 'l3', 'a0', 'a1', 'a2', 'b1', 'b2', 'c0', 'c1', 'c2')
ANGLES = ('delta7', 'alpha', 'eta')
SETTINGS = settings(max_examples=30, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])


@st.composite
def designs(draw) -> FingerParams:
    """A valid design whose home configuration is defined; contacts at the Table's fractions."""
    ch = {n: getattr(TABLE, n) * draw(st.floats(0.8, 1.25)) for n in LENGTHS}
    ch.update({n: getattr(TABLE, n) * draw(st.floats(0.9, 1.1)) for n in ANGLES})
    ch.update(k1=ch['l1'] / 2, k2=ch['l1'] / 2, k3=ch['l2'] / 2, k4=ch['l3'] / 2)
    try:
        p = TABLE.with_(**ch)
    except ParameterError:
        assume(False)
    assume(geometry(p, home(p).q).reason == 0)
    return p


@st.composite
def configurations(draw, n: int = 8) -> np.ndarray:
    """(n, 4) rad: offsets from home, the closing side larger (theta1, theta6, theta7 close positively)."""
    lo, hi = np.array([-0.1, -0.3, 0.0, 0.0]), np.array([0.5, 0.3, 0.8, 1.2])
    u = np.array(draw(st.lists(st.floats(0.0, 1.0), min_size=4 * n, max_size=4 * n))).reshape(n, 4)
    return lo + u * (hi - lo)


def _defined(p: FingerParams, dq: np.ndarray):
    q = home(p).q + dq
    g = geometry(p, q)
    ok = g.reason == 0
    assume(ok.sum() >= 2)
    return q[ok], geometry(p, q[ok])


def _d(g, a: str, b: str) -> np.ndarray:
    return np.linalg.norm(getattr(g, a).value() - getattr(g, b).value(), axis=-1)


@SETTINGS
@given(designs(), configurations())
def test_every_loop_closes_for_any_design(p, dq):
    """Loop 1 (the spherical four-bar on its sphere), Loops 2-4 (bar lengths) and the actuator's d0."""
    q, g = _defined(p, dq)
    for a, b, length in (('O6', 'O7', p.l2), ('O7', 'P8', p.c2), ('P7', 'P8', p.b2), ('P5', 'P7', p.a2),
                         ('P5', 'P4', p.c1), ('P4', 'P7', abs(p.a2 - p.c1)), ('P4', 'P3', p.b1), ('P3', 'P2', p.a1),
                         ('P11', 'P2', p.c0), ('P11', 'P3', abs(p.a1 - p.c0))):
        np.testing.assert_allclose(_d(g, a, b), length, atol=1e-11, err_msg=f'{a}{b}')
    np.testing.assert_allclose(_d(g, 'P9', 'P11'), g.d0.v, atol=1e-11)
    r = [np.linalg.norm(getattr(g, k).value() - getattr(g, 'O2').value(), axis=-1) for k in ('O3', 'O5')]
    np.testing.assert_allclose(r[0], p.l1, atol=1e-11)                                   # chord of alpha
    np.testing.assert_allclose(r[1], 2 * p.r * np.sin(p.eta / 2), atol=1e-11)             # chord of eta
    np.testing.assert_allclose(_d(g, 'O3', 'O4'), 2 * p.r * np.sin(p.eta / 2), atol=1e-11)
    np.testing.assert_allclose(_d(g, 'O4', 'O5'), p.l1, atol=1e-11)


@SETTINGS
@given(designs(), configurations(4))
def test_derivatives_are_central_differences_for_any_design(p, dq):
    q, g = _defined(p, dq)
    h = 1e-6
    for j in range(4):
        e = np.zeros(4)
        e[j] = h
        gp, gm = geometry(p, q + e), geometry(p, q - e)
        assume(np.all(gp.reason == 0) and np.all(gm.reason == 0))
        for i in range(4):
            fd = (gp.S[i].value() - gm.S[i].value()) / (2 * h)
            np.testing.assert_allclose(g.S[i].jac()[..., j], fd, atol=1e-7, err_msg=f'dS{i + 1}/dq{j}')
        np.testing.assert_allclose(g.d0.d[..., j], (gp.d0.v - gm.d0.v) / (2 * h), atol=1e-7)


@SETTINGS
@given(designs(), configurations(), st.floats(0.1, 20.0))
def test_the_criterion_balances_the_actuator_power_for_any_design(p, dq, f10):
    """f10 (-s) d0' = sum_i f_i n_i . S_i' along random admissible motions, S_i and d0 differenced."""
    q, g = _defined(p, dq)
    c = evaluate(p, q, f10=f10)
    ok = c.valid
    assume(ok.any())
    qdot = np.random.default_rng(7).normal(size=q.shape)
    h = 1e-6
    gp, gm = geometry(p, q + h * qdot), geometry(p, q - h * qdot)
    s = layout(p).actuator_sign
    p_act = f10 * -s * (gp.d0.v - gm.d0.v) / (2 * h)
    p_con = sum(c.f[:, i] * np.sum(g.n[i].value() * (gp.S[i].value() - gm.S[i].value()) / (2 * h), -1)
                for i in range(4))
    np.testing.assert_allclose(p_con[ok], p_act[ok], rtol=1e-5, atol=1e-8 * f10)


@SETTINGS
@given(designs(), configurations())
def test_the_neutral_finger_is_mirror_symmetric_for_any_design(p, dq):
    """theta2 at home: the spherical rectangle is symmetric about the closing plane, so f1 = f2 and
    the actuator does not turn theta2 (dd0/dtheta2 = 0)."""
    dq = dq.copy()
    dq[:, 1] = 0.0
    q, g = _defined(p, dq)
    np.testing.assert_allclose(g.d0.d[..., 1], 0.0, atol=1e-10)
    c = evaluate(p, q)
    ok = c.valid
    np.testing.assert_allclose(c.f[ok, 0], c.f[ok, 1], rtol=1e-8, atol=1e-12)


@SETTINGS
@given(designs())
def test_home_is_the_planar_finger_for_any_design(p):
    c = evaluate(p, home(p).q)
    assert c.valid
    np.testing.assert_allclose(c.J[:, [0, 2, 3]], planar_J(p), atol=1e-9)
    np.testing.assert_allclose(c.J[2:, 1], 0.0, atol=1e-12)


def test_the_strategy_draws_designs_away_from_the_table():
    """The properties are not all checked on the Table: the drawn designs spread over the ranges."""
    seen = []

    @settings(max_examples=30, deadline=None, derandomize=True,
              suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
    @given(designs())
    def collect(p):
        seen.append(p)
    collect()
    l1 = np.array([p.l1 for p in seen])
    assert len(seen) >= 20 and np.ptp(l1) > 0.2 * TABLE.l1
    assert sum(p == TABLE for p in seen) <= 1


if __name__ == '__main__':
    pytest.main([__file__, '-q'])
