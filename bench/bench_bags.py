"""Benchmarks of bag_recorder and bag_player (figures printed; nothing asserted).

Recorder: a publisher process sends joint_states (and contact_forces at half the rate) at
increasing rates for --seconds each; prints messages/s and MB/s written, the loss counted by the
recorder, its CPU share, peak memory (VmHWM), and the longest time between two joint_states
receptions (log time is stamped by DDS at reception: a loss with a long gap points at the transport
or the scheduler, not at the recorder's loop). Target (issue 6): >= 10,000 joint_states/s for 60 s
with none lost (--rates 10000 --seconds 60). Player: timing error of the publications against the
recorded timestamps (median, p99), from the player's own report, for the bag of each rate.
--loop chooses the recorder's loop (bag_recorder's HAND_GRASP_RECORDER_LOOP).
"""
from __future__ import annotations

import argparse
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml
from procstat import cpu_seconds, vm_hwm_kib

HERE = Path(__file__).resolve().parent


def largest_reception_gap(bag: Path, topic: str = '/joint_states') -> tuple[float, float]:
    """(ms, s into the bag) of the longest time between two receptions of ``topic``: the recorder
    stamps log time at reception (by DDS), so a long gap with a loss is a transport stall."""
    import numpy as np
    from mcap.reader import make_reader
    t = []
    for f in sorted(bag.glob('*.mcap')):
        with open(f, 'rb') as fh:
            t += [m.log_time for _, _, m in make_reader(fh).iter_messages(topics=[topic])]
    if len(t) < 2:
        return 0.0, 0.0
    t = np.sort(np.array(t, dtype=np.int64))
    d = np.diff(t)
    return d.max() * 1e-6, (t[d.argmax()] - t[0]) * 1e-9


def until_ready(rec: subprocess.Popen) -> str:
    """The recorder's output up to its ready line (bag_recorder.READY); exits if it ends before."""
    from hand_grasp.nodes.bag_recorder import READY
    text = ''
    for ln in rec.stdout:
        text += ln
        if ln.startswith(READY):
            return text
    sys.exit(f'bag_recorder exited with {rec.wait()}:\n{text[-2000:]}')


def main() -> None:
    from hand_grasp.rosproc import executable, isolated_domain_id, ros_env, stop_process
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--rates', type=float, nargs='+', default=[1000, 5000, 10000, 20000])
    ap.add_argument('--seconds', type=float, default=10.0)
    ap.add_argument('--no-player', action='store_true', help='only the recorder')
    ap.add_argument('--loop', choices=('events', 'waitset', 'executor'), default=None,
                    help="the recorder's loop (HAND_GRASP_RECORDER_LOOP; default: the recorder's default)")
    a = ap.parse_args()
    tmp = Path(tempfile.mkdtemp())
    bags = []
    for k, rate in enumerate(a.rates):
        env = ros_env(isolated_domain_id(40 + k))
        if a.loop:
            env['HAND_GRASP_RECORDER_LOOP'] = a.loop
        out = tmp / f'r{k}'
        rec = subprocess.Popen([executable('bag_recorder'), '-o', str(out), '--topics', 'joint_states',
                                'contact_forces'], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        early = until_ready(rec)            # its start-up's CPU is not the recording's
        c_ready = cpu_seconds(rec.pid)
        pub = subprocess.Popen([sys.executable, str(HERE.parent / 'test' / 'ros_load_publisher.py'), str(rate),
                                str(a.seconds)], env=env, stdout=subprocess.PIPE, text=True)
        c0 = None
        line = ''
        while pub.poll() is None or not line:
            if rec.poll() is not None:
                stop_process(pub)
                sys.exit(f'bag_recorder exited with {rec.returncode}:\n{rec.stdout.read()[-2000:]}')
            if c0 is None:
                time.sleep(0.5)
                c0, t0 = cpu_seconds(rec.pid), time.monotonic()
            line = pub.stdout.readline()
            if line:
                break
        sent = line.split()
        cpu = (cpu_seconds(rec.pid) - c0) / (time.monotonic() - t0)
        cpu_s = cpu_seconds(rec.pid) - c_ready           # from its ready line to the last message acknowledged
        time.sleep(0.5)
        hwm = vm_hwm_kib(rec.pid)
        rec.send_signal(signal.SIGINT)
        text = early + rec.communicate(timeout=60)[0]
        stop_process(pub)
        meta = yaml.safe_load((out / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
        size = sum(p.stat().st_size for p in out.glob('*.mcap'))
        secs = float(sent[4]) - float(sent[3])
        lost = [ln for ln in text.splitlines() if 'lost' in ln and ': received' in ln]
        gap_ms, gap_at = largest_reception_gap(out)
        print(f'rate {rate:6.0f} joint_states/s: sent {sent[1]} + {sent[2]} in {secs:.1f} s, written '
              f'{meta["message_count"]} ({meta["message_count"] / secs:,.0f} msg/s, {size / secs / 1e6:.2f} MB/s); '
              f'{"; ".join(x.split(": ", 1)[1].split(", ")[-1] + " (" + x.split(":")[0] + ")" for x in lost)}; '
              f'recorder CPU {100 * cpu:.0f} % ({1e6 * cpu_s / max(1, meta["message_count"]):.0f} us a message after its '
              f'ready line), '
              f'peak memory {hwm / 1024:.0f} MiB; '
              f'longest time between two joint_states receptions {gap_ms:.1f} ms (at {gap_at:.1f} s)')
        bags.append((rate, out))
    for k, (rate, bag) in enumerate([] if a.no_player else bags):
        env = ros_env(isolated_domain_id(60 + k))
        r = subprocess.run([executable('bag_player'), str(bag), '--delay', '0.5'], env=env, capture_output=True,
                           text=True, timeout=600)
        print(f'player, bag of rate {rate:6.0f}:',
              r.stdout.strip().splitlines()[-1] if r.stdout.strip() else r.stderr.strip()[-300:])

if __name__ == '__main__':
    main()
