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
