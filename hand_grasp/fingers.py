"""The three fingers' links in the hand frame, and where two fingers meet (numpy only).

The finger's points come from the model (``hand_grasp.model.geometry``, finger frame F) and are
placed in the hand frame H by the layout: p_H = G_i + R_i p_F (``HandLayout.bases``). The simulator,
the monitor and the drawings (``hand_grasp.viz``) all take the links from here.

Every link is a bar of square section ``link_thickness`` (the simulator's contact faces lie at half
of it). Two fingers interpenetrate where the axes of two of their links pass closer than one
thickness: the quasi-static simulator has no finger-finger contact, so it reports them instead, and
the monitor does not call a grasp stable while they do (:class:`OverlapCache`, monitor.core).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from hand_grasp.hand import N_FINGERS, HandLayout
from hand_grasp.model import FingerParams, geometry

#: the links of a finger, in this order: the spherical mechanism's two alpha links (carrying S1,
#: S2), its coupler and its ground link (on the proximal body), the intermediate phalanx (S3) and the
#: distal phalanx (S4, from O7 along d7 for l3)
LINK_NAMES = ('O2O3', 'O5O4', 'O3O4', 'O2O5', 'O6O7', 'distal')
#: the links that carry the contacts S1..S4 (indices into LINK_NAMES)
CONTACT_LINKS = (0, 1, 4, 5)
#: the finger pairs (0-based)
PAIRS = ((0, 1), (0, 2), (1, 2))


def to_hand(G: np.ndarray, R: np.ndarray, p_f: np.ndarray) -> np.ndarray:
    """Points (3, ..., 3) of the three finger frames in the hand frame: G_i + R_i p (m)."""
    return G.reshape((N_FINGERS,) + (1,) * (p_f.ndim - 2) + (3,)) + np.einsum('fab,f...b->f...a', R, p_f)


def link_segments(p: FingerParams, hand: HandLayout, q: np.ndarray) -> np.ndarray:
    """m, (3, 6, 2, 3): start and end of each link of LINK_NAMES of the three fingers at q (3, 4) rad,
    hand frame."""
    g = geometry(p, np.asarray(q, float).reshape(N_FINGERS, 4))
    O2, O3, O4, O5, O6, O7 = (x.value() for x in (g.O2, g.O3, g.O4, g.O5, g.O6, g.O7))
    tip = O7 + p.l3 * g.d7.value()
    seg = np.stack([np.stack([O2, O3], 1), np.stack([O5, O4], 1), np.stack([O3, O4], 1), np.stack([O2, O5], 1),
                    np.stack([O6, O7], 1), np.stack([O7, tip], 1)], 1)           # (3, 6, 2, 3) in F
    G, R = hand.bases(p)
    return to_hand(G, R, seg)


def nominal_contacts(p: FingerParams, hand: HandLayout, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The model's contact points S1..S4 (m) and force directions n1..n4 (unit, finger on workpiece)
    of the three fingers at q (3, 4) rad, hand frame: ((3, 4, 3), (3, 4, 3))."""
    g = geometry(p, np.asarray(q, float).reshape(N_FINGERS, 4))
    S = np.stack([s.value() for s in g.S], 1)
    n = np.stack([d.value() for d in g.n], 1)
    G, R = hand.bases(p)
    return to_hand(G, R, S), np.einsum('fab,fkb->fka', R, n)


def segment_distance(a0: np.ndarray, a1: np.ndarray, b0: np.ndarray, b1: np.ndarray) -> np.ndarray:
    """m, (...): the least distance between segments [a0, a1] and [b0, b1], points (..., 3).

    Clamped closest points of the two lines (Ericson, Real-Time Collision Detection, 5.1.9), then each
    parameter re-clamped against the other's; parallel and degenerate segments handled."""
    d1, d2, r = a1 - a0, b1 - b0, a0 - b0
    a, e = np.einsum('...i,...i', d1, d1), np.einsum('...i,...i', d2, d2)
    b, c, f = np.einsum('...i,...i', d1, d2), np.einsum('...i,...i', d1, r), np.einsum('...i,...i', d2, r)
    den = a * e - b * b
    tiny = 1e-18
    s = np.where(den > tiny * np.maximum(a * e, tiny), np.clip((b * f - c * e) / np.where(den > 0, den, 1.0), 0, 1), 0.0)
    t = np.where(e > tiny, (b * s + f) / np.where(e > tiny, e, 1.0), 0.0)
    s = np.where(t < 0, np.where(a > tiny, np.clip(-c / np.where(a > tiny, a, 1.0), 0, 1), 0.0), s)
    s = np.where(t > 1, np.where(a > tiny, np.clip((b - c) / np.where(a > tiny, a, 1.0), 0, 1), 0.0), s)
    t = np.clip(t, 0, 1)
    gap = a0 + s[..., None] * d1 - (b0 + t[..., None] * d2)
    return np.linalg.norm(gap, axis=-1)


class Overlap(NamedTuple):
    """Two fingers' links closer than one link thickness (1-based finger numbers, LINK_NAMES)."""

    finger_a: int
    link_a: str
    finger_b: int
    link_b: str
    depth: float            # m: link thickness minus the distance between the two links' axes


def link_distances(seg: np.ndarray) -> np.ndarray:
    """m, (..., 3, 6, 6): distance between link i of finger a and link j of finger b for each pair of
    PAIRS, from segments (..., 3, 6, 2, 3) (link_segments; a leading batch axis sweeps configurations)."""
    a = np.stack([seg[..., i, :, None, :, :] for i, _ in PAIRS], -5)              # (..., 3, 6, 1, 2, 3)
    b = np.stack([seg[..., j, None, :, :, :] for _, j in PAIRS], -5)              # (..., 3, 1, 6, 2, 3)
    a, b = np.broadcast_arrays(a, b)
    return segment_distance(a[..., 0, :], a[..., 1, :], b[..., 0, :], b[..., 1, :])


def finger_overlaps(seg: np.ndarray, thickness: float) -> list[Overlap]:
    """The links of different fingers (segments (3, 6, 2, 3), m) whose axes pass closer than
    ``thickness`` (m): the bars interpenetrate. Deepest first."""
    dist = link_distances(seg)
    out = [Overlap(PAIRS[k][0] + 1, LINK_NAMES[i], PAIRS[k][1] + 1, LINK_NAMES[j], float(thickness - dist[k, i, j]))
           for k, i, j in zip(*np.nonzero(dist < thickness))]
    # deepest first, to 1 um (ties of the mirror-image fingers 2 and 3 in a stable order)
    return sorted(out, key=lambda o: (-round(o.depth, 6), o.finger_a, o.link_a, o.finger_b, o.link_b))


def overlap_text(overlaps: list[Overlap]) -> str:
    """One line a person reads: 'finger 1 distal x finger 2 distal by 3.1 mm; ...' ('' for none)."""
    return '; '.join(f'finger {o.finger_a} {o.link_a} x finger {o.finger_b} {o.link_b} by {o.depth * 1e3:.1f} mm'
                     for o in overlaps)


class OverlapCache:
    """:func:`finger_overlaps` of one design on one layout at q (3, 4) rad, computed once per distinct q
    (rounded to 1e-6 rad) and thickness: a hand at rest sends the same q over and over, and the
    monitor's per-state budget (bench_monitor: 50 us) has no room for a new one (about 0.2 ms).
    ``computed`` counts the evaluations that were not cached (for tests)."""

    def __init__(self, params: FingerParams, hand: HandLayout, size: int = 16) -> None:
        self.params, self.hand, self.size = params, hand, size
        self._cache: dict[bytes, list[Overlap]] = {}
        self._last: tuple[bytes, float, list[Overlap]] = (b'', math.nan, [])   # the exact q last asked
        self.computed = 0

    def __call__(self, q: np.ndarray, thickness: float) -> list[Overlap]:
        """The overlaps at q (3, 4) rad of bars ``thickness`` m thick, deepest first."""
        q = np.asarray(q, float)
        raw = q.tobytes()
        if raw == self._last[0] and thickness == self._last[1]:
            return self._last[2]
        key = np.round(q, 6).tobytes() + repr(float(thickness)).encode()
        hit = self._cache.get(key)
        if hit is None:
            if len(self._cache) >= self.size:
                self._cache.pop(next(iter(self._cache)))        # the oldest
            hit = self._cache[key] = finger_overlaps(link_segments(self.params, self.hand, q.reshape(N_FINGERS, 4)),
                                                     thickness)
            self.computed += 1
        self._last = (raw, thickness, hit)
        return hit


def interpenetration_message(overlaps: list[Overlap], shown: int = 3) -> str:
    """Why a grasp is not called stable: 'fingers interpenetrate: finger 2 distal x finger 3 distal by
    8.0 mm (and 2 more pairs)'; '' for none."""
    if not overlaps:
        return ''
    more = f' (and {len(overlaps) - shown} more pairs)' if len(overlaps) > shown else ''
    return f'fingers interpenetrate: {overlap_text(overlaps[:shown])}{more}'
