"""The study's picture: score against the two most influential parameters, and the best design's
grasps (top and side views of the three fingers on each part, closed contacts marked)."""
from __future__ import annotations

import math
import textwrap
from pathlib import Path
from typing import Sequence

import numpy as np

from hand_grasp.hand import HandLayout
from hand_grasp.model import FingerParams, geometry
from hand_grasp.model.params import unit

from .grasp import PartResult
from .parts import Part
from .score import DesignResult


def influence(results: Sequence[DesignResult], names: Sequence[str]) -> dict[str, float]:
    """|Spearman rank correlation| of the score with each parameter over the valid designs (0 when the
    score or the parameter does not vary)."""
    ok = [r for r in results if not r.error]
    s = np.array([r.score for r in ok])
    out = {}
    for n in names:
        x = np.array([r.values[n] for r in ok])
        if len(ok) < 3 or np.ptp(s) == 0 or np.ptp(x) == 0:
            out[n] = 0.0
            continue
        c = np.corrcoef(_ranks(x), _ranks(s))[0, 1]
        out[n] = 0.0 if not math.isfinite(c) else abs(float(c))
    return out


def _ranks(v: np.ndarray) -> np.ndarray:
    """Average ranks (ties share their mean rank)."""
    order = np.argsort(v, kind='stable')
    ranks = np.empty(len(v))
    ranks[order] = np.arange(len(v), dtype=float)
    for u in np.unique(v):
        m = v == u
        ranks[m] = ranks[m].mean()
    return ranks


def finger_polylines(p: FingerParams, hand: HandLayout, q: np.ndarray) -> np.ndarray:
    """Hand-frame points O1, O6, O7 and the distal tip (O7 + l3 d7) of the three fingers at q (3, 4):
    shape (3, 4, 3) m."""
    g = geometry(p, q)
    pts = np.stack([g.O1.value(), g.O6.value(), g.O7.value(), g.O7.value() + p.l3 * g.d7.value()], axis=1)
    G, R = hand.bases(p)
    return G[:, None, :] + np.einsum('fab,fkb->fka', R, pts)


def silhouette(part: Part, axes: tuple[int, int], extent: float, n: int = 90) -> tuple[np.ndarray, ...]:
    """The part's outline seen along the remaining axis: grid (X, Y) m of the two ``axes`` and the
    smallest signed distance along the line of sight (contour 0 is the outline)."""
    depth = ({0, 1, 2} - set(axes)).pop()
    u = np.linspace(-extent, extent, n)
    c = np.asarray(part.workpiece.pose[:3])
    X, Y = np.meshgrid(u + c[axes[0]], u + c[axes[1]])
    d = np.linspace(-extent, extent, 40) + c[depth]
    pts = np.zeros((n, n, len(d), 3))
    pts[..., axes[0]] = X[..., None]
    pts[..., axes[1]] = Y[..., None]
    pts[..., depth] = d
    return X, Y, part.workpiece.sdf(pts).min(axis=-1)


def write_png(path: Path, results: Sequence[DesignResult], names: Sequence[str], best: DesignResult | None,
              best_params: FingerParams | None, grasps: Sequence[PartResult], parts: Sequence[Part],
              hand: HandLayout, title: str = '') -> None:
    """Score map (two most influential parameters, colour = score, best and base marked) and the best
    design's grasp on each part."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    infl = influence(results, names)
    top = sorted(names, key=lambda n: -infl[n])[:2]
    n_parts = len(grasps)
    cols = max(2, min(4, n_parts))
    rows = 1 + 2 * math.ceil(n_parts / cols) if n_parts else 1
    fig = plt.figure(figsize=(4.0 * cols, 3.4 + 2.9 * (rows - 1)), dpi=90)
    gs = fig.add_gridspec(rows, cols, height_ratios=[1.25] + [1.0] * (rows - 1))
    ax = fig.add_subplot(gs[0, :2])
    ok = [r for r in results if not r.error]
    bad = [r for r in results if r.error]
    if len(top) == 2:
        sc = ax.scatter([r.values[top[0]] for r in ok], [r.values[top[1]] for r in ok], c=[r.score for r in ok],
                        cmap='viridis', vmin=0, vmax=1, s=30, edgecolors='k', linewidths=0.3)
        if bad:
            ax.scatter([r.values[top[0]] for r in bad], [r.values[top[1]] for r in bad], marker='x', c='r', s=20,
                       label='invalid design')
        if best is not None:
            ax.scatter([best.values[top[0]]], [best.values[top[1]]], marker='*', s=250, facecolors='none',
                       edgecolors='r', label='best')
        ax.set_ylabel(f'{top[1]} ({unit(top[1])}), |rank corr.| {infl[top[1]]:.2f}')
    else:
        sc = ax.scatter([r.values[top[0]] for r in ok], [r.score for r in ok], c=[r.score for r in ok],
                        cmap='viridis', vmin=0, vmax=1, s=30)
        ax.set_ylabel('score')
    fig.colorbar(sc, ax=ax, label='score (weighted fraction grasped)')
    ax.set_xlabel(f'{top[0]} ({unit(top[0])}), |rank corr.| {infl[top[0]]:.2f}')
    ax.set_title(title or f'{len(results)} designs')
    if best is not None or bad:
        ax.legend(fontsize=7, loc='best')
    _best_text(fig.add_subplot(gs[0, 2:]), best)
    if best_params is not None:
        for j, (res, part) in enumerate(zip(grasps, parts)):
            _grasp_panels(fig, gs, 1 + 2 * (j // cols), j % cols, best_params, hand, res, part)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _best_text(ax2, best: DesignResult | None) -> None:
    """The best design's score, values and parts grasped, as text on ``ax2``."""
    ax2.axis('off')
    if best is not None:
        grasped = textwrap.wrap(', '.join(best.grasped) or 'none', 60)
        text = [f'best design {best.design_id}: score {best.score:.3f}, margin {best.margin:.4g} N',
                *(f'  {k} = {v:.6g}' for k, v in best.values.items()),
                f'grasped ({best.parts_grasped}):', *(f'  {ln}' for ln in grasped)]
        ax2.text(0.0, 1.0, '\n'.join(text), va='top', family='monospace', fontsize=8)


def _grasp_panels(fig, gs, r0: int, c0: int, params: FingerParams, hand: HandLayout, res: PartResult,
                  part: Part) -> None:
    """The grasp ``res`` of ``part`` seen from above (x_H, y_H) at gs[r0, c0] and from the side (x_H,
    z_H) below it: the part's silhouette, the fingers, the closed contacts (mm)."""
    lines = finger_polylines(params, hand, res.q)
    ext = 0.5 * max(0.12, 2.2 * max(part.workpiece.size))
    for row, (axes, lab) in enumerate((((0, 1), ('x_H', 'y_H')), ((0, 2), ('x_H', 'z_H')))):
        a = fig.add_subplot(gs[r0 + row, c0])
        X, Y, D = silhouette(part, axes, ext)
        a.contourf(X * 1e3, Y * 1e3, D, levels=[-1.0, 0.0], colors=['0.85'])
        a.contour(X * 1e3, Y * 1e3, D, levels=[0.0], colors=['0.4'], linewidths=0.8)
        for i in range(3):
            a.plot(lines[i, :, axes[0]] * 1e3, lines[i, :, axes[1]] * 1e3, '-o', color=f'C{i}', ms=2.5, lw=1.6)
            pts = res.position[i][res.in_contact[i]]
            a.plot(pts[:, axes[0]] * 1e3, pts[:, axes[1]] * 1e3, 'k*', ms=7)
        a.set_aspect('equal')
        a.tick_params(labelsize=6)
        a.set_xlabel(f'{lab[0]} (mm)', fontsize=6)
        a.set_ylabel(f'{lab[1]} (mm)', fontsize=6)
        if row == 0:
            verdict = 'grasped' if res.grasped else 'not grasped'
            m = '' if math.isnan(res.margin) else f', margin {res.margin:.3g} N'
            a.set_title(f'{res.part}: {verdict}{m}\ncontacts {list(res.contacts)}, {res.mode}', fontsize=7)
