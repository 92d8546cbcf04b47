"""Forward-mode automatic differentiation on numpy arrays (dual numbers).

A :class:`Dual` carries a value ``v`` of shape ``S`` and its derivatives ``d`` of shape ``S + (n,)``
with respect to ``n`` seed variables (here the joint angles q = (theta1, theta2, theta6, theta7)).
Every operation propagates derivatives exactly (chain rule), so J and T are exact to rounding,
not finite differences. :class:`Vec3` is a point or direction made of three Duals.

Only what the finger model needs is implemented: arithmetic, sqrt, sin, cos, arccos, arcsin,
arctan2, clip-free domain checks (callers record a reason code instead of clipping).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Union

import numpy as np

Number = Union[float, np.ndarray]


class Dual:
    """Value ``v`` (shape S) with derivatives ``d`` (shape S + (n,))."""

    __slots__ = ('v', 'd')
    __array_priority__ = 1000  # so that ndarray op Dual defers to Dual

    def __init__(self, v: Number, d: np.ndarray) -> None:
        self.v = np.asarray(v, dtype=float)
        self.d = d

    # -- construction -------------------------------------------------------------------------
    @staticmethod
    def const(v: Number, n: int) -> 'Dual':
        v = np.asarray(v, dtype=float)
        return Dual(v, np.zeros(v.shape + (n,)))

    @staticmethod
    def seed(values: np.ndarray) -> list['Dual']:
        """Independent variables from ``values`` of shape S + (n,): one Dual per last-axis entry."""
        values = np.asarray(values, dtype=float)
        n = values.shape[-1]
        eye = np.eye(n)
        out = []
        for k in range(n):
            d = np.broadcast_to(eye[k], values.shape[:-1] + (n,)).copy()
            out.append(Dual(values[..., k], d))
        return out

    @property
    def n(self) -> int:
        return self.d.shape[-1]

    def _lift(self, other: Union['Dual', Number]) -> 'Dual':
        if isinstance(other, Dual):
            return other
        return Dual(other, np.zeros(np.shape(other) + (self.n,)))

    # -- arithmetic ---------------------------------------------------------------------------
    def __add__(self, o):
        if isinstance(o, Dual):
            return Dual(self.v + o.v, self.d + o.d)
        return Dual(self.v + o, self.d + np.zeros(np.shape(o) + (1,)))

    __radd__ = __add__

    def __neg__(self):
        return Dual(-self.v, -self.d)

    def __sub__(self, o):
        if isinstance(o, Dual):
            return Dual(self.v - o.v, self.d - o.d)
        return Dual(self.v - o, self.d + np.zeros(np.shape(o) + (1,)))

    def __rsub__(self, o):
        return (-self) + o

    def __mul__(self, o):
        if isinstance(o, Dual):
            return Dual(self.v * o.v, self.d * o.v[..., None] + o.d * self.v[..., None])
        o = np.asarray(o, dtype=float)
        return Dual(self.v * o, self.d * o[..., None])

    __rmul__ = __mul__

    def __truediv__(self, o):
        if isinstance(o, Dual):
            inv = 1.0 / o.v
            return Dual(self.v * inv, (self.d - o.d * (self.v * inv)[..., None]) * inv[..., None])
        o = np.asarray(o, dtype=float)
        return Dual(self.v / o, self.d / o[..., None])

    def __rtruediv__(self, o):
        inv = 1.0 / self.v
        o = np.asarray(o, dtype=float)
        return Dual(o * inv, -self.d * (o * inv * inv)[..., None])

    def __pow__(self, p: int):
        if p != 2:
            raise NotImplementedError('only squares are needed')
        return self * self

    def __getitem__(self, idx):
        return Dual(self.v[idx], self.d[idx])

    def __repr__(self) -> str:
        return f'Dual(v={self.v!r}, d={self.d!r})'


def where(cond: np.ndarray, a: Dual, b: Dual) -> Dual:
    """Branch selection per element (used for assembly modes chosen by a sign)."""
    cond = np.asarray(cond)
    return Dual(np.where(cond, a.v, b.v), np.where(cond[..., None], a.d, b.d))


def sqrt(x: Dual) -> Dual:
    s = np.sqrt(np.maximum(x.v, 0.0))
    with np.errstate(divide='ignore', invalid='ignore'):
        g = np.where(s > 0, 0.5 / np.where(s > 0, s, 1.0), 0.0)
    return Dual(s, x.d * g[..., None])


def sin(x: Dual) -> Dual:
    return Dual(np.sin(x.v), x.d * np.cos(x.v)[..., None])


def cos(x: Dual) -> Dual:
    return Dual(np.cos(x.v), -x.d * np.sin(x.v)[..., None])


def arccos(x: Dual) -> Dual:
    """acos of ``x``; the caller checks |x| <= 1 (a value outside is evaluated at the clip)."""
    c = np.clip(x.v, -1.0, 1.0)
    s = np.sqrt(np.maximum(1.0 - c * c, 1e-300))
    return Dual(np.arccos(c), -x.d / s[..., None])


def arcsin(x: Dual) -> Dual:
    c = np.clip(x.v, -1.0, 1.0)
    s = np.sqrt(np.maximum(1.0 - c * c, 1e-300))
    return Dual(np.arcsin(c), x.d / s[..., None])


def arctan2(y: Dual, x: Dual) -> Dual:
    r2 = x.v * x.v + y.v * y.v
    r2 = np.where(r2 > 0, r2, 1.0)
    return Dual(np.arctan2(y.v, x.v), (y.d * x.v[..., None] - x.d * y.v[..., None]) / r2[..., None])


@dataclass(frozen=True)
class Vec3:
    """A 3-vector of Duals (m for points, unitless for directions)."""

    x: Dual
    y: Dual
    z: Dual

    @staticmethod
    def const(xyz: np.ndarray, n: int) -> 'Vec3':
        xyz = np.asarray(xyz, dtype=float)
        return Vec3(Dual.const(xyz[..., 0], n), Dual.const(xyz[..., 1], n), Dual.const(xyz[..., 2], n))

    def __add__(self, o: 'Vec3') -> 'Vec3':
        return Vec3(self.x + o.x, self.y + o.y, self.z + o.z)

    def __sub__(self, o: 'Vec3') -> 'Vec3':
        return Vec3(self.x - o.x, self.y - o.y, self.z - o.z)

    def __neg__(self) -> 'Vec3':
        return Vec3(-self.x, -self.y, -self.z)

    def scale(self, s: Union[Dual, Number]) -> 'Vec3':
        return Vec3(self.x * s, self.y * s, self.z * s)

    def dot(self, o: 'Vec3') -> Dual:
        return self.x * o.x + self.y * o.y + self.z * o.z

    def cross(self, o: 'Vec3') -> 'Vec3':
        return Vec3(self.y * o.z - self.z * o.y, self.z * o.x - self.x * o.z, self.x * o.y - self.y * o.x)

    def norm(self) -> Dual:
        return sqrt(self.dot(self))

    def unit(self) -> 'Vec3':
        return self.scale(1.0 / self.norm())

    def value(self) -> np.ndarray:
        """Values, shape S + (3,)."""
        return np.stack([self.x.v, self.y.v, self.z.v], axis=-1)

    def jac(self) -> np.ndarray:
        """Derivatives, shape S + (3, n)."""
        return np.stack([self.x.d, self.y.d, self.z.d], axis=-2)
