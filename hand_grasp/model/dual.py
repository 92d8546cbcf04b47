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


def _lead(g: np.ndarray, ndim: int) -> np.ndarray:
    """Derivatives g (n,) + S viewed with ``ndim`` value axes (new axes inserted after n)."""
    extra = ndim - (g.ndim - 1)
    return g.reshape(g.shape[:1] + (1,) * extra + g.shape[1:]) if extra > 0 else g


class Dual:
    """Value ``v`` (shape S) with derivatives ``d`` (shape S + (n,)).

    The derivatives are stored derivative-axis first, ``g`` of shape (n,) + S, so that every
    product with a value broadcasts over contiguous rows (twice as fast as S + (n,));
    ``d`` is the S + (n,) view of it.
    """

    __slots__ = ('v', 'g')
    __array_ufunc__ = None  # ndarray op Dual returns NotImplemented, so Python calls Dual's reflected op

    def __init__(self, v: Number, g: np.ndarray) -> None:
        self.v = np.asarray(v, dtype=float)
        self.g = g

    # -- construction -------------------------------------------------------------------------
    @staticmethod
    def const(v: Number, n: int) -> 'Dual':
        v = np.asarray(v, dtype=float)
        return Dual(v, np.zeros((n,) + v.shape))

    @staticmethod
    def seed(values: np.ndarray) -> list['Dual']:
        """Independent variables from ``values`` of shape S + (n,): one Dual per last-axis entry."""
        values = np.asarray(values, dtype=float)
        n = values.shape[-1]
        shape = values.shape[:-1]
        out = []
        for k in range(n):
            g = np.zeros((n,) + shape)
            g[k] = 1.0
            out.append(Dual(values[..., k], g))
        return out

    @property
    def n(self) -> int:
        return self.g.shape[0]

    @property
    def d(self) -> np.ndarray:
        """Derivatives, shape S + (n,) (a view)."""
        return np.moveaxis(self.g, 0, -1)

    def _plain(self, o: Number) -> tuple[np.ndarray, np.ndarray]:
        """(o as array, own derivatives broadcast to the result's number of value axes)."""
        o = np.asarray(o, dtype=float)
        return o, _lead(self.g, o.ndim)

    # -- arithmetic ---------------------------------------------------------------------------
    def __add__(self, o):
        if isinstance(o, Dual):
            return Dual(self.v + o.v, _lead(self.g, o.v.ndim) + _lead(o.g, self.v.ndim))
        o, g = self._plain(o)
        v = self.v + o
        return Dual(v, np.broadcast_to(g, g.shape[:1] + v.shape))

    __radd__ = __add__

    def __neg__(self):
        return Dual(-self.v, -self.g)

    def __sub__(self, o):
        if isinstance(o, Dual):
            return Dual(self.v - o.v, _lead(self.g, o.v.ndim) - _lead(o.g, self.v.ndim))
        return self + (-np.asarray(o, dtype=float))

    def __rsub__(self, o):
        return (-self) + o

    def __mul__(self, o):
        if isinstance(o, Dual):
            v = self.v * o.v
            if self.g.shape == o.g.shape:      # the common case: one temporary less
                g = self.g * o.v
                g += o.g * self.v
                return Dual(v, g)
            return Dual(v, _lead(self.g, o.v.ndim) * o.v + _lead(o.g, self.v.ndim) * self.v)
        o, g = self._plain(o)
        return Dual(self.v * o, g * o)

    __rmul__ = __mul__

    def __truediv__(self, o):
        if isinstance(o, Dual):
            inv = 1.0 / o.v
            q = self.v * inv
            return Dual(q, (_lead(self.g, o.v.ndim) - _lead(o.g, self.v.ndim) * q) * inv)
        o, g = self._plain(o)
        return Dual(self.v / o, g / o)

    def __rtruediv__(self, o):
        inv = 1.0 / self.v
        o = np.asarray(o, dtype=float)
        return Dual(o * inv, _lead(self.g, o.ndim) * (-o * inv * inv))

    def __pow__(self, p: int):
        if p != 2:
            raise NotImplementedError('only squares are needed')
        return self * self

    def __getitem__(self, idx):
        idx = idx if isinstance(idx, tuple) else (idx,)
        return Dual(self.v[idx], self.g[(slice(None),) + idx])

    def __repr__(self) -> str:
        return f'Dual(v={self.v!r}, d={self.d!r})'


def where(cond: np.ndarray, a: Dual, b: Dual) -> Dual:
    """Branch selection per element (used for assembly modes chosen by a sign)."""
    cond = np.asarray(cond)
    return Dual(np.where(cond, a.v, b.v), np.where(cond, a.g, b.g))


def sqrt(x: Dual) -> Dual:
    s = np.sqrt(np.maximum(x.v, 0.0))
    with np.errstate(divide='ignore', invalid='ignore'):
        g = np.where(s > 0, 0.5 / np.where(s > 0, s, 1.0), 0.0)
    return Dual(s, x.g * g)


def sin(x: Dual) -> Dual:
    return Dual(np.sin(x.v), x.g * np.cos(x.v))


def cos(x: Dual) -> Dual:
    return Dual(np.cos(x.v), x.g * -np.sin(x.v))


def arccos(x: Dual) -> Dual:
    """acos of ``x``; the caller checks |x| <= 1 (a value outside is evaluated at the clip)."""
    c = np.clip(x.v, -1.0, 1.0)
    s = np.sqrt(np.maximum(1.0 - c * c, 1e-300))
    return Dual(np.arccos(c), x.g * (-1.0 / s))


def arcsin(x: Dual) -> Dual:
    c = np.clip(x.v, -1.0, 1.0)
    s = np.sqrt(np.maximum(1.0 - c * c, 1e-300))
    return Dual(np.arcsin(c), x.g * (1.0 / s))


def arctan2(y: Dual, x: Dual) -> Dual:
    r2 = x.v * x.v + y.v * y.v
    r2 = np.where(r2 > 0, r2, 1.0)
    return Dual(np.arctan2(y.v, x.v), (y.g * (x.v / r2)) - (x.g * (y.v / r2)))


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
