"""design_study end to end: serial, an embedded LocalCluster and a real `dask scheduler` with two
`dask worker` processes give the same results file; a worker SIGKILLed mid-study loses and duplicates
nothing; --resume after SIGINT computes only the missing designs; bad inputs are refused before any
work; the optimiser beats the Table's design on the shipped family, and hand_sim grasps a part with it.

Tiny studies (2 parts, a closing bounded at 1 s, 5 designs) keep this file to a couple of minutes."""
from __future__ import annotations

import contextlib
import csv
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hand_grasp.cli import design_study

ROOT = Path(__file__).resolve().parents[1]
TINY_PARTS = """parts:
  - {name: shaft_r30, type: cylinder, size: [0.030, 0.12]}
  - {name: block_50, type: box, size: [0.050, 0.050, 0.050], weight: 2}
"""
TINY_SPEC = """parameters:
  delta7: {min: 0.8, max: 1.6}
  c2: {min: 0.012, max: 0.018}
closing: {dt: 0.005, ramp_time: 0.1, max_time: 1.0}
"""
BUDGET = '4'           # a 2 x 2 grid and the base design (grid: no scipy import in each subprocess)


@pytest.fixture(scope='module')
def tiny(tmp_path_factory):
    d = tmp_path_factory.mktemp('tiny')
    (d / 'parts.yaml').write_text(TINY_PARTS)
    (d / 'spec.yaml').write_text(TINY_SPEC)
    return d


def study_args(d: Path, out: Path, *extra: str) -> list[str]:
    return ['--spec', str(d / 'spec.yaml'), '--parts', str(d / 'parts.yaml'), '--out', str(out), '--method', 'grid',
            '--budget', BUDGET, '--quiet', *extra]


def run_cli(args: list[str], timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, '-m', 'hand_grasp.cli.design_study', *args], capture_output=True, text=True,
                          timeout=timeout)


def rows(path: Path) -> list[list[str]]:
    return list(csv.reader(path.open()))


@pytest.fixture(scope='module')
def reference(tiny):
    """The tiny study computed in this process, serially."""
    out = tiny / 'serial.csv'
    assert design_study.main(study_args(tiny, out, '--scheduler', 'serial')) == 0
    r = rows(out)
    assert r[0][:3] == ['design_id', 'delta7', 'c2'] and len(r) == 1 + 5
    assert len({x[0] for x in r[1:]}) == 5
    return out.read_text()


def free_port() -> int:
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def dask_cli() -> str:
    exe = Path(sys.executable).with_name('dask')
    assert exe.is_file(), f'{exe} missing: the dask CLI comes with distributed (requirements.txt)'
    return str(exe)


@contextlib.contextmanager
def dask_cluster(tmp: Path, n_workers: int = 2):
    """A `dask scheduler` and n `dask worker` processes (no nanny: a killed worker stays dead) on loopback."""
    from distributed import Client
    port = free_port()
    addr = f'tcp://127.0.0.1:{port}'
    procs: list[subprocess.Popen] = []
    logs = []

    def start(name: str, args: list[str]) -> subprocess.Popen:
        log = open(tmp / f'{name}.log', 'w')
        logs.append(log)
        p = subprocess.Popen([dask_cli(), *args], stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        procs.append(p)
        return p

    try:
        start('scheduler', ['scheduler', '--host', '127.0.0.1', '--port', str(port), '--no-dashboard'])
        workers = [start(f'worker{i}', ['worker', addr, '--nworkers', '1', '--nthreads', '1', '--no-nanny',
                                        '--no-dashboard', '--name', f'w{i}', '--local-directory', str(tmp / f'w{i}')])
                   for i in range(n_workers)]
        with Client(addr, timeout=60) as c:
            c.wait_for_workers(n_workers, timeout=120)
        yield addr, workers
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        for log in logs:
            log.close()


# -- the same study, three ways ------------------------------------------------------------------------
def test_serial_local_cluster_and_remote_scheduler_give_the_same_results(tiny, reference, tmp_path):
    local = tmp_path / 'local.csv'
    r = run_cli(study_args(tiny, local, '--scheduler', 'local', '--workers', '2'))
    assert r.returncode == 0, r.stderr[-3000:]
    assert 'local cluster, 2 worker processes' in r.stdout
    assert local.read_text() == reference                       # row for row, byte for byte
    remote = tmp_path / 'remote.csv'
    with dask_cluster(tmp_path) as (addr, _):
        r = run_cli(study_args(tiny, remote, '--scheduler', addr))
    assert r.returncode == 0, r.stderr[-3000:]
    assert f'scheduler {addr} (2 workers now)' in r.stdout
    assert remote.read_text() == reference


def test_a_worker_killed_mid_study_loses_and_duplicates_nothing(tiny, reference, tmp_path):
    from distributed import Client
    out = tmp_path / 'killed.csv'
    with dask_cluster(tmp_path) as (addr, workers):
        proc = subprocess.Popen([sys.executable, '-m', 'hand_grasp.cli.design_study',
                                 *study_args(tiny, out, '--scheduler', addr)], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        killed = None
        with Client(addr, timeout=60) as c:
            deadline = time.monotonic() + 240
            pids = c.run(os.getpid)                                # worker address -> its pid
            while killed is None and time.monotonic() < deadline and proc.poll() is None:
                processing = c.processing()                        # worker address -> keys running there
                for w, keys in processing.items():
                    if any(str(k).startswith('designs-') for k in keys) and out.exists() and len(rows(out)) >= 2:
                        killed = pids[w]
                        os.kill(killed, signal.SIGKILL)              # a design of this worker is in flight
                        break
                time.sleep(0.05)
        stdout, stderr = proc.communicate(timeout=300)
        assert killed is not None, 'no worker was busy with a design after the first row: nothing killed'
        assert killed in [w.pid for w in workers] and any(w.poll() is not None for w in workers)
    assert proc.returncode == 0, stderr[-3000:]
    assert 'computed 5, 0 taken from' in stdout                  # each design computed and written once
    assert out.read_text() == reference


def test_resume_after_sigint_computes_only_the_missing_designs(tiny, reference, tmp_path):
    for attempt in range(3):
        out = tmp_path / f'resumed{attempt}.csv'
        proc = subprocess.Popen([sys.executable, '-m', 'hand_grasp.cli.design_study',
                                 *study_args(tiny, out, '--scheduler', 'serial')], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline and proc.poll() is None:
            if out.exists() and len(rows(out)) >= 1 + 2:               # two designs written
                proc.send_signal(signal.SIGINT)
                break
            time.sleep(0.02)
        _, stderr = proc.communicate(timeout=120)
        if len(rows(out)) < 1 + 5:
            break
        # on a loaded machine the last designs can be done before the signal lands: the study had
        # ended (then the default handler is back and SIGINT ends the interpreter); once more
    else:
        pytest.fail('the study had written every design before the SIGINT landed, three times')
    assert proc.returncode == design_study.INTERRUPTED, stderr[-3000:]
    assert 'interrupted' in stderr and '--resume' in stderr
    done = rows(out)[1:]
    assert 2 <= len(done) < 5 and len({r[0] for r in done}) == len(done)
    want = {r[0]: r for r in list(csv.reader(reference.splitlines()))[1:]}
    assert all(want[r[0]] == r for r in done)                   # the rows written so far are final
    r = run_cli(study_args(tiny, out, '--scheduler', 'serial', '--resume'))
    assert r.returncode == 0, r.stderr[-3000:]
    assert f'resume: {len(done)} designs of this study already in' in r.stdout
    assert f'computed {5 - len(done)}, {len(done)} taken from' in r.stdout
    assert out.read_text() == reference


def test_an_existing_results_file_needs_resume_or_overwrite_and_another_study_is_refused(tiny, reference, tmp_path,
                                                                                      capsys):
    out = tmp_path / 'r.csv'
    out.write_text(reference)
    assert design_study.main(study_args(tiny, out, '--scheduler', 'serial')) == 2
    assert 'exists: --resume' in capsys.readouterr().err
    other = tmp_path / 'other_parts.yaml'
    other.write_text(TINY_PARTS.replace('0.030', '0.032'))
    args = study_args(tiny, out, '--scheduler', 'serial', '--resume')
    args[args.index('--parts') + 1] = str(other)
    assert design_study.main(args) == 2
    assert 'of another study' in capsys.readouterr().err
    assert out.read_text() == reference                         # untouched
    broken = tmp_path / 'broken.csv'
    lines = reference.splitlines(keepends=True)
    head = lines[0].rstrip('\n').split(',')
    row = lines[2].rstrip('\n').split(',')
    row[head.index('score')] = 'zero'                       # a score that is not a number
    broken.write_text(''.join(lines[:2]) + ','.join(row) + '\n' + ''.join(lines[3:]))
    assert broken.read_text() != reference
    assert design_study.main(study_args(tiny, broken, '--scheduler', 'serial', '--resume')) == 2
    assert 'not a results row' in capsys.readouterr().err
    # everything already there: nothing computed
    assert design_study.main(study_args(tiny, out, '--scheduler', 'serial', '--resume')) == 0
    assert 'computed 0, 5 taken from' in capsys.readouterr().out
    assert out.read_text() == reference


# -- bad inputs ----------------------------------------------------------------------------------------
@pytest.mark.parametrize('which,text,words', [
    ('spec', 'parameters:\n  zz: {min: 0, max: 1}\n', 'parameters.zz: unknown finger parameter'),
    ('spec', 'parameters:\n  c2: {min: 0.02, max: 0.01}\n', 'parameters.c2: min must be less than max'),
    ('parts', 'parts:\n  - {type: cone, size: [0.03]}\n', "parts[0].type: unknown workpiece type 'cone'"),
    ('parts', 'parts:\n  - {type: sphere, size: [-0.03]}\n', 'parts[0].size: sizes must be > 0'),
])
def test_bad_spec_or_parts_refused_before_any_work(tiny, tmp_path, which, text, words):
    bad = tmp_path / f'{which}.yaml'
    bad.write_text(text)
    out = tmp_path / 'never.csv'
    args = study_args(tiny, out, '--scheduler', 'local')          # would start a cluster if it got that far
    args[args.index(f'--{which}') + 1] = str(bad)
    r = run_cli(args, timeout=120)
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('design_study: error: ') and words in lines[0], r.stderr
    assert str(bad) in lines[0]
    assert not out.exists() and r.stdout == ''


# -- the shipped family: the optimiser against the Table, then hand_sim over ROS ------------------------
SHIPPED_SPEC = """base: {base}
parameters:
  c2: {{min: 0.010, max: 0.020}}
  a2: {{min: 0.030, max: 0.060}}
"""


@pytest.fixture(scope='module')
def optimised(tmp_path_factory):
    """differential_evolution on the shipped family over the two parameters of config/study.yaml that
    move the score most (c2, a2: rank correlations 0.52, 0.35 in a 24-design LHS of all four), two
    generations of 10 on a 2-worker LocalCluster (260 grasps: the slow test of this file)."""
    d = tmp_path_factory.mktemp('shipped')
    spec = d / 'spec.yaml'
    spec.write_text(SHIPPED_SPEC.format(base=ROOT / 'config' / 'hand.yaml'))
    out, best = d / 'study.csv', d / 'best.yaml'
    r = run_cli(['--spec', str(spec), '--parts', str(ROOT / 'config' / 'parts' / 'machined.yaml'), '--out', str(out),
                 '--method', 'optimize', '--budget', '20', '--seed', '1', '--workers', '2', '--quiet',
                 '--save-best', str(best), '--png', str(d / 'study.png')], timeout=1800)
    assert r.returncode == 0, r.stderr[-3000:]
    return d, r.stdout, rows(out), best


def test_optimiser_beats_the_table_on_the_shipped_family(optimised):
    d, stdout, table, best = optimised
    header, data = table[0], table[1:]
    # 20 evaluations; best1bin's trials repeat a design now and then (the same pair of members drawn):
    # scored once, one row
    assert 15 <= len(data) <= 20 and len({r[0] for r in data}) == len(data)
    assert f'designs: {len(data)} (0 invalid); computed {len(data)}, 0 taken' in stdout
    assert data[0][1:3] == ['0.016', '0.038']                       # the Table's c2, a2 first (x0)
    score = header.index('score')
    assert max(float(r[score]) for r in data) > float(data[0][score])
    assert '2 generations' in stdout
    from hand_grasp.model import load_params
    p = load_params(best)
    top = max(data, key=lambda r: float(r[score]))
    assert (p.c2, p.a2) == (float(top[1]), float(top[2])) and p.f10 == 2.0
    assert (d / 'study.png').read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'


def test_saved_design_grasps_a_part_of_the_family_in_hand_sim_over_ros(optimised):
    """hand_sim and stability_monitor with the saved parameter file, the part the design holds with the
    largest margin set through workpiece.*, the holding force ramped on actuator_force: when every
    finger has stopped, at least two hold the part and the monitor judges the grasp stable.

    hand_sim steps at 1 kHz from the commanded forces where grasp_part ramps and steps at 5 ms: this
    passes with today's simulator (every part the saved design holds in the study, checked by hand);
    if the re-tune of issue 11 or the fast path makes the two reach different rests, it fails here."""
    import numpy as np
    from std_msgs.msg import Float64MultiArray

    from hand_grasp.design.parts import load_parts
    from hand_grasp.design.score import StudyContext, evaluate_design
    from hand_grasp.model import load_params
    from hand_grasp.testing.ros import Collector, NodeProcess
    from sensor_msgs.msg import JointState

    from hand_grasp_msgs.msg import ContactForces, GraspStability

    _, _, _, best = optimised
    p = load_params(best)
    fam = load_parts(ROOT / 'config' / 'parts' / 'machined.yaml')
    res = evaluate_design({}, StudyContext(p, fam.parts, 2.0), keep_parts=True)
    held = [r for r in res.parts if r.grasped]
    assert held, 'the saved design grasps no part of the family in the study'
    target = max(held, key=lambda r: r.margin)
    wp = next(x.workpiece for x in fam.parts if x.name == target.part)
    domain = int(os.environ['ROS_DOMAIN_ID'])
    params = {'workpiece.type': wp.type, 'workpiece.size': list(wp.size), 'workpiece.pose': list(wp.pose)}
    with NodeProcess('hand_sim', domain_id=domain, params_file=str(best), params=params) as sim, \
            NodeProcess('stability_monitor', domain_id=domain, params_file=str(best)) as mon, \
            Collector({'contact_forces': ContactForces, 'grasp_stability': GraspStability, 'joint_states': JointState},
                      domain_id=domain) as c:
        pub = c.publisher(Float64MultiArray, 'actuator_force')
        assert c.wait_for_subscribers(pub, 2, timeout=30), sim.output() + mon.output()
        assert c.wait_for_publishers('grasp_stability', timeout=30), mon.output()
        for f in np.linspace(0.1, 2.0, 20):                       # the study's ramp, 0.2 s
            pub.publish(Float64MultiArray(data=[float(f)]))
            c.spin(0.01)

        def at_rest() -> bool:                   # the study's rest: every joint slower than 1e-3 rad/s
            m = c.messages['joint_states']
            if not m or list(m[-1].effort[4:15:5]) != [2.0] * 3:
                return False
            return all(abs(v) < 1e-3 for n, v in zip(m[-1].name, m[-1].velocity) if not n.endswith('actuator'))
        assert c.wait(at_rest, 90), sim.output()
        c.spin(1.0)
        # the monitor's verdict at rest (on a loaded machine it can come after the collector's 1 s)
        n_judged = c.count('grasp_stability')
        assert c.wait(lambda: c.count('grasp_stability') > n_judged, 30), mon.output()
        cf = c.messages['contact_forces'][-1]
        holding = sum(1 for i in (1, 2, 3) if any(x.in_contact for x in cf.contacts if x.finger == i))
        gs = c.messages['grasp_stability'][-1]
        assert holding >= 2, f'{target.part}: {holding} fingers hold it in hand_sim'
        assert gs.stable, f'{target.part}: ' + '; '.join(f.message for f in gs.fingers)
