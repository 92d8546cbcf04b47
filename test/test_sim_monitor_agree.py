"""One hand, one verdict (issue 19): the monitor's core, configured as the node is by default
(criterion 'hand': the springs of the scenario's hand.*), computes at rest the contact forces the
simulator applies, on every scenario of config/scenarios at 1, 3 and 5 N, and says the same of them."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hand_grasp.monitor.core import S_EJECTION_RISK, S_OK, S_SINGULAR, FingerInput, Monitor, MonitorConfig, ParsedState
from hand_grasp.scenario import load_scenario
from hand_grasp.sim.quasistatic import HandSim, SimConfig

SCENARIOS = sorted((Path(__file__).resolve().parents[1] / 'config' / 'scenarios').glob('*.yaml'))
FORCES = (1.0, 3.0, 5.0)
TOL = 1e-6          # N
#: (scenario, f10) -> fingers the monitor finds singular (cond(J_c) above COND_MAX) where the simulator
#: holds the part, where the two do not both compute f: none on the 75 mm layout (on the 50 mm one,
#: finger 2 on the box at 5 N)
SINGULAR: dict[tuple[str, float], set[int]] = {}


def at_rest(path: Path, f10: float):
    """(scenario, simulator config, the state at rest under f10 N on every finger)."""
    sc = load_scenario(path)
    cfg = SimConfig(**sc.sim)
    sim = HandSim(sc.params, cfg, sc.hand, sc.workpiece)
    for _ in range(60):
        st = sim.steps(np.full(3, f10), 1e-3, 100)
        if np.abs(st.qdot).max() < 1e-8:
            break
    return sc, cfg, st


@pytest.fixture(scope='module')
def rests():
    return {(p.stem, f): at_rest(p, f) for p in SCENARIOS for f in FORCES}


def judge(sc, cfg: SimConfig, st, criterion: str = 'hand'):
    """The monitor's result on the state st, the springs as the node's criterion takes them."""
    mcfg = MonitorConfig(spring_stiffness=cfg.stiffness if criterion == 'hand' else None,
                         spring_rest_offset=cfg.rest_offset)
    parsed = ParsedState([FingerInput(st.q[i].copy(), float(st.f10[i]), 'effort', qdot=st.qdot[i].copy())
                          for i in range(3)])
    return Monitor(sc.params, mcfg, hand=sc.hand).evaluate(parsed, st.in_contact, st.position)


@pytest.mark.parametrize('f10', FORCES)
@pytest.mark.parametrize('name', [p.stem for p in SCENARIOS])
def test_the_monitor_computes_the_simulator_s_contact_forces_at_rest(rests, name, f10):
    sc, cfg, st = rests[(name, f10)]
    assert np.abs(st.qdot).max() < 1e-6, 'the simulation did not come to rest'
    res = judge(sc, cfg, st)
    singular = {r.finger for r in res.fingers if r.status == S_SINGULAR}
    assert singular == SINGULAR.get((name, f10), set())
    for r in res.fingers:
        i = r.finger - 1
        assert np.array_equal(r.considered, st.in_contact[i])
        if r.finger in singular:
            continue
        assert r.status in (S_OK, S_EJECTION_RISK), r.message
        closed = st.in_contact[i]
        np.testing.assert_allclose(r.f[closed], st.force[i][closed], rtol=0, atol=TOL, err_msg=r.message)
        # the same verdict: the simulator holds every closed contact with f >= 0
        assert r.stable == bool(np.all(st.force[i][closed] >= -TOL))


def test_the_paper_criterion_differs_from_the_simulated_hand(rests):
    """Without the springs the monitor's forces are not the simulator's (why 'hand' is the default)."""
    worst = 0.0
    for (name, f10), (sc, cfg, st) in rests.items():
        res = judge(sc, cfg, st, 'paper')
        for r in res.fingers:
            if r.status in (S_OK, S_EJECTION_RISK):
                closed = st.in_contact[r.finger - 1]
                worst = max(worst, float(np.abs(r.f[closed] - st.force[r.finger - 1][closed]).max()))
    assert worst > 0.05
