"""Sweeps of the criterion over configuration grids and over designs (vectorized over configurations)."""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Callable, Iterable, Sequence

import numpy as np

from .criterion import Criterion, evaluate
from .geometry import home
from .params import FingerParams, ParameterError


@dataclass
class StabilityMap:
    """The criterion over a (theta2, theta6) grid at fixed theta1, theta7 (the paper's Fig. F1)."""

    theta2: np.ndarray      # rad, shape (n2,)
    theta6: np.ndarray      # rad, shape (n6,)
    theta1: float
    theta7: float
    f10: float
    crit: Criterion         # arrays of shape (n2, n6, ...)

    @property
    def stable_fraction(self) -> float:
        """Fraction of the valid points where all f_i >= 0 (0 when none is valid)."""
        return self.crit.stable_fraction


def stability_map(p: FingerParams, theta2: np.ndarray, theta6: np.ndarray, *, theta1: float | None = None,
                  theta7: float | None = None, f10: float | None = None) -> StabilityMap:
    h = home(p)
    t1 = h.theta1 if theta1 is None else float(theta1)
    t7 = h.theta7 if theta7 is None else float(theta7)
    f = p.f10 if f10 is None else float(f10)
    T2, T6 = np.meshgrid(np.asarray(theta2, float), np.asarray(theta6, float), indexing='ij')
    q = np.stack([np.full_like(T2, t1), T2, T6, np.full_like(T2, t7)], -1)
    return StabilityMap(np.asarray(theta2, float), np.asarray(theta6, float), t1, t7, f, evaluate(p, q, f))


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
