"""The hand's links and nominal contacts in the hand frame, for drawing (numpy only, no ROS).

The finger's points come from the model (``hand_grasp.model.geometry``, finger frame F) and are
placed in the hand frame H by the layout: p_H = G_i + R_i p_F (``HandLayout.bases``).
"""
from __future__ import annotations

import numpy as np

from hand_grasp.hand import N_FINGERS, HandLayout
from hand_grasp.model import FingerParams, geometry

#: the drawn links of a finger, in this order: the spherical mechanism's two alpha links (carrying S1,
#: S2), its coupler and its ground link (on the proximal body), the intermediate phalanx (S3) and the
#: distal phalanx (S4, from O7 along d7 for l3)
LINK_NAMES = ('O2O3', 'O5O4', 'O3O4', 'O2O5', 'O6O7', 'distal')
#: the links that carry the contacts S1..S4 (indices into LINK_NAMES)
CONTACT_LINKS = (0, 1, 4, 5)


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

