"""Compile (or load from numba's cache) every kernel a node calls, before the node exists.

numba compiles a kernel at its first call: 10 to 30 s here with a cold cache, well under 1 s from
the cache. A node that did it on its first message would have subscribed long before it could
answer: stability_monitor lost the joint states that came meanwhile (its queue keeps the last 100)
and, with its timers blocked, judged the silence STALE. Done here, a node's topics appear only once
it is ready.

Each function runs the node's own calls into the core, every branch the node can take, with the
shapes and dtypes of its messages (three fingers, float64), so that no later call compiles again.
test_node_startup checks this by counting each dispatcher's compiled signatures after a warm-up
and after a session that takes the node's other branches. No rclpy here: it runs before rclpy.init.
"""
from __future__ import annotations

import numpy as np

from hand_grasp.hand import N_FINGERS, HandLayout
from hand_grasp.model import FingerParams, home


def monitor_paths(p: FingerParams | None = None) -> None:
    """stability_monitor's calls: Monitor.evaluate without contacts (model.evaluate, the paper's
    criterion), with closed contacts at nominal and at measured points, with and without return
    springs; stale(); stability_markers of each."""
    from hand_grasp.monitor.core import JOINT_NAMES, Monitor, MonitorConfig, joint_name, parse_joint_state
    from hand_grasp.viz.stability_markers import stability_markers

    p = FingerParams() if p is None else p
    hand = HandLayout()
    q = np.tile(home(p).q, (N_FINGERS, 1))
    names = [joint_name(i + 1, j) for i in range(N_FINGERS) for j in JOINT_NAMES]
    state = parse_joint_state(names, q.ravel().tolist(), [0.0] * len(names), [], actuator_force=[p.f10],
                              nominal_f10=p.f10)
    closed = np.ones((N_FINGERS, 4), bool)
    positions = np.zeros((N_FINGERS, 4, 3))
    for springs in (None, (0.01, 0.01, 0.01, 0.01)):
        mon = Monitor(p, MonitorConfig(spring_stiffness=springs), hand=hand)
        for contacts, points in ((None, None), (closed, None), (closed, positions)):
            res = mon.evaluate(state, contacts, points)
            stability_markers(p, hand, res.fingers, points)
        mon.stale(1.0)
    grasp_quality_paths()


def grasp_quality_paths() -> None:
    """stability_monitor's grasp-level judgement (grasp.wrench: ConvexHull and linprog) of one grasp
    in force closure: scipy.spatial and scipy.optimize, which grasp.wrench imports only where it
    calls them (hand_sim, which imports it, never judges), loaded here rather than in the first
    joint-state callback that judges a held grasp. Four contacts on a tetrahedron, pushing inwards."""
    from hand_grasp.grasp.wrench import grasp_quality
    pts = np.array([[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]]) * 0.02
    q = grasp_quality(pts, -pts / np.linalg.norm(pts, axis=1, keepdims=True), np.ones(4), 0.5)
    assert q.force_closure and q.balanced, q


def sim_paths(p: FingerParams | None = None) -> None:
    """hand_sim's calls: HandSim on every workpiece type, stepped, reset; hand_markers and the passive
    joints of a state."""
    from hand_grasp.description.tree import passive_joint_state
    from hand_grasp.sim.quasistatic import HandSim, SimConfig, workpiece_problem
    from hand_grasp.sim.workpiece import TYPES, Workpiece
    from hand_grasp.viz.markers import hand_markers

    p = FingerParams() if p is None else p
    cfg, hand = SimConfig(), HandLayout()
    sim = HandSim(p, cfg, hand, Workpiece.make('none'))
    for type_ in TYPES:
        wp = Workpiece.make(type_)
        workpiece_problem(p, cfg, hand, wp)
        sim.set_workpiece(wp)
        for _ in range(2):
            st = sim.step(np.full(N_FINGERS, p.f10), 1e-3)
        hand_markers(p, hand, st.q, st.force, st.in_contact, st.position, st.normal, (wp.type, wp.size, wp.pose),
                     link_thickness=cfg.link_thickness)
        passive_joint_state(p, hand, st.q, st.qdot)           # joint_states' passive joints (description)
        sim.reset()
    grasp_action_paths(p, sim)


def grasp_action_paths(p: FingerParams, sim) -> None:
    """hand_sim's grasp action: stability_monitor's verdict (action.session.judge) of a published state,
    with the hand's springs and the contacts at their measured points."""
    from hand_grasp.action.session import judge, verdict_monitor
    from hand_grasp.monitor.core import JOINT_NAMES, joint_name

    cfg = sim.config
    mon = verdict_monitor(p, sim.hand, cfg.stiffness, cfg.rest_offset, cfg.link_thickness)
    st = sim.state
    names, pos, vel, eff = [], [], [], []
    for i in range(N_FINGERS):
        names += [joint_name(i + 1, j) for j in JOINT_NAMES] + [joint_name(i + 1, 'actuator')]
        pos += [*st.q[i].tolist(), float(st.d0[i])]
        vel += [*st.qdot[i].tolist(), 0.0]
        eff += [*st.torque[i].tolist(), float(p.f10)]
    for closed in (st.in_contact, np.ones((N_FINGERS, 4), bool)):
        judge(mon, names, pos, vel, eff, closed, st.position)


def tool_paths(p: FingerParams | None = None) -> None:
    """The tools' calls beyond the nodes' (stability_map, design_sweep, design_study, physics_check):
    the criterion and the finger on many configurations at once (their parallel twins, from
    kernel.PARALLEL_MIN on), with contacts given, the joints a set of closed contacts holds, and a part
    closed to rest in one compiled call (design.grasp_part)."""
    from hand_grasp.design.grasp import grasp_part
    from hand_grasp.design.parts import Part
    from hand_grasp.model import evaluate, evaluate_at, held_joints
    from hand_grasp.model.kernel import PARALLEL_MIN
    from hand_grasp.sim.workpiece import Workpiece
    p = p or FingerParams()
    q = np.tile(home(p).q, (PARALLEL_MIN, 1))
    evaluate(p, q, p.f10)
    evaluate(p, q, np.full(PARALLEL_MIN, p.f10))
    evaluate_at(p, q, np.tile([p.k1, p.k2, p.k3, p.k4], (PARALLEL_MIN, 1)), p.f10)
    held_joints(np.ones((2, 4), bool))
    held_joints(np.ones((2, 4), bool), np.zeros((2, 4), bool))
    grasp_part(p, Part('warm-up', Workpiece.make('cylinder', [0.03, 0.12])), f10=1.0)


#: one warm-up per node, and the tools'; `./run.sh setup` and the test suite run them side by side
#: (compile_cache)
PARTS = (monitor_paths, sim_paths, tool_paths)


def compile_cache(timeout: float = 900.0) -> list[str]:
    """Every part of PARTS in a process of its own, side by side (84 s on two cores with a cold
    cache; numba writes each cache file by an atomic rename), run from / so that
    hand_grasp is imported as the installed nodes import it. The error output of each part that failed."""
    import subprocess
    import sys
    procs = [subprocess.Popen([sys.executable, '-c', f'from hand_grasp.nodes import warmup; warmup.{part.__name__}()'],
                              cwd='/', stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
             for part in PARTS]
    errors = []
    for part, p in zip(PARTS, procs):
        _, err = p.communicate(timeout=timeout)
        if p.returncode != 0:
            errors.append(f'{part.__name__}: {err[-2000:]}')
    return errors


if __name__ == '__main__':
    import sys
    failed = compile_cache()
    print(*failed, sep='\n', file=sys.stderr)
    sys.exit(1 if failed else 0)
