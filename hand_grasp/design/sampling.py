"""Designs of a sweep: a full grid or a Latin hypercube over the spec's bounds (deterministic)."""
from __future__ import annotations

import itertools
import math
from typing import Sequence

import numpy as np

from .spec import Bound


def grid_axes(bounds: Sequence[Bound], budget: int) -> list[np.ndarray]:
    """Points of each axis: the bound's n, else the same count on every axis, the largest with
    n^d <= budget (at least 2)."""
    free = [b for b in bounds if b.n is None]
    fixed = math.prod(b.n for b in bounds if b.n is not None)
    n_free = 2
    if free:
        left = max(1, budget // fixed)
        n_free = max(2, int(math.floor(left ** (1.0 / len(free)) + 1e-9)))
    return [np.linspace(b.lo, b.hi, b.n if b.n is not None else n_free) for b in bounds]


def grid_designs(bounds: Sequence[Bound], budget: int) -> list[dict[str, float]]:
    """Every point of the grid (first parameter slowest), as {name: value} in SI."""
    axes = grid_axes(bounds, budget)
    return [{b.name: float(v) for b, v in zip(bounds, pt)} for pt in itertools.product(*axes)]


def lhs_designs(bounds: Sequence[Bound], budget: int, seed: int) -> list[dict[str, float]]:
    """``budget`` Latin-hypercube designs (scipy.stats.qmc.LatinHypercube with ``seed``)."""
    from scipy.stats import qmc
    u = qmc.LatinHypercube(d=len(bounds), rng=np.random.default_rng(seed)).random(budget)
    lo = np.array([b.lo for b in bounds])
    hi = np.array([b.hi for b in bounds])
    x = qmc.scale(u, lo, hi)
    return [{b.name: float(v) for b, v in zip(bounds, row)} for row in x]
