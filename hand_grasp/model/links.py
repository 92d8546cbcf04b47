"""The four links that carry the contacts S1..S4, as lines in the finger frame, and J at any location.

Link i starts at base_i (O2, O5, O6, O7) and runs along the unit direction dir_i (towards O3, O4,
O7, and the distal phalanx) for L_i (l1, l1, l2, l3); its force direction is the model's n_i. A
contact at k_i along link i has J_i = n_i . d(base_i + k_i dir_i)/dq (an offset along n_i does not
change it, since n_i . dn_i = 0). At the table's k_i this is exactly the model's J.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kernel import Pt
from .params import FingerParams

_BASE = np.array([Pt.O2, Pt.O5, Pt.O6, Pt.O7])
_N = np.array([Pt.n1, Pt.n2, Pt.n3, Pt.n4])


@dataclass
class Links:
    """Link lines of N configurations (finger frame): arrays with the kernel's (value, d/dq) last axis."""

    base: np.ndarray     # (N, 4, 3, 5) m
    dir: np.ndarray      # (N, 4, 3, 5) unit
    n: np.ndarray        # (N, 4, 3) unit force directions
    length: np.ndarray   # (4,) m


def lengths(p: FingerParams) -> np.ndarray:
    return np.array([p.l1, p.l1, p.l2, p.l3])


def links_from_points(p: FingerParams, pts: np.ndarray) -> Links:
    """From the kernel's full output pts (N, len(Pt), 3, 5)."""
    L = lengths(p)
    base = pts[:, _BASE]
    d = np.empty_like(base)
    d[:, 0] = (pts[:, Pt.O3] - pts[:, Pt.O2]) / L[0]
    d[:, 1] = (pts[:, Pt.O4] - pts[:, Pt.O5]) / L[1]
    d[:, 2] = pts[:, Pt.d6]
    d[:, 3] = pts[:, Pt.d7]
    return Links(np.ascontiguousarray(base), np.ascontiguousarray(d), np.ascontiguousarray(pts[:, _N][..., 0]), L)


def jacobian_at(links: Links, k: np.ndarray) -> np.ndarray:
    """J (N, 4, 4) with the contacts at k (N, 4) m along their links."""
    S_jac = links.base[..., 1:] + k[..., None, None] * links.dir[..., 1:]       # (N, 4, 3, 4)
    return np.einsum('nki,nkij->nkj', links.n, S_jac)


def locate(links: Links, points: np.ndarray) -> np.ndarray:
    """k (N, 4) m: the projections of points (N, 4, 3) (finger frame) on their links, clipped to [0, L]."""
    k = np.einsum('nki,nki->nk', points - links.base[..., 0], links.dir[..., 0])
    return np.clip(k, 0.0, links.length)
