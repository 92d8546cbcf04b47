"""Quasi-static closing of the three fingers on a workpiece (docs/sim.md has the law and assumptions).

Per finger and time step dt, with q its joints (rad):

    C qdot = Q - K (q - q_rest) - J^T f,        Q = f10 g,  g = row 0 of the model's T,
    gap_i(q + qdot dt) >= 0,  f_i >= 0,  f_i gap_i(q + qdot dt) = 0     (i = 1..4, complementarity),

C the joint damping (N m s/rad), K the return springs, J the model's J at the contacts' actual
locations k_i, gap_i the distance from the face of link i to the workpiece. The gap is linearized
over the step (gap_i + J_i qdot dt... with the sign of the force directions), which makes the
contact forces the solution of a 4 x 4 linear complementarity problem, solved exactly by
enumeration. At rest with K = 0 and four contacts closed, J^T f = Q: f = J^-T T^T t, the model's f.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hand_grasp.model import FingerParams, home, kernel, layout
from hand_grasp.model.dualmath import njit
from hand_grasp.model.geometry import block
from hand_grasp.model.kernel import Ang
from hand_grasp.model.limits import joint_limits
from hand_grasp.model.links import lengths, links_from_points

from hand_grasp.hand import N_FINGERS, SPRING_REST_OFFSET, SPRING_STIFFNESS, HandLayout
from .workpiece import Workpiece

N_SAMPLES = 33                # points per link face where the gap is sampled (refined by a parabola)
ACTIVE_GAP = 0.004            # m: contacts closer than this enter the complementarity problem

# finger status (ContactForces.STATUS_*)
OPEN, MOVING, CONTACT, STALLED = 0, 1, 2, 3


@dataclass(frozen=True)
class SimConfig:
    stiffness: tuple[float, float, float, float] = SPRING_STIFFNESS      # N m/rad, theta1, 2, 6, 7
    damping: tuple[float, float, float, float] = (0.002, 0.002, 0.001, 0.0004)  # N m s/rad
    rest_offset: tuple[float, float, float, float] = SPRING_REST_OFFSET  # rad, the springs' free angles - home
    link_thickness: float = 0.008      # m: contact faces at half of it along the force directions
    rest_speed: float = 1e-3           # rad/s: below this a finger in contact is stalled

    def validate(self) -> None:
        for name, lo in (('stiffness', 0.0), ('damping', 1e-9)):
            v = getattr(self, name)
            if len(v) != 4 or not all(math.isfinite(x) and x >= lo for x in v):
                raise ValueError(f"parameter 'sim.{name}': 4 finite values >= {lo:g} (got {list(v)})")
        if len(self.rest_offset) != 4 or not all(math.isfinite(x) for x in self.rest_offset):
            raise ValueError(f"parameter 'sim.rest_offset': 4 finite values in rad (got {list(self.rest_offset)})")
        if not (math.isfinite(self.link_thickness) and self.link_thickness >= 0):
            raise ValueError(f"parameter 'sim.link_thickness': must be >= 0 m (got {self.link_thickness!r})")


@njit(cache=True)
def solve_lcp(A, b, active, f):
    """min-free LCP w = A f + b >= 0, f >= 0, f.w = 0 over the active entries, by enumeration.

    A (4, 4) symmetric positive semi-definite, b (4,); f (4,) output (0 off the active set).
    Returns False when no subset gives a solution (degenerate A), f then holds the best found.
    """
    idx = np.zeros(4, np.int64)
    n = 0
    for i in range(4):
        f[i] = 0.0
        if active[i]:
            idx[n] = i
            n += 1
    best = 1e300
    fbest = np.zeros(4)
    for mask in range(1 << n):
        m = 0
        sel = np.zeros(4, np.int64)
        for j in range(n):
            if mask >> j & 1:
                sel[m] = idx[j]
                m += 1
        # solve A[sel, sel] x = -b[sel] by Gaussian elimination with partial pivoting
        M = np.zeros((4, 5))
        for r in range(m):
            for c in range(m):
                M[r, c] = A[sel[r], sel[c]]
            M[r, m] = -b[sel[r]]
        ok = True
        for c in range(m):
            piv = c
            for r in range(c + 1, m):
                if abs(M[r, c]) > abs(M[piv, c]):
                    piv = r
            if abs(M[piv, c]) < 1e-18:
                ok = False
                break
            if piv != c:
                for k in range(m + 1):
                    M[c, k], M[piv, k] = M[piv, k], M[c, k]
            for r in range(m):
                if r != c:
                    fac = M[r, c] / M[c, c]
                    for k in range(c, m + 1):
                        M[r, k] -= fac * M[c, k]
        if not ok:
            continue
        x = np.zeros(4)
        for r in range(m):
            x[sel[r]] = M[r, m] / M[r, r]
        # violation of the complementarity conditions
        viol = 0.0
        for i in range(4):
            if not active[i]:
                continue
            if x[i] < 0.0:
                viol += -x[i]
            w = b[i]
            for k in range(4):
                w += A[i, k] * x[k]
            if w < 0.0:
                viol += -w * 1e3
        if viol < best:
            best = viol
            fbest[:] = x
            if viol <= 1e-12:
                break
    f[:] = fbest
    return best <= 1e-9


@njit(cache=True)
def _face_samples(base, d, n, L, half, G, R, out):
    """Points of each link face's centre line in the hand frame: out (3, 4, S, 3)."""
    S = out.shape[2]
    for f in range(out.shape[0]):
        for k in range(4):
            for s in range(S):
                t = L[k] * s / (S - 1)
                for a in range(3):
                    acc = G[f, a]
                    for b in range(3):
                        pb = base[f, k, b, 0] + t * d[f, k, b, 0] + half * n[f, k, b]
                        acc += R[f, a, b] * pb
                    out[f, k, s, a] = acc


@njit(cache=True)
def _closest(base, d, n, L, half, G, R, sdf, k_nominal, k_out, point, nominal, normal, J):
    """Contact location k (parabola through the sampled minimum), points, normals and J rows there."""
    S = sdf.shape[2]
    for f in range(sdf.shape[0]):
        for k in range(4):
            j = 0
            for s in range(1, S):
                if sdf[f, k, s] < sdf[f, k, j]:
                    j = s
            frac = j / (S - 1)
            if 0 < j < S - 1:
                y0, y1, y2 = sdf[f, k, j - 1], sdf[f, k, j], sdf[f, k, j + 1]
                den = y0 - 2.0 * y1 + y2
                off = 0.5 * (y0 - y2) / den if den > 0.0 and math.isfinite(den) else 0.0
                off = min(1.0, max(-1.0, off))
                frac = min(1.0, max(0.0, (j + off) / (S - 1)))
            kk = frac * L[k]
            k_out[f, k] = kk
            for a in range(3):
                acc_p = G[f, a]
                acc_n = G[f, a]
                acc_v = 0.0
                for b in range(3):
                    fb = base[f, k, b, 0] + kk * d[f, k, b, 0] + half * n[f, k, b]
                    nb = base[f, k, b, 0] + k_nominal[k] * d[f, k, b, 0] + half * n[f, k, b]
                    acc_p += R[f, a, b] * fb
                    acc_n += R[f, a, b] * nb
                    acc_v += R[f, a, b] * n[f, k, b]
                point[f, k, a] = acc_p
                nominal[f, k, a] = acc_n
                normal[f, k, a] = acc_v
            for c in range(4):          # J[k, c] = n . d(base + kk dir)/dq_c
                acc = 0.0
                for b in range(3):
                    acc += n[f, k, b] * (base[f, k, b, 1 + c] + kk * d[f, k, b, 1 + c])
                J[f, k, c] = acc


@dataclass
class HandState:
    """Published state of the hand (hand frame H, SI)."""

    t: float                          # s, simulated time
    q: np.ndarray                     # rad, (3, 4)
    qdot: np.ndarray                  # rad/s, (3, 4)
    d0: np.ndarray                    # m, (3,) actuator lengths
    f10: np.ndarray                   # N, (3,) actuator forces applied
    force: np.ndarray                 # N, (3, 4) contact forces (>= 0)
    in_contact: np.ndarray            # bool, (3, 4)
    position: np.ndarray              # m, (3, 4, 3) contact points (nominal point of the link when open)
    normal: np.ndarray                # unit, (3, 4, 3) direction of the force on the workpiece
    gap: np.ndarray                   # m, (3, 4) distance of each link face to the workpiece (inf: none)
    k: np.ndarray                     # m, (3, 4) contact location along each link
    status: np.ndarray                # (3,) OPEN / MOVING / CONTACT / STALLED
    J: np.ndarray                     # m, (3, 4, 4) J at the contact locations (finger frames)
    dd0: np.ndarray                   # m/rad, (3, 4) dd0/dq, the actuator length's gradient

    @property
    def torque(self) -> np.ndarray:
        """N m, (3, 4): joint torques of the contact forces, J^T f."""
        return np.einsum('fkj,fk->fj', self.J, self.force)

    @property
    def d0dot(self) -> np.ndarray:
        """m/s, (3,): actuator velocity, dd0/dq qdot."""
        return np.einsum('fj,fj->f', self.dd0, self.qdot)


class HandSim:
    """Three fingers of the same parameters on a :class:`HandLayout`, closing on a :class:`Workpiece`."""

    def __init__(self, params: FingerParams, config: SimConfig = SimConfig(), hand: HandLayout = HandLayout(),
                 workpiece: Workpiece = Workpiece()) -> None:
        config.validate()
        hand.validate()
        self.params, self.config, self.hand = params, config, hand
        self.workpiece = workpiece
        self.home = home(params)
        self.limits = joint_limits(params)
        self.G, self.R = hand.bases(params)
        self._lay = layout(params)
        self._block = block(params)
        self._L = lengths(params)
        self._k_nominal = np.array([params.k1, params.k2, params.k3, params.k4])
        self.K = np.asarray(config.stiffness, float)
        self.Cinv = 1.0 / np.asarray(config.damping, float)
        self.q_free = self.home.q + np.asarray(config.rest_offset)       # the springs' free angles (preload)
        self.q_rest = np.clip(self.q_free, self.limits[:, 0], self.limits[:, 1])   # where they hold the open hand
        self.reset()

    # -- state ---------------------------------------------------------------------------------
    def reset(self) -> None:
        """Open the hand at the rest posture and clear the state."""
        self.t = 0.0
        self.q = np.tile(self.q_rest, (N_FINGERS, 1))
        self.qdot = np.zeros((N_FINGERS, 4))
        self.f10 = np.zeros(N_FINGERS)
        self.force = np.zeros((N_FINGERS, 4))
        self._refresh()

    def set_configuration(self, q: np.ndarray) -> None:
        """Place the fingers at q (3, 4) rad (clipped to the joint limits), at rest."""
        self.q = np.clip(np.broadcast_to(np.asarray(q, float), (N_FINGERS, 4)), self.limits[:, 0], self.limits[:, 1])
        self.qdot = np.zeros((N_FINGERS, 4))
        self.force = np.zeros((N_FINGERS, 4))
        self._refresh()

    def set_workpiece(self, wp) -> None:
        """Change the workpiece (anything with an sdf(points) method, e.g. a Workpiece)."""
        self.workpiece = wp
        self.force = np.zeros((N_FINGERS, 4))
        self._refresh()

    # -- geometry of the links in the hand frame -----------------------------------------------------
    def _links(self, q: np.ndarray) -> dict:
        """Contact faces of the 4 links of each finger, their gaps and J at the closest points."""
        pts, ang, _, reason = kernel.run(self._block, q, full=True)      # the model, all three fingers
        ln = links_from_points(self.params, pts)
        base, d, n = ln.base, ln.dir, ln.n
        half = self.config.link_thickness / 2
        samples = np.empty((N_FINGERS, 4, N_SAMPLES, 3))
        _face_samples(base, d, n, self._L, half, self.G, self.R, samples)
        sdf = self.workpiece.sdf(samples)
        k, point, nominal, normal, J = (np.empty((N_FINGERS, 4)), np.empty((N_FINGERS, 4, 3)),
                                        np.empty((N_FINGERS, 4, 3)), np.empty((N_FINGERS, 4, 3)),
                                        np.empty((N_FINGERS, 4, 4)))
        _closest(base, d, n, self._L, half, self.G, self.R, np.ascontiguousarray(sdf), self._k_nominal,
                 k, point, nominal, normal, J)
        gap = np.minimum(self.workpiece.sdf(point), np.min(sdf, -1))
        return dict(gap=gap, k=k, J=J, point=point, normal=normal, nominal=nominal, d0=ang[:, Ang.d0, 0].copy(),
                    dd0=ang[:, Ang.d0, 1:].copy(),
                    g=-self._lay.actuator_sign * ang[:, Ang.d0, 1:], valid=reason == 0)

    # -- stepping ------------------------------------------------------------------------------------
    def step(self, f10: np.ndarray, dt: float) -> HandState:
        """Advance by dt (s) with actuator forces f10 (3,) N >= 0."""
        f10 = np.broadcast_to(np.asarray(f10, float), (N_FINGERS,)).copy()
        lk = self._lk                               # links at the current q (computed by the last step)
        tau = f10[:, None] * lk['g'] + self.spring_torque                                   # (3, 4)
        qdot = np.zeros((N_FINGERS, 4))
        force = np.zeros((N_FINGERS, 4))
        for i in range(N_FINGERS):
            J = lk['J'][i]
            active = lk['gap'][i] < ACTIVE_GAP
            if active.any():
                JC = J * self.Cinv                                   # J C^-1
                A = dt * JC @ J.T
                b = lk['gap'][i] - dt * JC @ tau[i]
                f = np.zeros(4)
                solve_lcp(A, b, active, f)
                force[i] = f
            qdot[i] = self.Cinv * (tau[i] - J.T @ force[i])
        q_new = self.q + dt * qdot
        q_clamped = np.clip(q_new, self.limits[:, 0], self.limits[:, 1])     # joint stops
        self.qdot = (q_clamped - self.q) / dt
        self.q = q_clamped
        self.t += dt
        self.f10 = f10
        self.force = force
        self._refresh()
        return self.state

    @property
    def spring_torque(self) -> np.ndarray:
        """N m, (3, 4): the return springs' torques on the joints, -K (q - q_free)."""
        return -self.K * (self.q - self.q_free)

    def _refresh(self) -> None:
        """Links at the current q (used by the next step) and the state they give."""
        self._lk = self._links(self.q)
        self.state = self._observe(self._lk)

    def _observe(self, lk: dict) -> HandState:
        in_contact = self.force > 0.0
        speed = np.max(np.abs(self.qdot), axis=-1)
        status = np.where(in_contact.any(-1), np.where(speed < self.config.rest_speed, STALLED, CONTACT),
                          np.where((self.f10 > 0) | (speed >= self.config.rest_speed), MOVING, OPEN))
        position = np.where(in_contact[..., None], lk['point'], lk['nominal'])
        return HandState(t=self.t, q=self.q.copy(), qdot=self.qdot.copy(), d0=lk['d0'].copy(), f10=self.f10.copy(),
                         force=self.force.copy(), in_contact=in_contact, position=position, normal=lk['normal'],
                         gap=lk['gap'], k=lk['k'], status=status,
                         J=lk['J'], dd0=lk['dd0'])
