"""Replay a bag into running nodes and collect what they answer: for regression tests of a robot cell.

    from hand_grasp.testing.replay import replay
    out = replay('test/data/golden_cylinder', nodes=[('stability_monitor', {'params_file': ...})],
                 inputs=['/actuator_force', '/contact_forces', '/joint_states'],
                 outputs={'/grasp_stability': GraspStability}, step_topic='/joint_states',
                 reply_topic='/grasp_stability')

Messages of ``inputs`` are published in the bag's order. With ``step_topic``/``reply_topic`` the
replay is lock-step: after each message of step_topic it waits for the node's reply before going on,
and after any other input it leaves ``settle`` seconds, so that the node sees the inputs in the
recorded order whatever the machine's load; two replays then give identical outputs.
"""
from __future__ import annotations

import time
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path

from hand_grasp.bag import open_bag
from hand_grasp.bag.msgtypes import message_class

from .ros import Collector, NodeProcess, isolated_domain_id


@dataclass
class ReplayResult:
    messages: dict[str, list[bytes]]          # output topic -> CDR messages, in arrival order
    sent: int                                 # input messages published
    timeouts: int                             # step messages without a reply within the timeout


def replay(bag_dir: str | Path, *, nodes: list[tuple[str, dict]], inputs: list[str], outputs: dict,
           step_topic: str | None = None, reply_topic: str | None = None, domain_id: int | None = None,
           settle: float = 0.02, reply_timeout: float = 5.0, startup_timeout: float = 120.0) -> ReplayResult:
    """Start ``nodes`` (executable, NodeProcess keyword arguments), replay, stop them, return outputs.

    Times in s. ``startup_timeout`` bounds the wait for the nodes' subscriptions and publications (a
    node compiles its kernels before it subscribes: about 20 s on a cold numba cache).
    """
    bag = open_bag(bag_dir)
    msgs = bag.messages(inputs)
    domain = domain_id if domain_id is not None else isolated_domain_id(int(time.time()) % 97 + 3)
    with ExitStack() as stack:             # nodes started so far are stopped whatever fails
        procs = [stack.enter_context(NodeProcess(name, domain_id=domain, **kw)) for name, kw in nodes]
        with Collector(outputs, domain_id=domain, raw=True, name='hand_grasp_replay') as c:
            pubs = {t: c.publisher(message_class(bag.topics[t][0]), t) for t in inputs if t in bag.topics}
            for t, pub in pubs.items():
                if not c.wait_for_subscribers(pub, 1, startup_timeout):
                    raise RuntimeError(f'no subscriber for {t}: ' + ' | '.join(p.output()[-500:] for p in procs))
            for t in outputs:
                if not c.wait_for_publishers(t, 1, startup_timeout):
                    raise RuntimeError(f'no publisher of {t}: ' + ' | '.join(p.output()[-500:] for p in procs))
            c.spin(0.5)
            for v in c.messages.values():
                v.clear()
            timeouts = 0
            for m in msgs:
                if step_topic and m.topic == step_topic and reply_topic:
                    n = c.count(reply_topic)
                    pubs[m.topic].publish(m.data)
                    if not c.wait(lambda: c.count(reply_topic) > n, reply_timeout):
                        timeouts += 1
                else:
                    pubs[m.topic].publish(m.data)
                    c.spin(settle)
            c.spin(0.3)
            out = {t: list(v) for t, v in c.messages.items()}
    return ReplayResult(out, len(msgs), timeouts)
