"""What stability_monitor shows on its ``stability_markers`` topic, as plain data (numpy only, no ROS).

Namespaces (after the node's joint_prefix, e.g. ``left_stability_forces``) and ids:

* ``stability_forces``: 4 (i - 1) + (k - 1) for contact S_k of finger i, at each contact the monitor
  considers: the model's f_k as an arrow from the contact point along the force direction n_k, f_k
  ``force_scale`` m per N long (f_k < 0, a pull, points back out of the workpiece), coloured by the
  finger's verdict: green OK, red EJECTION_RISK (a considered f_k below warn_margin), blue CLOSING (still
  moving with a contact open: the forces of its closed contacts, judged once at rest), grey when the
  configuration is SINGULAR or UNDEFINED (no f: a grey sphere of 6 mm at the contact instead); deleted
  when the contact is not considered or the finger has no usable joint state;
* ``stability_text``: i - 1, the finger's status and margin, above the finger, in its verdict's colour
  (amber NO_CONTACT: at rest with a force commanded and no contact closed).

The contact point is where the monitor took J: the measured point from contact_forces when it used
them, else the model's nominal S_k.
"""
from __future__ import annotations

from typing import Protocol, Sequence

import numpy as np

from hand_grasp.hand import N_FINGERS, HandLayout
from hand_grasp.model import FingerParams
from hand_grasp.monitor.core import (S_CLOSING, S_EJECTION_RISK, S_NO_CONTACT, S_NO_DATA, S_OK, S_SINGULAR,
                                     S_UNDEFINED)

from .links import nominal_contacts
from .markers import FORCE_SCALE, RGBA, MarkerSpec, arrow, contact_id, with_prefix

STATUS_NAMES = {S_OK: 'OK', S_EJECTION_RISK: 'EJECTION_RISK', S_SINGULAR: 'SINGULAR', S_UNDEFINED: 'UNDEFINED',
                S_NO_DATA: 'NO_DATA', S_CLOSING: 'CLOSING', S_NO_CONTACT: 'NO_CONTACT'}
OK_COLOUR: RGBA = (0.10, 0.75, 0.20, 1.0)
RISK_COLOUR: RGBA = (0.90, 0.10, 0.10, 1.0)
UNDEFINED_COLOUR: RGBA = (0.50, 0.50, 0.50, 1.0)
CLOSING_COLOUR: RGBA = (0.15, 0.45, 0.95, 1.0)
NO_CONTACT_COLOUR: RGBA = (0.95, 0.65, 0.10, 1.0)
UNDEFINED_SPHERE = 0.006        # m, diameter of the mark at a contact without f
TEXT_HEIGHT = 0.008             # m


class FingerVerdict(Protocol):
    """What a finger's verdict carries (hand_grasp.monitor.core.FingerResult has it)."""

    finger: int                 # 1..3
    f: np.ndarray               # N, (4,)
    considered: np.ndarray      # bool, (4,)
    margin: float               # N
    status: int                 # S_* of hand_grasp.monitor.core
    q: np.ndarray | None        # rad, (4,), None when the joint state was unusable


def status_colour(status: int) -> RGBA:
    """Green OK, red EJECTION_RISK, blue CLOSING, amber NO_CONTACT, grey otherwise (singular, undefined,
    no data)."""
    return {S_OK: OK_COLOUR, S_EJECTION_RISK: RISK_COLOUR, S_CLOSING: CLOSING_COLOUR,
            S_NO_CONTACT: NO_CONTACT_COLOUR}.get(status, UNDEFINED_COLOUR)


def stability_markers(p: FingerParams, hand: HandLayout, fingers: Sequence[FingerVerdict],
                      positions: np.ndarray | None = None, *, force_scale: float = FORCE_SCALE,
                      prefix: str = '') -> list[MarkerSpec]:
    """The monitor's markers of one evaluation (module docstring). positions: the measured contact
    points (3, 4, 3) m, hand frame, where the monitor used contact_forces, else None (nominal S_k);
    ``prefix`` (the joint_prefix) before every namespace."""
    usable = [r.q is not None for r in fingers]
    q = np.stack([np.asarray(r.q, float) if r.q is not None else np.zeros(4) for r in fingers])
    G, S, n = _contacts(p, hand, q, any(usable))
    points = S if positions is None else np.asarray(positions, float).tolist()
    top = p.l1 + p.l2 + p.l3 + 0.02
    out: list[MarkerSpec] = []
    for i, r in enumerate(fingers):
        colour = status_colour(r.status)
        f, considered = np.asarray(r.f, float).tolist(), np.asarray(r.considered, bool).tolist()
        for k in range(4):
            cid = contact_id(r.finger, k + 1)
            if not (usable[i] and considered[k]):
                out.append(MarkerSpec('stability_forces', cid, 'delete'))
            elif r.status in (S_OK, S_EJECTION_RISK, S_CLOSING):
                size = force_scale * f[k]
                out.append(arrow('stability_forces', cid, points[i][k], [size * d for d in n[i][k]], colour))
            else:
                out.append(MarkerSpec('stability_forces', cid, 'sphere', tuple(points[i][k]),
                                      scale=(UNDEFINED_SPHERE,) * 3, color=colour))
        out.append(MarkerSpec('stability_text', r.finger - 1, 'text', (1.5 * G[i][0], 1.5 * G[i][1], top),
                              scale=(0.0, 0.0, TEXT_HEIGHT), color=colour,
                              text=f'finger {r.finger}: {STATUS_NAMES.get(r.status, r.status)}, '
                                   f'margin {r.margin:+.3f} N'))
    return with_prefix(out, prefix)


#: (design, layout, q bytes, any usable) -> G, S, n as lists: a hand at rest is drawn at the same q
_CONTACTS: dict[tuple, tuple[list, list, list]] = {}
_CONTACTS_MAX = 16


def _contacts(p: FingerParams, hand: HandLayout, q: np.ndarray, usable: bool) -> tuple[list, list, list]:
    """The fingers' base points G (3, 3) and nominal contacts S, directions n (3, 4, 3) at q (3, 4) rad
    (zeros without a usable finger), hand frame, as nested lists; cached per distinct q."""
    key = (p, hand, q.tobytes(), usable)
    hit = _CONTACTS.get(key)
    if hit is None:
        if len(_CONTACTS) >= _CONTACTS_MAX:
            _CONTACTS.clear()
        G, _ = hand.bases(p)
        S, n = nominal_contacts(p, hand, q) if usable else (np.zeros((N_FINGERS, 4, 3)),) * 2
        hit = _CONTACTS[key] = (G.tolist(), S.tolist(), n.tolist())
    return hit
