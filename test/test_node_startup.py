"""How the nodes take their parameters at start-up: integers for decimals as ROS users type them, and a
missing or malformed parameter file stops a node with one line (exit 2), not a traceback."""
from __future__ import annotations

import subprocess
from contextlib import ExitStack

import pytest
from rcl_interfaces.msg import ParameterType
from rcl_interfaces.srv import GetParameters

from hand_grasp.hand import MAX_ACTUATOR_FORCE
from hand_grasp.nodes import hand_sim, stability_monitor
from hand_grasp.testing.ros import Collector, NodeProcess, executable, ros_env, suite_domain

NODES = ['hand_sim', 'stability_monitor']
READY = {'hand_sim': 'hand_sim: workpiece', 'stability_monitor': 'monitoring joint_states'}


MALFORMED = [('/**: {ros__parameters: {finger: [1, 2', 'not valid YAML'), ('- 1\n- 2\n', 'not a ROS 2 parameter file'),
             ('/**:\n  finger: {l1: 0.06}\n', 'not a ROS 2 parameter file')]
UNKNOWN = [
    ('hand_sim', ['-p', 'workpiece.typo:=cylinder'],
     ["unknown parameter 'workpiece.typo'", 'did you mean workpiece.type?']),
    ('stability_monitor', ['-p', 'warn_margn:=0.1'], ["unknown parameter 'warn_margn'", 'did you mean warn_margin?']),
    ('stability_monitor', ['-p', 'stability_monitor:hand.stifness:=[0.0, 0.0, 0.0, 0.0]'],
     ["unknown parameter 'hand.stifness'", 'did you mean hand.stiffness?']),
]
PALM = ['-p', 'workpiece.type:=sphere', '-p', 'workpiece.size:=[0.035]',
        '-p', 'workpiece.pose:=[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]']
FAILING_AT_ONCE = 4        # starts that must fail, run side by side (each 1.5-2 s of CPU, mostly imports)


def domain() -> int:
    return suite_domain(3)


def start_and_fail(name: str, *ros_args: str, domain_id: int | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([executable(name), '--ros-args', *ros_args], env=ros_env(domain() if domain_id is None
                                                                                   else domain_id),
                          capture_output=True, text=True, timeout=60)


def hand_sim_file_with(line: str) -> str:
    """config/hand.yaml with one finger line replaced (``l1: 0.5``)."""
    import re
    from pathlib import Path
    text = (Path(__file__).resolve().parents[1] / 'config' / 'hand.yaml').read_text()
    key = line.split(':')[0]
    return re.sub(rf'^(\s+){key}: .*$', rf'\g<1>{line}', text, count=1, flags=re.M)


@pytest.fixture(scope='module')
def failing(tmp_path_factory):
    """Every start of this module that must fail (exit 2, one line), started at once when the module's
    first test asks for one, FAILING_AT_ONCE side by side (they were one after another, 17 x 1.5-3 s):
    a dict of futures, a key per start, each test asserting on its own. On a domain of their own (2), not
    the module's other nodes' (3): a node that fails may have created its parameter services already, and
    a test's call to /hand_sim/get_parameters would reach it too."""
    from concurrent.futures import ThreadPoolExecutor
    d = tmp_path_factory.mktemp('failing')
    starts: dict = {}
    typo, bad = d / 'typo.yaml', d / 'l1.yaml'
    typo.write_text('/**:\n  ros__parameters:\n    finger:\n      l11: 0.05\n')
    bad.write_text(hand_sim_file_with('l1: 0.5'))
    # in the order of the tests that take them (the integers test waits for all: its nodes start alone)
    for name in NODES:
        starts['missing', name] = (name, '--params-file', str(d / 'missing.yaml'))
    for k, (content, _) in enumerate(MALFORMED):
        f = d / f'malformed{k}' / 'bad.yaml'
        f.parent.mkdir()
        f.write_text(content)
    for name in NODES:
        for k, (content, _) in enumerate(MALFORMED):
            starts['malformed', name, content] = (name, '--params-file', str(d / f'malformed{k}' / 'bad.yaml'))
    starts['size'] = ('hand_sim', '-p', 'workpiece.size:=[-1.0]')
    starts['palm'] = ('hand_sim', *PALM)
    for name, ros_args, _ in UNKNOWN:
        starts['unknown', name, *ros_args] = (name, *ros_args)
    for name in NODES:
        starts['typo', name] = (name, '--params-file', str(typo))
        starts['l1', name] = (name, '--params-file', str(bad))
    with ThreadPoolExecutor(FAILING_AT_ONCE) as pool:
        yield {key: pool.submit(start_and_fail, *argv, domain_id=suite_domain(2)) for key, argv in starts.items()}


def one_fatal_line(r: subprocess.CompletedProcess, name: str) -> str:
    assert r.returncode == 2, (r.returncode, r.stderr)
    lines = [x for x in r.stderr.splitlines() if x.strip()]
    assert len(lines) == 1 and lines[0].startswith(f'[{name}] FATAL: '), r.stderr
    assert 'Traceback' not in r.stderr + r.stdout
    return lines[0]


@pytest.mark.parametrize('name', NODES)
def test_missing_params_file_is_one_line_fatal(name, failing):
    line = one_fatal_line(failing['missing', name].result(), name)
    assert 'missing.yaml' in line and 'cannot read' in line


@pytest.mark.parametrize('content,words', MALFORMED)
@pytest.mark.parametrize('name', NODES)
def test_malformed_params_file_is_one_line_fatal(name, content, words, failing):
    line = one_fatal_line(failing['malformed', name, content].result(), name)
    assert 'bad.yaml' in line and words in line


def test_workpiece_size_without_type_says_so(failing):
    line = one_fatal_line(failing['size'].result(), 'hand_sim')
    assert "'workpiece.size'" in line and "workpiece.type is 'none'" in line and 'a none takes' not in line


def test_a_workpiece_through_the_palm_is_refused_naming_the_parameter(failing):
    """The issue's chattering case, sphere 0.035 at z = 0, is not simulated: exit 2 naming workpiece.pose."""
    line = one_fatal_line(failing['palm'].result(), 'hand_sim')
    assert "'workpiece.pose'" in line and 'intersects the palm' in line


def test_integers_for_decimal_parameters_at_startup(tmp_path, failing):
    """-p sim_rate:=500, -p warn_margin:=0, integers in a parameter file: taken as the numbers they are."""
    for start in failing.values():          # ended: the two nodes below start without them beside
        start.exception()
    f = tmp_path / 'ints.yaml'
    f.write_text('/**:\n  ros__parameters:\n    hand:\n      damping: [1, 1, 1, 1]\n    finger:\n      f10: 2\n')
    params = {'hand_sim': {'sim_rate': 500, 'publish_rate': 50, 'workpiece.pose': [0, 0, 0, 0, 0, 0]},
              'stability_monitor': {'warn_margin': 0, 'stale_timeout': 2}}       # -p NAME:=500 etc.
    want = {'hand_sim': {'sim_rate': 500.0, 'publish_rate': 50.0, 'hand.damping': [1.0] * 4, 'finger.f10': 2.0,
                         'workpiece.pose': [0.0] * 6},
            'stability_monitor': {'warn_margin': 0.0, 'stale_timeout': 2.0, 'finger.f10': 2.0, 'hand.damping': [1.0] * 4}}
    with ExitStack() as stack:              # both nodes started side by side (different names, one domain)
        procs = {name: stack.enter_context(NodeProcess(name, domain_id=domain(), params_file=str(f),
                                                       params=params[name])) for name in NODES}
        c = stack.enter_context(Collector({}, domain_id=domain()))
        for name, proc in procs.items():
            assert ':=500' in ' '.join(proc.cmd) or ':=0' in ' '.join(proc.cmd)
            names = list(want[name])
            res = c.call(GetParameters, f'/{name}/get_parameters', GetParameters.Request(names=names),
                         ready_timeout=30.0)
            for n, v in zip(names, res.values):
                if isinstance(want[name][n], list):
                    assert v.type == ParameterType.PARAMETER_DOUBLE_ARRAY, (n, v)
                    assert list(v.double_array_value) == want[name][n], (n, v)
                else:
                    assert v.type == ParameterType.PARAMETER_DOUBLE and v.double_value == want[name][n], (n, v)
            assert proc.alive() and READY[name] in proc.output() and 'FATAL' not in proc.output(), proc.output()
    assert [p.proc.returncode for p in procs.values()] == [0, 0], {n: p.proc.returncode for n, p in procs.items()}


def test_max_actuator_force_is_one_constant_for_both_nodes():
    for specs in (hand_sim.SPECS, stability_monitor.SPECS):
        s = next(x for x in specs if x.name == 'max_actuator_force')
        assert s.default == MAX_ACTUATOR_FORCE and s.lo == 0.0 and s.description.startswith('N, ')
    sim = next(x for x in hand_sim.SPECS if x.name == 'max_actuator_force')
    assert sim.hi == MAX_ACTUATOR_FORCE            # the simulator accepts no more than it handles


@pytest.mark.parametrize('name', NODES)
def test_the_warm_up_compiles_every_kernel_the_node_calls(name):
    """A node compiles its kernels before it subscribes (hand_grasp.nodes.warmup): afterwards its callbacks,
    in every branch (for the monitor: joint states without contact_forces, with closed contacts at measured
    points, bad input, STALE; for hand_sim: every workpiece type, commands, reset), compile nothing more. A
    kernel compiled at the first message costs 10 to 30 s on a cold cache, and the monitor lost the joint
    states that came meanwhile."""
    import json
    import sys
    from pathlib import Path
    pytest.importorskip('numba')
    r = subprocess.run([sys.executable, str(Path(__file__).with_name('ros_warmup_probe.py')), name],
                       env=ros_env(domain()), capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert out['dispatchers'] > 10 and out['calls'] > 20, out           # it saw the kernels and drove the node
    assert out['compiled_after_warm_up'] == {}, out


@pytest.mark.parametrize('name,ros_args,words', UNKNOWN)
def test_unknown_parameters_are_refused_with_the_closest_name(name, ros_args, words, failing):
    """Issue 23: -p workpiece.typo:=cylinder, warn_margn, ... ran with the defaults and said nothing."""
    line = one_fatal_line(failing['unknown', name, *ros_args].result(), name)
    assert all(w in line for w in words), line


@pytest.mark.parametrize('name', NODES)
def test_unknown_and_bad_parameters_in_a_file_are_refused_naming_them(name, failing):
    """finger.l11 in a parameter file (its /** section, read by both nodes): refused, closest finger.l1;
    finger.l1: 0.5 names finger.l1 (it named finger.b1, the rod of the loop it no longer closes)."""
    line = one_fatal_line(failing['typo', name].result(), name)
    assert "unknown parameter 'finger.l11' (did you mean finger.l1?)" in line, line
    line = one_fatal_line(failing['l1', name].result(), name)
    assert "parameter 'finger.l1': with this value, Loop 3" in line and '(got 0.5)' in line, line


def test_mixed_integer_lists_and_other_nodes_parameters_in_a_shared_file(tmp_path):
    """A list of doubles with integer entries, [0, 0, 0.035, 1.5708, 0, 0], which rcl refuses ('Sequence
    should be of same type'), from a file and from -p, and at run time as ros2cli sends it (a STRING:
    it types a mixed list so); hand_sim's workpiece.* in the /** section the monitor reads too: accepted."""
    from rcl_interfaces.msg import Parameter as ParameterMsg, ParameterValue
    from rcl_interfaces.srv import SetParameters
    f = tmp_path / 'cell.yaml'
    f.write_text('/**:\n  ros__parameters:\n    workpiece:\n      type: cylinder\n'
                 '      pose: [0, 0, 0.035, 1.5708, 0, 0]\n')
    with NodeProcess('hand_sim', domain_id=domain(), params_file=str(f), args=['--ros-args', '-p', 'hand.gravity:=[0, 0, -9.81]'],
                     params={'publish_rate': 20.0}) as sim, \
            NodeProcess('stability_monitor', domain_id=domain(), params_file=str(f)) as mon, \
            Collector({}, domain_id=domain()) as c:
        names = ['workpiece.pose', 'hand.gravity']
        res = c.call(GetParameters, '/hand_sim/get_parameters', GetParameters.Request(names=names), ready_timeout=30.0)
        assert [list(v.double_array_value) for v in res.values] == [[0.0, 0.0, 0.035, 1.5708, 0.0, 0.0],
                                                                   [0.0, 0.0, -9.81]], res
        typed = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value='[0,0,0.04,1.5708,0,0]')
        r = c.call(SetParameters, '/hand_sim/set_parameters', SetParameters.Request(
            parameters=[ParameterMsg(name='workpiece.pose', value=typed)]))
        assert r.results[0].successful, r.results[0].reason
        res = c.call(GetParameters, '/hand_sim/get_parameters', GetParameters.Request(names=['workpiece.pose']))
        assert list(res.values[0].double_array_value) == [0.0, 0.0, 0.04, 1.5708, 0.0, 0.0]
        typed.string_value = '[0, 0, "up"]'
        r = c.call(SetParameters, '/hand_sim/set_parameters', SetParameters.Request(
            parameters=[ParameterMsg(name='workpiece.pose', value=typed)]))
        assert not r.results[0].successful and "'workpiece.pose'" in r.results[0].reason
        c.call(GetParameters, '/stability_monitor/get_parameters', GetParameters.Request(names=['warn_margin']),
               ready_timeout=30.0)
        assert sim.alive() and mon.alive(), sim.output() + mon.output()
        assert READY['stability_monitor'] in mon.output() and 'FATAL' not in mon.output() + sim.output()
