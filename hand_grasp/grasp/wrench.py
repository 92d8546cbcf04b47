"""What the fingers' contact forces do to the workpiece: net wrench, force closure, Ferrari–Canny ε.

The paper's criterion (f = J⁻ᵀ Tᵀ t ≥ 0) is per finger: it says whether each finger pushes on its
contacts, not whether the three fingers together hold the part. This module judges the grasp as a
whole, from the closed contacts of all fingers, in the hand frame:

- ``p`` (k, 3) m: contact points; ``n`` (k, 3): unit normals, the direction of the finger's force on
  the part (FingerContact.normal); ``fn`` (k,) N: normal force magnitudes (FingerContact.normal_force).
- Moments are taken about the centroid ``c`` of the contacts and divided by ``rho`` (m, the largest
  distance of a contact from ``c``), so that a wrench [F, M/rho] is in newtons throughout and the grasp
  matrix is dimensionless (Ferrari & Canny 1992; Murray, Li & Sastry 1994, ch. 5).
- Point contacts with Coulomb friction ``mu``, each cone approximated by a pyramid of ``m`` edges
  e = n + mu (cos a t1 + sin a t2), whose normal component is 1 (the L1 "sum of normal forces ≤ 1"
  grasp wrench space of Ferrari–Canny).

Point contacts carry no torsional friction: two of them never resist the moment about the line
through them, so two-contact grasps are never in force closure in space (they can be in the plane:
:func:`planar_wrenches`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hand_grasp.fingers import nominal_contacts

# scipy.optimize and scipy.spatial (0.3-0.5 s to import) are imported where they are called, not here:
# hand_sim imports this module (nodes/grasp_action -> nodes/stability_monitor -> grasp/judge) and never
# judges a grasp; stability_monitor loads them in its warm-up (nodes/warmup.monitor_paths: a judgement),
# so its first judgement of a held grasp does not import them.

#: friction-pyramid edges per contact (8: the cone's area underestimated by 10 %)
CONE_EDGES = 8


@dataclass(frozen=True)
class GraspQuality:
    """The grasp-level verdict of one set of closed contacts (hand frame, SI)."""

    net_force: np.ndarray       # (3,) N: sum of the normal forces on the part (what a fixture or the arm takes)
    net_moment: np.ndarray      # (3,) N m: their moment about the contacts' centroid
    balanced: bool              # friction within mu can cancel the net wrench (the part is held still)
    force_closure: bool         # the contacts can resist any wrench (ε > 0)
    epsilon: float              # N per N of summed normal force: Ferrari–Canny ε (moments / rho)
    sigma_min: float            # smallest singular value of the grasp matrix (moments / rho), dimensionless
    rho: float                  # m: the moment scale (largest contact distance from the centroid)
    n_contacts: int


def skew(r: np.ndarray) -> np.ndarray:
    """(..., 3, 3) cross-product matrices: skew(r) @ f = r × f."""
    z = np.zeros(r.shape[:-1])
    x, y, w = r[..., 0], r[..., 1], r[..., 2]
    return np.stack([np.stack([z, -w, y], -1), np.stack([w, z, -x], -1), np.stack([-y, x, z], -1)], -2)


def moment_frame(p: np.ndarray) -> tuple[np.ndarray, float]:
    """(centroid c (d,) m, rho m): the reference point and moment scale of contacts ``p`` (k, d)."""
    if len(p) == 0:
        return np.zeros(3), 1.0
    c = p.mean(axis=0)
    rho = float(np.max(np.linalg.norm(p - c, axis=1)))
    return c, (rho if rho > 0.0 else 1.0)


def grasp_matrix(p: np.ndarray, c: np.ndarray, rho: float) -> np.ndarray:
    """G (6, 3k): wrench [F; M/rho] on the part = G @ (contact force vectors (k, 3) flattened)."""
    k = len(p)
    blocks = np.concatenate([np.broadcast_to(np.eye(3), (k, 3, 3)), skew(p - c) / rho], axis=1)   # (k, 6, 3)
    return blocks.transpose(1, 0, 2).reshape(6, 3 * k)


def net_wrench(p: np.ndarray, n: np.ndarray, fn: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(F (3,) N, M (3,) N m about ``c``) of normal forces ``fn`` (k,) along ``n`` (k, 3) at ``p`` (k, 3)."""
    f = fn[:, None] * n
    return f.sum(axis=0), np.cross(p - c, f).sum(axis=0)


def tangents(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors (k, 3) each, orthogonal to the unit normals ``n`` (k, 3) and to each other."""
    helper = np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t1 = np.cross(n, helper)
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    return t1, np.cross(n, t1)


def cone_edges(n: np.ndarray, mu: float, m: int = CONE_EDGES) -> np.ndarray:
    """(k, m, 3) friction-pyramid edges n + mu (cos a t1 + sin a t2), normal component 1."""
    t1, t2 = tangents(n)
    a = 2.0 * np.pi * np.arange(m) / m
    tang = np.cos(a)[None, :, None] * t1[:, None] + np.sin(a)[None, :, None] * t2[:, None]
    return n[:, None, :] + mu * tang


def primitive_wrenches(p: np.ndarray, n: np.ndarray, mu: float, m: int = CONE_EDGES) -> np.ndarray:
    """(k m, 6) wrenches [e; (p - c) × e / rho] of every pyramid edge e (moment_frame's c, rho)."""
    c, rho = moment_frame(p)
    e = cone_edges(n, mu, m)
    mom = np.cross((p - c)[:, None, :], e) / rho
    return np.concatenate([e, mom], axis=-1).reshape(-1, 6)


def planar_wrenches(p: np.ndarray, n: np.ndarray, mu: float) -> np.ndarray:
    """(2k, 3) wrenches [fx, fy, mz/rho] of the two friction-cone edges of planar contacts ``p``, ``n`` (k, 2)."""
    c, rho = moment_frame(p)
    t = np.stack([-n[:, 1], n[:, 0]], axis=1)
    e = np.concatenate([n + mu * t, n - mu * t])                  # (2k, 2)
    r = np.concatenate([p - c, p - c])
    return np.column_stack([e, (r[:, 0] * e[:, 1] - r[:, 1] * e[:, 0]) / rho])


def epsilon(w: np.ndarray) -> float:
    """Ferrari–Canny ε of primitive wrenches ``w`` (N, d): the radius of the largest ball about the
    origin inside their convex hull; 0 when the origin is not strictly inside (no force closure)."""
    d = w.shape[1]
    if len(w) <= d or np.linalg.matrix_rank(w, tol=1e-9) < d:
        return 0.0
    from scipy.spatial import ConvexHull, QhullError
    try:
        hull = ConvexHull(w)
    except QhullError:
        return 0.0
    dist = -hull.equations[:, -1]           # facets: normal . x + offset <= 0 inside, unit normals
    return float(max(dist.min(), 0.0))


def balanced(p: np.ndarray, n: np.ndarray, fn: np.ndarray, mu: float, m: int = CONE_EDGES) -> bool:
    """Whether friction forces within the pyramids (normal components ``fn`` kept) make the contact
    forces' total wrench zero: the part is then held by the fingers alone (linprog feasibility)."""
    k = len(p)
    if k == 0:
        return False
    w = primitive_wrenches(p, n, mu, m)                       # (k m, 6): lambda >= 0 per edge
    rows = np.kron(np.eye(k), np.ones((1, m)))                # sum of a contact's lambdas = its fn
    a_eq = np.vstack([w.T, rows])
    b_eq = np.concatenate([np.zeros(6), fn])
    from scipy.optimize import linprog
    res = linprog(np.zeros(k * m), A_eq=a_eq, b_eq=b_eq, bounds=(0, None), method='highs')
    return bool(res.status == 0)


def grasp_quality(p: np.ndarray, n: np.ndarray, fn: np.ndarray, mu: float, m: int = CONE_EDGES) -> GraspQuality:
    """The verdict of the closed contacts ``p``, ``n`` (k, 3), ``fn`` (k,) N with friction ``mu``."""
    p, n, fn = np.asarray(p, float).reshape(-1, 3), np.asarray(n, float).reshape(-1, 3), np.asarray(fn, float)
    c, rho = moment_frame(p)
    force, moment = net_wrench(p, n, fn, c)
    if len(p) == 0:
        return GraspQuality(force, moment, False, False, 0.0, 0.0, rho, 0)
    eps = epsilon(primitive_wrenches(p, n, mu, m))
    sigma = float(np.linalg.svd(grasp_matrix(p, c, rho), compute_uv=False)[-1]) if len(p) >= 2 else 0.0
    return GraspQuality(force, moment, balanced(p, n, fn, mu, m), eps > 0.0, eps, sigma, rho, len(p))


def hand_grasp_quality(p, hand, q: np.ndarray, closed: np.ndarray, f: np.ndarray, mu: float,
                       positions: np.ndarray | None = None, m: int = CONE_EDGES) -> GraspQuality:
    """The grasp of the three fingers of design ``p`` on ``hand`` at q (3, 4) rad: the contacts
    ``closed`` (3, 4) bool with normal forces ``f`` (3, 4) N (negative ones count as 0: a finger
    cannot pull), at ``positions`` (3, 4, 3) m in the hand frame where measured, else the model's
    nominal contact points; the model's force directions (hand_grasp.fingers.nominal_contacts)."""
    s, n = nominal_contacts(p, hand, q)
    if positions is not None:
        s = np.asarray(positions, float).reshape(3, 4, 3)
    closed = np.asarray(closed, bool)
    return grasp_quality(s[closed], n[closed], np.maximum(np.asarray(f, float)[closed], 0.0), mu, m)
