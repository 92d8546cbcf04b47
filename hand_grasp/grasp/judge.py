"""The grasp-level quality of the monitor's per-finger results, at rest, once per distinct grasp.

stability_monitor judges each finger with the paper's criterion (hand_grasp.monitor); this adds what
the three fingers do together (hand_grasp.grasp.wrench) from the same numbers: the considered contacts
of every finger, the criterion's forces on them (a negative one counts as 0: a finger cannot pull),
at the measured contact points where contact_forces gave them, else the model's.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from hand_grasp.hand import N_FINGERS, HandLayout

from .wrench import CONE_EDGES, GraspQuality, hand_grasp_quality

#: the cache key's resolution: rad for q, N for f, m for the contact points
_ROUND = (6, 4, 6)


class GraspJudge:
    """Grasp quality of a design on a hand layout with friction ``mu``. ConvexHull and linprog take
    about 10-30 ms, so the last judgement is kept: for the same state (a hand at rest sends it over
    and over), and for ``period`` s of the states' own time (their stamps: a replay judges the same
    states) while the same contacts are considered; then the new state is judged."""

    def __init__(self, params, hand: HandLayout, mu: float, edges: int = CONE_EDGES, period: float = 0.2) -> None:
        self.params, self.hand, self.mu, self.edges, self.period = params, hand, float(mu), edges, period
        self._key: bytes | None = None
        self._closed: bytes | None = None
        self._at: float | None = None           # s, stamp of the state judged last
        self._last: GraspQuality | None = None
        self._exact: bytes | None = None         # the unrounded state of the last judgement computed
        self.computed = 0                       # evaluations that were not cached (for tests, benches)

    def set_mu(self, mu: float) -> None:
        self.mu = float(mu)
        self.forget()

    def forget(self) -> None:
        """The next state judged afresh (the monitor's settings changed: its forces may have)."""
        self._key = self._at = self._exact = None

    def judge(self, fingers: Sequence, positions: np.ndarray | None, closing: bool,
              stamp: float = 0.0) -> GraspQuality | None:
        """The quality of monitor FingerResults ``fingers`` (q, considered, f) of the state stamped
        ``stamp`` (s), or None when there is no grasp to judge: a finger closing or without data, or
        fewer than two fingers touching."""
        if closing or any(r.q is None for r in fingers) or sum(bool(r.considered.any()) for r in fingers) < 2:
            return None
        exact = b''.join([b''.join((r.q.tobytes(), r.considered.tobytes(), r.f.tobytes())) for r in fingers]
                         + [b'' if positions is None else np.asarray(positions, float).tobytes()])
        if exact == self._exact:            # the state judged last, again (a hand at rest): a byte compare
            return self._last
        q = np.stack([r.q for r in fingers])
        closed = np.stack([np.asarray(r.considered, bool) for r in fingers])
        f = np.stack([np.asarray(r.f, float) for r in fingers])
        pos = None if positions is None else np.asarray(positions, float).reshape(N_FINGERS, 4, 3)
        key = b''.join([np.round(q, _ROUND[0]).tobytes(), closed.tobytes(), np.round(f, _ROUND[1]).tobytes(),
                        b'' if pos is None else np.round(pos, _ROUND[2]).tobytes(), repr(self.mu).encode()])
        recent = self._at is not None and 0.0 <= stamp - self._at < self.period and closed.tobytes() == self._closed
        if key != self._key and not recent:
            self._last = hand_grasp_quality(self.params, self.hand, q, closed, f, self.mu, pos, self.edges)
            self._key, self._closed, self._at, self._exact = key, closed.tobytes(), stamp, exact
            self.computed += 1
        return self._last
