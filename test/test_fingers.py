"""hand_grasp.fingers: link distances (against brute force) and finger-finger interpenetration."""
import numpy as np
import pytest

from hand_grasp import fingers as F
from hand_grasp.hand import HandLayout
from hand_grasp.model import home, load_params


def _brute(pts: np.ndarray, n: int = 301) -> np.ndarray:
    """(N,) least distance between sampled points of each pair of segments pts (N, 4, 3): a0, a1, b0, b1."""
    s = np.linspace(0, 1, n)[None, :, None]
    pa = pts[:, None, 0] + s * (pts[:, None, 1] - pts[:, None, 0])           # (N, n, 3)
    pb = pts[:, None, 2] + s * (pts[:, None, 3] - pts[:, None, 2])
    return np.sqrt(((pa[:, :, None] - pb[:, None]) ** 2).sum(-1).min(axis=(1, 2)))


def test_segment_distance_matches_brute_force_on_random_segments():
    rng = np.random.default_rng(3)
    pts = rng.normal(size=(120, 4, 3))
    pts[:20, 3] = pts[:20, 2] + 2 * (pts[:20, 1] - pts[:20, 0])      # parallel pairs
    pts[20:30, 1] = pts[20:30, 0]                                     # a point against a segment
    d = F.segment_distance(pts[:, 0], pts[:, 1], pts[:, 2], pts[:, 3])
    ref = _brute(pts)
    assert np.all(d <= ref + 1e-12)                 # never more than a sampled pair of points
    np.testing.assert_allclose(d, ref, atol=2e-2)   # and as close as the sampling can tell (1/300 of a segment)


def test_segment_distance_cases_by_hand():
    o, x, y, z = np.zeros(3), np.eye(3)[0], np.eye(3)[1], np.eye(3)[2]
    assert F.segment_distance(-x, x, -y + z, y + z) == pytest.approx(1.0)          # crossing, 1 apart
    assert F.segment_distance(o, x, 2 * x + y, 3 * x + y) == pytest.approx(np.sqrt(2))  # end to end
    assert F.segment_distance(o, x, 0.5 * x + y, 1.5 * x + y) == pytest.approx(1.0)   # parallel, overlapping


def test_the_open_hand_has_no_overlap_and_a_crossing_is_found_and_named():
    p, hand = load_params('config/hand.yaml'), HandLayout()
    q = np.tile(home(p).q, (3, 1))
    seg = F.link_segments(p, hand, q)
    assert F.finger_overlaps(seg, 0.008) == []
    moved = seg.copy()
    moved[1, 5] = moved[0, 5] + np.array([0.0, 0.002, 0.0])             # finger 2's distal 2 mm beside finger 1's
    ov = F.finger_overlaps(moved, 0.008)
    depth = {o[:4]: o.depth for o in ov}
    deeper = moved.copy()
    deeper[2, 4] = deeper[0, 4] + np.array([0.0, 0.0, 0.005])          # and finger 3's O6O7 5 mm from finger 1's
    d = np.round([o.depth for o in F.finger_overlaps(deeper, 0.008)], 6)
    assert len(set(d)) > 1 and np.all(np.diff(d) <= 0)                   # deepest first
    assert depth[(1, 'distal', 2, 'distal')] == pytest.approx(0.006)
    assert all(o.finger_a == 1 and o.finger_b == 2 for o in ov)          # nothing else touches
    assert [o.depth for o in ov] == sorted(depth.values(), reverse=True)  # deepest first
    assert 'finger 1 distal x finger 2 distal by 6.0 mm' in F.overlap_text(ov)


def test_the_links_are_the_model_s_lengths():
    p, hand = load_params('config/hand.yaml'), HandLayout()
    seg = F.link_segments(p, hand, np.tile(home(p).q, (3, 1)) + 0.05)
    length = np.linalg.norm(seg[..., 1, :] - seg[..., 0, :], axis=-1)           # (3, 6)
    np.testing.assert_allclose(length[:, 5], p.l3, rtol=1e-12)                  # the distal phalanx: l3
    np.testing.assert_allclose(length, np.broadcast_to(length[0], (3, 6)), rtol=1e-9)   # the same three fingers


def test_link_distances_sweep_many_configurations_at_once():
    p, hand = load_params('config/hand.yaml'), HandLayout()
    segs = np.stack([F.link_segments(p, hand, np.tile(home(p).q, (3, 1)) + 0.1 * k) for k in range(3)])
    d = F.link_distances(segs)
    assert d.shape == (3, 3, 6, 6)
    for k in range(3):
        np.testing.assert_array_equal(d[k], F.link_distances(segs[k]))


def test_finger_3_is_finger_2_s_mirror_image_and_theta2_below_home_turns_both_parallel():
    """The modelling check of issue 19's crossing: with equal q, finger 3's links are finger 2's
    reflected across y_H = 0 (a mirror-symmetric hand), and theta2 below home turns both closing
    directions (the coupler O3O4 is the flexion axis, y_F) towards -x_H, the cylindrical arrangement,
    while their tops swing towards each other (the crossing of the 50 mm layout)."""
    p, hand = load_params('config/hand_stable.yaml'), HandLayout()
    rng = np.random.default_rng(7)
    for dq in rng.uniform([-0.3, -0.4, 0.0, 0.0], [0.8, 0.4, 1.2, 1.2], (5, 4)):
        seg = F.link_segments(p, hand, np.tile(home(p).q + dq, (3, 1)))
        np.testing.assert_allclose(seg[2], seg[1] * np.array([1.0, -1.0, 1.0]), atol=1e-12)

    def closing_yaw_and_top(d2: float) -> tuple[float, float]:
        q = np.tile(home(p).q, (3, 1))
        q[:, 1] += d2
        s = F.link_segments(p, hand, q)[1]
        axis = s[2, 1] - s[2, 0]                       # finger 2's O3 -> O4, along -y_F
        closing = np.array([-axis[1], axis[0]])        # x_F = y_F turned by -90 deg, top view
        return float(np.degrees(np.arctan2(closing[1], closing[0]))) % 360, float(s[4, 0, 1])
    yaw0, top0 = closing_yaw_and_top(0.0)
    yaw_c, top_c = closing_yaw_and_top(-0.25)
    assert 180 + np.degrees(hand.beta) / 2 == pytest.approx(yaw0, abs=0.5)   # neutral: halfway
    assert abs(yaw_c - 180.0) < abs(yaw0 - 180.0) - 10                       # parallel to -x_H
    assert top_c < top0 - 0.008                    # O6 of finger 2 swings > 8 mm towards finger 3


def test_the_default_layout_keeps_the_spherical_mechanisms_of_fingers_2_and_3_apart_when_parallel():
    """theta2 turned 0.25 rad towards the cylindrical arrangement (past it, as the default cylinder turns
    it): no link of finger 2 within a link thickness of finger 3's. The old 50 mm spacing crossed."""
    p = load_params('config/hand_stable.yaml')
    q = np.tile(home(p).q, (3, 1))
    q[1:, 1] -= 0.25
    assert F.finger_overlaps(F.link_segments(p, HandLayout(), q), 0.008) == []
    crossed = F.finger_overlaps(F.link_segments(p, HandLayout(finger_spacing=0.05), q), 0.008)
    assert crossed[0][:4] == (2, 'O2O3', 3, 'O2O3') and crossed[0].depth == pytest.approx(0.008, abs=1e-4)


def test_the_overlap_cache_computes_once_per_distinct_q_and_thickness():
    p, hand = load_params('config/hand.yaml'), HandLayout()
    cache = F.OverlapCache(p, hand, size=2)
    q = np.tile(home(p).q, (3, 1))
    crossed = q.copy()
    crossed[1:, 1] -= 0.25
    assert cache(q, 0.008) == [] and cache.computed == 1
    assert cache(q + 1e-9, 0.008) == [] and cache.computed == 1          # the same q to 1e-6 rad
    wide = cache(crossed, 0.05)                                          # 50 mm thick bars meet
    assert wide == F.finger_overlaps(F.link_segments(p, hand, crossed), 0.05) and wide and cache.computed == 2
    assert cache(crossed, 0.008) == [] and cache.computed == 3           # another thickness: computed
    cache(q, 0.008)
    assert cache.computed == 4                                           # size 2: q was dropped
    assert 'fingers interpenetrate: finger' in F.interpenetration_message(wide)
    assert F.interpenetration_message([]) == ''
