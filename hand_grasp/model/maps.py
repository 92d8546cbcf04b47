"""Sweeps of the criterion over configuration grids and over designs (vectorized over configurations)."""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Callable, Iterable, Sequence

import numpy as np

from .criterion import Criterion, evaluate
from .geometry import home
from .limits import JOINT_NAMES
from .params import FingerParams, ParameterError


@dataclass
class StabilityMap:
    """The criterion over a grid of two joints, the other two fixed (the paper's Fig. F1: theta2, theta6)."""

    axes: tuple[str, str]   # the two joints of the grid, names of JOINT_NAMES
    a: np.ndarray           # rad, shape (na,): values of axes[0]
    b: np.ndarray           # rad, shape (nb,): values of axes[1]
    fixed: dict[str, float]  # rad, the other two joints
    f10: float              # N
    crit: Criterion         # arrays of shape (na, nb, ...)

    @property
    def q(self) -> np.ndarray:
        """rad, shape (na, nb, 4): the configurations of the grid."""
        return _grid(self.axes, self.a, self.b, self.fixed)

    @property
    def stable_fraction(self) -> float:
        """Fraction of the valid points where all f_i >= 0 (0 when none is valid)."""
        return self.crit.stable_fraction


def _grid(axes: tuple[str, str], a: np.ndarray, b: np.ndarray, fixed: dict[str, float]) -> np.ndarray:
    A, B = np.meshgrid(a, b, indexing='ij')
    cols = {axes[0]: A, axes[1]: B, **{k: np.full_like(A, v) for k, v in fixed.items()}}
    return np.stack([cols[j] for j in JOINT_NAMES], -1)


def stability_map(p: FingerParams, a: np.ndarray, b: np.ndarray, *, axes: tuple[str, str] = ('theta2', 'theta6'),
                  fixed: dict[str, float] | None = None, f10: float | None = None) -> StabilityMap:
    """The criterion on the grid a x b of the joints ``axes`` (rad); the other joints at ``fixed`` (rad) or home."""
    axes = tuple(axes)
    if len(axes) != 2 or axes[0] == axes[1] or not set(axes) <= set(JOINT_NAMES):
        raise ValueError(f'axes must be two different joints of {JOINT_NAMES} (got {axes})')
    fixed = dict(fixed or {})
    unknown = set(fixed) - (set(JOINT_NAMES) - set(axes))
    if unknown:
        raise ValueError(f'fixed joints {sorted(unknown)} are axes of the map or unknown')
    h = dict(zip(JOINT_NAMES, home(p).q))
    rest = {j: float(fixed.get(j, h[j])) for j in JOINT_NAMES if j not in axes}
    a, b = np.asarray(a, float), np.asarray(b, float)
    force = p.f10 if f10 is None else float(f10)
    return StabilityMap(axes, a, b, rest, force, evaluate(p, _grid(axes, a, b, rest), force))


def default_window(p: FingerParams, n: int = 9) -> np.ndarray:
    """A configuration window around home (theta1 at home; theta2 +-0.4; theta6, theta7 closing), (n,n,n,4)."""
    h = home(p)
    t2 = np.linspace(h.theta2 - 0.4, h.theta2 + 0.4, n)
    t6 = np.linspace(h.theta6, h.theta6 + 1.2, n)
    t7 = np.linspace(h.theta7, h.theta7 + 1.2, n)
    A, B, C = np.meshgrid(t2, t6, t7, indexing='ij')
    return np.stack([np.full_like(A, h.theta1), A, B, C], -1)


@dataclass
class DesignResult:
    values: dict[str, float]    # the swept parameters of this design
    stable_fraction: float      # fraction of the window's valid configurations with all f_i >= 0
    valid_fraction: float       # fraction of the window where the model is defined
    best_margin: float          # N, max over the window of min_i f_i (> 0: a stable configuration exists)
    error: str = ''             # why the design is invalid ('' when valid)


def sweep_designs(base: FingerParams, ranges: dict[str, Sequence[float]], *, window_n: int = 9,
                  window: Callable[[FingerParams, int], np.ndarray] = default_window,
                  progress: Callable[[int, int], None] | None = None) -> list[DesignResult]:
    """Evaluate every combination of ``ranges`` (parameter -> values, SI) over a configuration window."""
    names = list(ranges)
    combos: Iterable[tuple[float, ...]] = list(itertools.product(*(ranges[k] for k in names)))
    out: list[DesignResult] = []
    total = len(combos)
    for i, combo in enumerate(combos):
        values = dict(zip(names, map(float, combo)))
        try:
            p = base.with_(**values)
        except ParameterError as exc:
            out.append(DesignResult(values, 0.0, 0.0, float('nan'), str(exc)))
        else:
            c = evaluate(p, window(p, window_n))
            n_valid = int(c.valid.sum())
            margin = np.where(c.valid, np.min(np.nan_to_num(c.f, nan=-np.inf), -1), -np.inf)
            out.append(DesignResult(values, c.stable_fraction, n_valid / c.valid.size,
                                    float(np.max(margin)) if n_valid else float('nan')))
        if progress:
            progress(i + 1, total)
    return out
