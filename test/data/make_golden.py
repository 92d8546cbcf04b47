"""Make the golden bags of test/data/ (run: ./run.sh exec python test/data/make_golden.py).

For each scenario: (1) hand_sim closes on a workpiece with the scenario's parameters while
bag_recorder records its inputs and outputs (actuator_force, joint_states, contact_forces);
(2) those inputs are replayed lock-step (hand_grasp.testing.replay) into a fresh stability_monitor
and its grasp_stability and /diagnostics are added; (3) the golden bag test/data/<name>/ holds both
(MCAP, zstd), and test/data/<name>.yaml the parameters. test_bag_replay.py replays the inputs again
and expects the recorded outputs exactly.
"""
from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from hand_grasp.bag.format import BagWriter, open_bag  # noqa: E402
from hand_grasp.testing.replay import replay  # noqa: E402
from hand_grasp.testing.ros import Collector, NodeProcess, executable, isolated_domain_id, ros_env  # noqa: E402

SCENARIOS = {
    'golden_cylinder_stable': {'params_file': 'config/hand_stable.yaml', 'workpiece': 'cylinder', 'f10': 4.0},
    'golden_sphere_table': {'params_file': 'config/hand.yaml', 'workpiece': 'sphere', 'f10': 4.0},
}
INPUTS = ['/actuator_force', '/contact_forces', '/joint_states']
OUTPUTS = ['/grasp_stability', '/diagnostics']
SECONDS = 1.5                  # s of the command: the closing is over within 0.6 s


def record_inputs(name: str, sc: dict, out: Path) -> None:
    from std_msgs.msg import Float64MultiArray
    domain = isolated_domain_id(hash(name) % 50 + 20)
    with NodeProcess('hand_sim', domain_id=domain, params_file=str(ROOT / sc['params_file']),
                     params={'workpiece.type': sc['workpiece'], 'publish_rate': 40.0, 'sim_rate': 250.0}):
        rec = subprocess.Popen([executable('bag_recorder'), '-o', str(out), '--topics', *INPUTS,
                                '--compression', 'zstd'], env=ros_env(domain))
        with Collector({}, domain_id=domain) as c:
            pub = c.publisher(Float64MultiArray, 'actuator_force')
            c.wait_for_subscribers(pub, 2)      # hand_sim and the recorder
            # the recorder subscribes to each topic once it sees it: wait for all three, or the bag
            # may start after the closing
            if not c.wait_for_node_subscriptions('bag_recorder', INPUTS, timeout=30):
                raise RuntimeError(f'bag_recorder did not subscribe to {INPUTS}')
            c.spin(0.3)
            end = time.monotonic() + SECONDS
            while time.monotonic() < end:
                pub.publish(Float64MultiArray(data=[sc['f10']]))
                c.spin(0.25)
        rec.send_signal(signal.SIGINT)
        rec.wait(20)


def main() -> None:
    for name, sc in SCENARIOS.items():
        tmp = Path(tempfile.mkdtemp())
        raw = tmp / 'raw'
        record_inputs(name, sc, raw)
        res = replay(raw, nodes=[('stability_monitor', {'params_file': str(ROOT / sc['params_file'])})],
                     inputs=INPUTS, outputs=output_types(), step_topic='/joint_states',
                     reply_topic='/grasp_stability')
        assert res.timeouts == 0, res
        dst = ROOT / 'test' / 'data' / name
        shutil.rmtree(dst, ignore_errors=True)
        bag = open_bag(raw)
        w = BagWriter(dst, compression='zstd')
        for t in INPUTS:
            w.add_topic(t, bag.topics[t][0], bag.topics[t][1])
        w.add_topic('/grasp_stability', 'hand_grasp_msgs/msg/GraspStability')
        w.add_topic('/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray')
        msgs = bag.messages(INPUTS)
        steps = [m.log_time for m in msgs if m.topic == '/joint_states']
        for m in msgs:
            w.write(m.topic, m.data, m.log_time)
        for i, data in enumerate(res.messages['/grasp_stability']):   # one reply per joint state, in order
            w.write('/grasp_stability', data, steps[min(i, len(steps) - 1)] + 1)
        for i, data in enumerate(res.messages['/diagnostics']):
            w.write('/diagnostics', data, steps[-1] + 2 + i)
        w.close()
        (dst.parent / f'{name}.yaml').write_text(yaml.safe_dump({**sc, 'inputs': INPUTS}))
        size = sum(f.stat().st_size for f in dst.iterdir())
        print(f'{dst}: {len(msgs)} inputs, {len(res.messages["/grasp_stability"])} grasp_stability, '
              f'{len(res.messages["/diagnostics"])} diagnostics, {size / 1024:.0f} kB')
        shutil.rmtree(tmp)


def output_types() -> dict:
    from diagnostic_msgs.msg import DiagnosticArray
    from hand_grasp_msgs.msg import GraspStability
    return {'/grasp_stability': GraspStability, '/diagnostics': DiagnosticArray}


if __name__ == '__main__':
    os.chdir(ROOT)
    main()
