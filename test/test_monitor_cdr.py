"""monitor.cdr's JointState reader and GraspStability writer against rclpy's (de)serialization.

The node reads joint_states from their bytes and publishes grasp_stability as bytes (issue 22): what
it reads must be what rclpy would have deserialized, and what it writes must deserialize to the
message the node built before (grasp_stability_msg), field for field.
"""
from __future__ import annotations

import struct

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Header

from hand_grasp.grasp.wrench import GraspQuality
from hand_grasp.monitor.cdr import JointStateReader, grasp_stability_cdr
from hand_grasp.monitor.core import FingerResult, GraspResult
from hand_grasp.nodes.stability_monitor import grasp_stability_msg, joint_state_arrays, serialized_output_ok
from hand_grasp_msgs.msg import GraspStability


def _joint_state(rng, names: list[str] | None = None) -> JointState:
    """Random JointState: names, frame_id and arrays of every length (every alignment), velocity and
    effort empty or full."""
    if names is None:
        names = [('p' * int(rng.integers(0, 7))) + f'finger_{j}_theta{int(rng.integers(0, 9))}'
                 for j in range(int(rng.integers(0, 16)))]
    n = len(names)
    js = JointState(name=names, position=rng.normal(size=n).tolist(),
                    velocity=rng.normal(size=int(rng.choice([0, n]))).tolist(),
                    effort=rng.normal(size=int(rng.choice([0, n]))).tolist())
    js.header.frame_id = 'f' * int(rng.integers(0, 6))
    js.header.stamp.sec, js.header.stamp.nanosec = int(rng.integers(-2**31, 2**31)), int(rng.integers(0, 10**9))
    return js


def _assert_read_as_deserialized(got, js: JointState) -> None:
    want = joint_state_arrays(js)
    assert (got.sec, got.nanosec, got.frame_id, got.names) == (want.sec, want.nanosec, want.frame_id, want.names)
    for a, b in ((got.position, want.position), (got.velocity, want.velocity), (got.effort, want.effort)):
        assert a.dtype == np.float64 and a.tobytes() == b.tobytes()


def test_joint_states_read_as_rclpy_deserializes_them():
    rng = np.random.default_rng(5)
    reader = JointStateReader()
    for _ in range(400):
        js = _joint_state(rng)
        data = serialize_message(js)
        got = reader.read(data)
        assert got is not None
        _assert_read_as_deserialized(got, js)
        _assert_read_as_deserialized(reader.read(data), js)          # the cached names, again


def test_the_name_cache_follows_a_changed_list():
    """The same count and lengths with one letter changed, one name longer, one name fewer: each read
    anew, never the cached list."""
    base = ['finger_1_theta1', 'finger_1_theta2', 'finger_2_theta6']
    reader = JointStateReader()
    rng = np.random.default_rng(2)
    for names in (base, base[:2] + ['finger_2_theta7'], base[:2] + ['finger_2_theta67'], base[:2], base, []):
        js = _joint_state(rng, names)
        _assert_read_as_deserialized(reader.read(serialize_message(js)), js)


def test_other_encodings_and_short_buffers_are_left_to_rclpy():
    reader = JointStateReader()
    js = _joint_state(np.random.default_rng(1), ['finger_1_theta1', 'finger_1_theta2'])
    js.header.frame_id = ''
    data = serialize_message(js)
    assert reader.read(data) is not None
    assert reader.read(b'\x01\x00' + data[2:]) is None              # big endian
    assert reader.read(data[:-9]) is None                           # cut inside the effort
    assert reader.read(b'') is None
    huge = bytearray(data)
    struct.pack_into('<I', huge, 4 + 8 + 4 + 4, 10**6)               # frame_id '' then a name count of a million
    assert reader.read(bytes(huge)) is None


def _results(rng) -> tuple[GraspResult, GraspQuality | None]:
    fingers = [FingerResult(k, rng.normal(size=4), rng.random(4) < 0.5, bool(rng.random() < 0.5), float(rng.normal()),
                            int(rng.integers(0, 7)), 0, 'finger: ' + 'm' * int(rng.integers(0, 9)) + 'é' * int(rng.integers(0, 2)),
                            None, 1.0) for k in range(1, int(rng.integers(1, 5)))]
    res = GraspResult(fingers, bool(rng.random() < 0.5), str(rng.choice(['neutral', 'cylindrical', 'unknown'])), 0, '',
                      False)
    quality = None if rng.random() < 0.3 else GraspQuality(
        rng.normal(size=3), rng.normal(size=3), bool(rng.random() < 0.5), bool(rng.random() < 0.5),
        float(rng.normal()), float(rng.random()), 0.1, 3)
    return res, quality


def test_grasp_stability_bytes_are_the_nodes_message():
    rng = np.random.default_rng(7)
    for _ in range(400):
        res, quality = _results(rng)
        header = Header(frame_id='h' * int(rng.integers(0, 7)))
        header.stamp.sec, header.stamp.nanosec = int(rng.integers(0, 2**31)), int(rng.integers(0, 10**9))
        mu = float(rng.random())
        want = grasp_stability_msg(res, header, quality, mu)
        data = grasp_stability_cdr(header.stamp.sec, header.stamp.nanosec, header.frame_id, res.fingers, res.stable,
                                   res.grasp_mode, quality, mu)
        assert deserialize_message(data, GraspStability) == want
        assert len(data) == len(serialize_message(want))


@pytest.mark.parametrize('field', ['margin', 'status', 'message', 'f'])
def test_a_changed_field_changes_the_bytes(field):
    """The round trip is not vacuous: the bytes carry each finger field (a writer that dropped one
    would still deserialize)."""
    res, quality = _results(np.random.default_rng(3))
    r = res.fingers[0]
    before = grasp_stability_cdr(1, 2, 'hand', res.fingers, res.stable, res.grasp_mode, quality, 0.5)
    setattr(r, field, {'margin': r.margin + 1.0, 'status': (r.status + 1) % 7, 'message': r.message + 'x',
                       'f': r.f + 1.0}[field])
    after = grasp_stability_cdr(1, 2, 'hand', res.fingers, res.stable, res.grasp_mode, quality, 0.5)
    assert deserialize_message(after, GraspStability) != deserialize_message(before, GraspStability)


def test_this_middleware_takes_the_bytes():
    """The node publishes bytes only after this check; with the wheels' rmw it passes."""
    assert serialized_output_ok()
