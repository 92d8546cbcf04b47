"""The score of a design on a parts family, and the design's identity.

Score of a design = the weighted fraction of the family's parts it grasps (sum of the weights of the
grasped parts / sum of all weights, in [0, 1]); ties are broken by its margin, the smallest f over
the closed contacts of the parts it grasps (N; NaN when it grasps none). An invalid design
(ParameterError) scores 0 with the error recorded.

:func:`evaluate_design` is a pure function of (values, context): the same design gives the same row
whether it is computed in-process or on any Dask worker.
"""
from __future__ import annotations

import hashlib
import math
from dataclasses import asdict, dataclass, field, replace
from typing import Mapping, Sequence

import numpy as np

from hand_grasp.hand import HandLayout
from hand_grasp.model import FingerParams, ParameterError
from hand_grasp.sim.quasistatic import SimConfig

from .grasp import GRASP_METHOD, Closing, PartResult, grasp_part
from .parts import Part


@dataclass(frozen=True)
class StudyContext:
    """Everything a design's score depends on besides its varied parameters (picklable, small)."""

    base: FingerParams
    parts: tuple[Part, ...]
    f10: float                                   # N, holding force
    sim: SimConfig = field(default_factory=SimConfig)
    hand: HandLayout = field(default_factory=HandLayout)
    closing: Closing = field(default_factory=Closing)

    @property
    def weights(self) -> np.ndarray:
        """(P,) the parts' weights."""
        return np.array([p.weight for p in self.parts], float)

    def fingerprint(self) -> str:
        """Hex digest of everything that changes a score (base design, parts, f10, simulator, hand,
        closing, evaluator version): results of another fingerprint are not resumed."""
        text = repr((GRASP_METHOD, sorted(asdict(self.base).items()), self.parts, float(self.f10), self.sim,
                     self.hand, self.closing))
        return hashlib.sha1(text.encode()).hexdigest()


def design_params(values: Mapping[str, float], base: FingerParams) -> FingerParams:
    """The design: ``base`` with ``values`` changed, validated (raises ParameterError)."""
    return base.with_(**{k: float(v) for k, v in values.items()})


def design_id(values: Mapping[str, float], ctx: StudyContext, fingerprint: str | None = None) -> str:
    """A stable name of the design in this study: 6 hex digits of the study's fingerprint, then 10 of
    the full parameter set (the same design has the same id whatever the method or bounds)."""
    fp = fingerprint or ctx.fingerprint()
    p = replace(ctx.base, **{k: float(v) for k, v in values.items()})       # not validated: invalid ones too
    digest = hashlib.sha1((fp + repr(sorted(asdict(p).items()))).encode()).hexdigest()
    return f'{fp[:6]}-{digest[:10]}'


@dataclass
class DesignResult:
    """One design's row of a study (the CSV's columns) and, on request, its grasps."""

    design_id: str
    values: dict[str, float]         # the varied parameters, SI
    score: float                     # weighted fraction of the parts grasped, [0, 1]
    margin: float                    # N, min f over the grasped parts' closed contacts (NaN: none grasped)
    parts_grasped: int               # how many parts are grasped
    grasped: tuple[str, ...] = ()    # their names, family order
    error: str = ''                  # ParameterError of an invalid design ('' when valid)
    parts: tuple[PartResult, ...] = field(default=(), repr=False)   # per part (keep_parts=True only)


def score_table(grasped: np.ndarray, margin: np.ndarray, weights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Scores of D designs on P parts: grasped bool (D, P), margin (D, P) N, weights (P,) > 0.

    Returns score (D,) = weighted fraction grasped and margin (D,) = min margin over the grasped
    parts (NaN where none is grasped).
    """
    grasped = np.asarray(grasped, bool)
    w = np.asarray(weights, float)
    score = grasped.astype(float) @ w / w.sum()
    m = np.where(grasped, np.asarray(margin, float), np.inf)
    best = np.min(m, axis=-1) if m.shape[-1] else np.full(m.shape[:-1], np.inf)
    return score, np.where(np.isfinite(best), best, np.nan)


def rank_key(score: float, margin: float) -> tuple[float, float]:
    """Sort key, larger is better: score, then margin (NaN last)."""
    return float(score), (-math.inf if math.isnan(margin) else float(margin))


def objective(score: float, margin: float, weights: Sequence[float]) -> float:
    """What the optimiser minimises: -(score + tie), the tie-break by margin squeezed below half of
    the smallest step of the score (min weight / total) so that it never outranks one more part."""
    w = np.asarray(weights, float)
    step = float(np.min(w) / np.sum(w))
    tie = -1.0 if math.isnan(margin) else math.tanh(margin / 0.1)        # margin in units of 0.1 N
    return -(float(score) + 0.25 * step * tie)


def evaluate_design(values: Mapping[str, float], ctx: StudyContext, *, keep_parts: bool = False,
                    fingerprint: str | None = None) -> DesignResult:
    """Score one design (``ctx.base`` with ``values``) on every part of ``ctx`` (pure function)."""
    values = {k: float(v) for k, v in values.items()}
    did = design_id(values, ctx, fingerprint)
    try:
        p = design_params(values, ctx.base)
    except ParameterError as exc:
        return DesignResult(did, values, 0.0, math.nan, 0, (), str(exc))
    results = tuple(grasp_part(p, part, f10=ctx.f10, sim_config=ctx.sim, hand=ctx.hand, closing=ctx.closing)
                    for part in ctx.parts)
    g = np.array([[r.grasped for r in results]])
    m = np.array([[r.margin for r in results]])
    score, margin = score_table(g, m, ctx.weights)
    return DesignResult(did, values, float(score[0]), float(margin[0]), int(g.sum()),
                        tuple(r.part for r in results if r.grasped), '', results if keep_parts else ())
