"""Reason codes of the validity mask: why a configuration has no defined contact force."""
from __future__ import annotations

import enum

import numpy as np


class Reason(enum.IntFlag):
    """Bit mask, one bit per cause; 0 means the configuration is valid."""

    OK = 0
    CLOSURE_SPHERICAL = 1 << 0   # the spherical four-bar (alpha, eta) has no solution at this theta2
    ASSEMBLY_MODE = 1 << 1       # at (or across) the change of assembly mode of the four-bar
    CLOSURE_LOOP2 = 1 << 2       # the RSSR (Loop 2) does not close: |P8 - P5| out of [|b2-a2|, a2+b2]
    CLOSURE_LOOP3 = 1 << 3       # the 4R (Loop 3) does not close: |P4 - P2| out of [|b1-a1|, a1+b1]
    DOMAIN = 1 << 4              # an argument of acos/asin outside [-1, 1] (printed closed forms)
    SINGULAR_J = 1 << 5          # J singular or cond(J) above COND_MAX
    SINGULAR_T = 1 << 6          # T singular or cond(T) above COND_MAX
    NOT_FINITE = 1 << 7          # a non-finite input angle
    BAD_F10 = 1 << 8             # the actuator force f10 is not a finite number >= 0
    STOP_LOADED = 1 << 9         # a closed contact whose load only a joint stop can take: f not determined


# Order of precedence when one name is reported for a configuration (first set bit wins).
_ORDER = (Reason.NOT_FINITE, Reason.BAD_F10, Reason.CLOSURE_SPHERICAL, Reason.ASSEMBLY_MODE, Reason.CLOSURE_LOOP2,
          Reason.CLOSURE_LOOP3, Reason.DOMAIN, Reason.SINGULAR_J, Reason.SINGULAR_T, Reason.STOP_LOADED)

UNDEFINED_MASK = int(Reason.NOT_FINITE | Reason.BAD_F10 | Reason.CLOSURE_SPHERICAL | Reason.ASSEMBLY_MODE
                     | Reason.CLOSURE_LOOP2 | Reason.CLOSURE_LOOP3 | Reason.DOMAIN)
SINGULAR_MASK = int(Reason.SINGULAR_J | Reason.SINGULAR_T)


def reason_name(code: int) -> str:
    """Name of the most important cause in ``code`` ('ok' for 0)."""
    code = int(code)
    for r in _ORDER:
        if code & r:
            return r.name.lower()
    return 'ok'


def reason_names(codes: np.ndarray) -> np.ndarray:
    """Vectorized :func:`reason_name` (array of str, same shape)."""
    codes = np.asarray(codes, dtype=np.int64)
    out = np.full(codes.shape, 'ok', dtype=object)
    for r in reversed(_ORDER):
        out = np.where(codes & int(r), r.name.lower(), out)
    return out
