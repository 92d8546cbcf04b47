"""nodes.markers.marker_array_cdr: the MarkerArray bytes stability_monitor publishes are what rclpy's
serialization of the message (nodes.markers.marker_array) would be: the same length and, read back,
the same message (rmw leaves the padding bytes unset, so the bytes are compared through
deserialize_message); and stability_markers' cached geometry gives what a fresh one gives."""
from __future__ import annotations

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from rclpy.serialization import deserialize_message, serialize_message
from visualization_msgs.msg import MarkerArray

from hand_grasp.hand import HandLayout
from hand_grasp.monitor.core import Monitor, MonitorConfig
from hand_grasp.nodes.markers import marker_array, marker_array_cdr, marker_bytes_ok
from hand_grasp.viz import stability_markers as sm
from hand_grasp.viz.markers import MarkerSpec

import test_monitor_fast as fast

KINDS = ('arrow', 'cube', 'sphere', 'cylinder', 'text', 'delete', 'deleteall')


def _random_specs(rng) -> list[MarkerSpec]:
    """0..5 markers of every kind, with names and texts of every length modulo 4 (and non-ASCII)."""
    def vec(k: int) -> tuple[float, ...]:
        return tuple(float(x) for x in rng.normal(0, 1, k))
    out = []
    for _ in range(rng.integers(0, 6)):
        kind = KINDS[rng.integers(len(KINDS))]
        points = tuple(vec(3) for _ in range(rng.integers(0, 3))) if kind == 'arrow' else ()
        out.append(MarkerSpec('n' * int(rng.integers(0, 9)) + 'é' * int(rng.integers(0, 2)), int(rng.integers(-5, 100)),
                              kind, vec(3), vec(4), vec(3), tuple(float(x) for x in rng.random(4)), points,
                              'x' * int(rng.integers(0, 9)) + ('µ' if rng.random() < 0.2 else '')))
    return out


def _same(specs: list[MarkerSpec], frame: str, sec: int, nanosec: int) -> None:
    want = serialize_message(marker_array(specs, frame, Time(sec=sec, nanosec=nanosec)))
    data = marker_array_cdr(specs, frame, sec, nanosec)
    assert len(data) == len(want)
    assert deserialize_message(data, MarkerArray) == deserialize_message(want, MarkerArray)


def test_marker_bytes_are_rclpys_serialization_of_the_message():
    rng = np.random.default_rng(11)
    for _ in range(400):
        _same(_random_specs(rng), 'h' * int(rng.integers(0, 7)), int(rng.integers(-2**31, 2**31)),
              int(rng.integers(0, 2**32)))


def test_the_monitors_markers_as_bytes():
    """stability_markers of random monitor results (every status, nominal and measured points, a
    joint prefix) written as bytes read back as the node's message of them."""
    rng = np.random.default_rng(12)
    mon = Monitor(fast.P, MonitorConfig())
    for i in range(300):
        q = fast._random_q(rng, 1)[0]
        contacts = rng.random((3, 4)) < 0.7 if i % 3 else None
        positions = fast._positions(mon, q, rng) if i % 3 == 2 else None
        res = mon.evaluate(fast._joint_state(rng, q), contacts, positions)
        specs = sm.stability_markers(fast.P, HandLayout(), res.fingers, positions, prefix='left_' if i % 2 else '')
        _same(specs, 'left_hand', 1000 + i, 5 * i)


@pytest.mark.parametrize('field', ['ns', 'id', 'kind', 'position', 'orientation', 'scale', 'color', 'points', 'text'])
def test_a_changed_field_changes_the_message(field):
    """The round trip is not vacuous: the bytes carry each field of a marker."""
    s = MarkerSpec('forces', 3, 'arrow', (0.1, 0.2, 0.3), (0.0, 0.0, 0.6, 0.8), (0.1, 0.2, 0.3), (0.1, 0.2, 0.3, 1.0),
                   ((1.0, 2.0, 3.0), (4.0, 5.0, 6.0)), 'text')
    changed = {'ns': 'forcesx', 'id': 4, 'kind': 'cube', 'position': (0.1, 0.2, 0.4), 'orientation': (0.0, 0.0, 0.8, 0.6),
               'scale': (0.1, 0.2, 0.4), 'color': (0.1, 0.2, 0.4, 1.0), 'points': ((1.0, 2.0, 3.0),),
               'text': 'texts'}[field]
    t = MarkerSpec(**{**vars(s), field: changed})
    before = deserialize_message(marker_array_cdr([s], 'hand', 1, 2), MarkerArray)
    after = deserialize_message(marker_array_cdr([t], 'hand', 1, 2), MarkerArray)
    assert after != before
    assert after == deserialize_message(serialize_message(marker_array([t], 'hand', Time(sec=1, nanosec=2))), MarkerArray)


def test_this_middleware_takes_the_marker_bytes():
    """The node publishes marker bytes only after this check; with the wheels' rmw it passes."""
    assert marker_bytes_ok()


def test_stability_markers_from_the_cache_are_a_fresh_computation():
    """The same q again (a cache hit, with other forces and points) gives what an empty cache gives."""
    rng = np.random.default_rng(13)
    mon = Monitor(fast.P, MonitorConfig())
    q = fast._random_q(rng, 1)[0]
    for i in range(20):
        positions = fast._positions(mon, q, rng) if i % 2 else None
        res = mon.evaluate(fast._joint_state(rng, q), rng.random((3, 4)) < 0.7, positions)
        cached = sm.stability_markers(fast.P, HandLayout(), res.fingers, positions, force_scale=0.2)
        sm._CONTACTS.clear()
        assert repr(sm.stability_markers(fast.P, HandLayout(), res.fingers, positions, force_scale=0.2)) == repr(cached)
