"""The suite's own machinery: ROS domain ids (a set ROS_DOMAIN_ID respected, ids in range, reserved
across processes) and the removal of only the shared memory this session's processes left."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hand_grasp.testing.ros import (DOMAIN_ID_MAX, SUITE_DOMAINS_VAR, release_domain_ids, reserve_domain_ids,
                                    suite_domain, suite_domain_ids)
from hand_grasp.testing.shm import ShmTracker, is_descendant, lock_holders

HERE = Path(__file__).resolve().parent


def test_a_set_ros_domain_id_is_the_first_of_the_suites_ids():
    assert suite_domain_ids({'ROS_DOMAIN_ID': '7'}) == ([7, 8, 9, 10], True)
    assert suite_domain_ids({'ROS_DOMAIN_ID': '98'})[0] == [98, 99, 100, 101]
    with pytest.raises(ValueError, match='at most 98'):
        suite_domain_ids({'ROS_DOMAIN_ID': '99'})
    with pytest.raises(ValueError, match='not an integer'):
        suite_domain_ids({'ROS_DOMAIN_ID': 'seven'})
    # an outer session's ids, named outright, win
    assert suite_domain_ids({SUITE_DOMAINS_VAR: '3,50,7,9', 'ROS_DOMAIN_ID': '3'}) == ([3, 50, 7, 9], True)
    with pytest.raises(ValueError):
        suite_domain_ids({SUITE_DOMAINS_VAR: '3,3,7,9'})
    release_domain_ids([7, 8, 9, 10, 98, 99, 100, 101])


def test_this_session_runs_on_its_ids_and_every_one_is_in_range():
    ids = [int(x) for x in os.environ[SUITE_DOMAINS_VAR].split(',')]
    assert len(set(ids)) == 4 and all(0 <= d <= DOMAIN_ID_MAX for d in ids)
    assert int(os.environ['ROS_DOMAIN_ID']) == ids[0] == suite_domain(0)
    assert {suite_domain(k) for k in range(100)} == set(ids)


def test_parallel_workers_take_disjoint_blocks_of_the_given_ids():
    assert suite_domain_ids({'ROS_DOMAIN_ID': '10'}, slot=0, slots=2) == ([10, 11, 12, 13], True)
    assert suite_domain_ids({'ROS_DOMAIN_ID': '10'}, slot=1, slots=2) == ([14, 15, 16, 17], True)
    assert suite_domain_ids({'ROS_DOMAIN_ID': '94'}, slot=1, slots=2)[0] == [98, 99, 100, 101]
    with pytest.raises(ValueError, match='at most 94'):
        suite_domain_ids({'ROS_DOMAIN_ID': '95'}, slot=0, slots=2)
    listed = {SUITE_DOMAINS_VAR: '3,50,7,9,20,21,22,23'}
    assert suite_domain_ids(listed, slot=1, slots=2) == ([20, 21, 22, 23], True)
    with pytest.raises(ValueError, match='8 different ids'):
        suite_domain_ids({SUITE_DOMAINS_VAR: '3,50,7,9'}, slot=1, slots=2)
    with pytest.raises(ValueError, match='slot 2'):
        suite_domain_ids({'ROS_DOMAIN_ID': '10'}, slot=2, slots=2)
    release_domain_ids(range(10, 18))
    release_domain_ids(range(94, 102))


@pytest.mark.skipif(not os.environ.get('HAND_GRASP_DOMAIN_PROBE'), reason='run by the next tests, in their own session')
def test_domain_probe():
    worker = os.environ.get('PYTEST_XDIST_WORKER', '')
    Path(os.environ['HAND_GRASP_DOMAIN_PROBE'] + worker).write_text(
        f"{os.environ['ROS_DOMAIN_ID']} {' '.join(str(suite_domain(k)) for k in range(4))}")


def test_a_session_started_with_ros_domain_id_uses_it(tmp_path):
    """A whole pytest session (this conftest) started with ROS_DOMAIN_ID=61 runs on 61..64."""
    probe = tmp_path / 'probe'
    env = {k: v for k, v in os.environ.items() if k != SUITE_DOMAINS_VAR and not k.startswith('PYTEST_XDIST')}
    env.update(ROS_DOMAIN_ID='61', HAND_GRASP_DOMAIN_PROBE=str(probe))
    r = subprocess.run([sys.executable, '-m', 'pytest', '-q', '-p', 'no:cacheprovider',
                        f'{Path(__file__).name}::test_domain_probe'], cwd=HERE, env=env, capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert probe.read_text() == '61 61 62 63 64'


def test_a_session_on_two_workers_gives_each_its_own_block(tmp_path):
    """The same session on two xdist workers (each runs the probe: --dist each): worker k on 61+4k.."""
    probe = tmp_path / 'probe-'
    env = {k: v for k, v in os.environ.items() if k != SUITE_DOMAINS_VAR and not k.startswith('PYTEST_XDIST')}
    env.update(ROS_DOMAIN_ID='61', HAND_GRASP_DOMAIN_PROBE=str(probe))
    r = subprocess.run([sys.executable, '-m', 'pytest', '-q', '-p', 'no:cacheprovider', '-n', '2', '--dist', 'each',
                        f'{Path(__file__).name}::test_domain_probe'], cwd=HERE, env=env, capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert sorted(p.name for p in tmp_path.iterdir()) == ['probe-gw0', 'probe-gw1']
    assert (tmp_path / 'probe-gw0').read_text() == '61 61 62 63 64'
    assert (tmp_path / 'probe-gw1').read_text() == '65 65 66 67 68'


def test_reserved_ids_are_not_given_to_another_process():
    code = ('import sys, time; from hand_grasp.testing.ros import reserve_domain_ids; '
            'print(*reserve_domain_ids(3, first=40), flush=True); time.sleep(60)')
    p = subprocess.Popen([sys.executable, '-c', code], stdout=subprocess.PIPE, text=True)
    try:
        theirs = [int(x) for x in p.stdout.readline().split()]
        assert len(theirs) == 3 and all(1 <= d <= DOMAIN_ID_MAX for d in theirs)
        ours = reserve_domain_ids(3, first=min(theirs))
        assert not set(ours) & set(theirs) and all(1 <= d <= DOMAIN_ID_MAX for d in ours)
        release_domain_ids(ours)
    finally:
        p.kill()
        p.wait()


# --- shared memory -------------------------------------------------------------------------------
HOLD = ('import fcntl, sys, time\n'
        'fds = [open(f, "ab") for f in sys.argv[1:]]\n'
        'for fd in fds: fcntl.flock(fd, fcntl.LOCK_EX)\n'
        'print("held", flush=True)\n'
        'time.sleep(600)\n')
# a process that is not ours: the child forks, the grandchild (re-parented when the child exits)
# holds the locks and prints its pid
HOLD_ORPHAN = ('import fcntl, os, sys, time\n'
               'parent = os.getpid()\n'
               'if os.fork():\n'
               '    os._exit(0)\n'
               'while os.getppid() == parent:\n'      # an orphan only once its parent has exited
               '    time.sleep(0.005)\n'
               'fds = [open(f, "ab") for f in sys.argv[1:]]\n'
               'for fd in fds: fcntl.flock(fd, fcntl.LOCK_EX)\n'
               'print(os.getpid(), flush=True)\n'
               'time.sleep(600)\n')


@pytest.fixture
def shm_dir():
    """A directory in /dev/shm (tmpfs, where Fast DDS puts its files), removed afterwards."""
    import shutil
    import tempfile
    d = Path(tempfile.mkdtemp(prefix='hand_grasp_test_', dir='/dev/shm' if os.path.isdir('/dev/shm') else None))
    yield d
    shutil.rmtree(d, ignore_errors=True)


def _make(root: Path, name: str) -> list[Path]:
    """A Fast DDS segment or port with its lock file (and mutex), as Fast DDS names them."""
    files = [root / name, root / f'{name}_el'] + ([root / f'sem.{name}_mutex'] if 'port' in name else [])
    for f in files:
        f.write_bytes(b'')
    return files


def _wait_free(lock: Path, timeout: float = 30.0) -> None:
    import fcntl
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        with open(lock, 'ab') as fd:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                return
            except OSError:
                time.sleep(0.05)
    raise AssertionError(f'{lock} still held')


def test_only_the_shared_memory_our_killed_processes_left_is_removed(shm_dir):
    root = shm_dir
    before = _make(root, 'fastrtps_00000000000000b0')          # there before the session: left alone
    tracker = ShmTracker(root=root)
    killed = _make(root, 'fastrtps_00000000000000a1') + _make(root, 'fastrtps_port7411')
    alive = _make(root, 'fastrtps_00000000000000a2')            # ours, still running at the end
    foreign = _make(root, 'fastrtps_00000000000000c3')          # another session's, killed too
    never = _make(root, 'fastrtps_00000000000000d4')            # free, never seen held
    ours = subprocess.Popen([sys.executable, '-c', HOLD, str(root / 'fastrtps_00000000000000a1_el'),
                             str(root / 'fastrtps_port7411_el')], stdout=subprocess.PIPE, text=True)
    ours_alive = subprocess.Popen([sys.executable, '-c', HOLD, str(root / 'fastrtps_00000000000000a2_el')],
                                  stdout=subprocess.PIPE, text=True)
    orphan = subprocess.Popen([sys.executable, '-c', HOLD_ORPHAN, str(root / 'fastrtps_00000000000000c3_el')],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert ours.stdout.readline().strip() == 'held' and ours_alive.stdout.readline().strip() == 'held'
        orphan_pid = int(orphan.stdout.readline())
        assert not is_descendant(orphan_pid, os.getpid()) and is_descendant(ours.pid, os.getpid())
        tracker.scan()
        assert set(tracker.owned) == {'fastrtps_00000000000000a1_el', 'fastrtps_port7411_el',
                                      'fastrtps_00000000000000a2_el'}
        ours.send_signal(signal.SIGKILL)
        ours.wait()
        os.kill(orphan_pid, signal.SIGKILL)
        _wait_free(root / 'fastrtps_00000000000000c3_el')
        assert tracker.remove_left_behind() == 2                  # the segment and the port of the killed one
        left = {p.name for p in root.iterdir()}
        assert not {p.name for p in killed} & left
        assert {p.name for p in before + alive + foreign + never} <= left
    finally:
        for p in (ours, ours_alive, orphan):
            p.kill()
            p.wait()
        try:
            os.kill(orphan_pid, signal.SIGKILL)
        except (OSError, NameError):
            pass


def test_a_name_created_again_by_someone_else_is_left_alone(shm_dir):
    root = shm_dir
    _make(root, 'fastrtps_00000000000000e5')
    tracker = ShmTracker(root=root)
    p = subprocess.Popen([sys.executable, '-c', HOLD, str(root / 'fastrtps_00000000000000e5_el')],
                         stdout=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == 'held'
        tracker.scan()
        assert 'fastrtps_00000000000000e5_el' in tracker.owned
    finally:
        p.kill()
        p.wait()
    for name in ('fastrtps_00000000000000e5', 'fastrtps_00000000000000e5_el'):     # a new file, same name
        (root / name).unlink()
    _make(root, 'fastrtps_00000000000000e5')
    assert tracker.remove_left_behind() == 0 and (root / 'fastrtps_00000000000000e5').exists()


def test_proc_locks_lines_are_read():
    text = ('1: FLOCK  ADVISORY  WRITE 26644 00:1c:10180 0 EOF\n'
            '2: POSIX  ADVISORY  WRITE 300 08:01:5 0 EOF\n'
            '3: FLOCK  ADVISORY  WRITE 27000 00:1c:10181 0 EOF\n'
            '3: -> FLOCK  ADVISORY  WRITE 27001 00:1c:10181 0 EOF\n')
    assert lock_holders(text) == {(0, 0x1c, 10180): 26644, (0, 0x1c, 10181): 27000}


def test_collector_call_keeps_its_client_and_resends_only_what_is_idempotent():
    """A reply lost on the way (Collector.client): a GetState is sent again after ``resend`` s and
    answered; a ChangeState is not sent twice (a second configure would be a transition of its own)."""
    from lifecycle_msgs.msg import State
    from lifecycle_msgs.srv import ChangeState, GetState
    from rclpy.task import Future

    from hand_grasp.testing.ros import Collector

    with Collector({}, domain_id=suite_domain(3)) as c:
        answered = []

        def get_state(request, response):
            answered.append(type(request).__name__)
            response.current_state = State(id=State.PRIMARY_STATE_ACTIVE, label='active')
            return response

        c.node.create_service(GetState, '/lost/get_state', get_state)
        c.node.create_service(ChangeState, '/lost/change_state', lambda req, res: (answered.append('change'), res)[1])
        for srv_type, name in ((GetState, '/lost/get_state'), (ChangeState, '/lost/change_state')):
            cli = c.client(srv_type, name)
            assert c.client(srv_type, name) is cli                 # kept
            sent = []
            real = cli.call_async

            def first_lost(request, real=real, sent=sent):
                sent.append(request)
                return Future() if len(sent) == 1 else real(request)   # the first reply never comes
            cli.call_async = first_lost
        assert c.call(GetState, '/lost/get_state', GetState.Request(), timeout=20, resend=0.5).current_state.id == \
            State.PRIMARY_STATE_ACTIVE
        assert answered == ['GetState_Request']
        with pytest.raises(TimeoutError, match='did not answer within 1.5 s'):
            c.call(ChangeState, '/lost/change_state', ChangeState.Request(), timeout=1.5)
        assert answered == ['GetState_Request']      # sent once, its reply lost: not sent again


def test_a_childs_log_read_while_it_writes_keeps_every_line():
    """rosproc.output_log: lines a child writes while this process keeps rewinding to read them all
    stay whole and in order (with TemporaryFile(mode='a+') alone, O_APPEND unset, a line written after a
    rewind landed at offset 0, over the first)."""
    from hand_grasp.testing.ros import output_log
    log = output_log()
    child = subprocess.Popen([sys.executable, '-u', '-c', 'import sys\nfor i in range(3000): print(f"line {i:05d}")'],
                             stdout=log, stderr=subprocess.STDOUT)
    reads = 0
    while child.poll() is None:
        log.flush()
        log.seek(0)
        log.read()
        reads += 1
    log.seek(0)
    lines = log.read().splitlines()
    assert reads > 10 and lines == [f'line {i:05d}' for i in range(3000)], (reads, lines[:3], len(lines))
