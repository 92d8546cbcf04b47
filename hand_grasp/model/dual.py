"""Values with their derivatives with respect to q = (theta1, theta2, theta6, theta7).

The kernel (kernel.py) computes them with dual numbers; these containers hand them out with
numpy's shape conventions.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Dual:
    """A scalar: value ``v`` of shape S, derivatives ``d`` of shape S + (4,)."""

    v: np.ndarray
    d: np.ndarray


@dataclass(frozen=True)
class Vec3:
    """A point (m) or direction: value of shape S + (3,), derivatives of shape S + (3, 4)."""

    _value: np.ndarray
    _jac: np.ndarray

    def value(self) -> np.ndarray:
        """Values, shape S + (3,)."""
        return self._value

    def jac(self) -> np.ndarray:
        """Derivatives d/dq, shape S + (3, 4)."""
        return self._jac
