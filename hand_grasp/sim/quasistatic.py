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
from dataclasses import dataclass, field

import numpy as np

from hand_grasp.model import FingerParams, geometry, home, layout
from hand_grasp.model.kernel import njit
from hand_grasp.model.limits import joint_limits

from .hand import N_FINGERS, HandLayout
from .workpiece import Workpiece

# Links carrying the contacts S1..S4: (base point, far point or direction, length attribute)
N_SAMPLES = 33                # points per link face where the gap is sampled (refined by a parabola)
ACTIVE_GAP = 0.004            # m: contacts closer than this enter the complementarity problem

# finger status (ContactForces.STATUS_*)
OPEN, MOVING, CONTACT, STALLED = 0, 1, 2, 3


@dataclass(frozen=True)
class SimConfig:
    stiffness: tuple[float, float, float, float] = (0.02, 0.3, 0.003, 0.003)   # N m/rad, theta1, 2, 6, 7
    damping: tuple[float, float, float, float] = (0.004, 0.004, 0.002, 0.002)  # N m s/rad
    rest_offset: tuple[float, float, float, float] = (-0.4, 0.0, 0.0, 0.0)    # rad, rest posture - home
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
        self.G, self.R = hand.bases()
        self._lay = layout(params)
        self.K = np.asarray(config.stiffness, float)
        self.Cinv = 1.0 / np.asarray(config.damping, float)
        self.q_rest = np.clip(self.home.q + np.asarray(config.rest_offset), self.limits[:, 0], self.limits[:, 1])
        self.reset()

    # -- state ---------------------------------------------------------------------------------
    def reset(self) -> None:
        """Open the hand at the rest posture and clear the state."""
        self.t = 0.0
        self.q = np.tile(self.q_rest, (N_FINGERS, 1))
        self.qdot = np.zeros((N_FINGERS, 4))
        self.f10 = np.zeros(N_FINGERS)
        self.force = np.zeros((N_FINGERS, 4))
        self._lk = self._links(self.q)
        self.state = self._observe(self._lk)

    def set_configuration(self, q: np.ndarray) -> None:
        """Place the fingers at q (3, 4) rad (clipped to the joint limits), at rest."""
        self.q = np.clip(np.broadcast_to(np.asarray(q, float), (N_FINGERS, 4)), self.limits[:, 0], self.limits[:, 1])
        self.qdot = np.zeros((N_FINGERS, 4))
        self.force = np.zeros((N_FINGERS, 4))
        self._lk = self._links(self.q)
        self.state = self._observe(self._lk)

    def set_workpiece(self, wp) -> None:
        """Change the workpiece (anything with an sdf(points) method, e.g. a Workpiece)."""
        self.workpiece = wp
        self.force = np.zeros((N_FINGERS, 4))
        self._lk = self._links(self.q)
        self.state = self._observe(self._lk)

    # -- geometry of the links in the hand frame -----------------------------------------------------
    def _links(self, q: np.ndarray) -> dict:
        """Contact faces of the 4 links of each finger, their gaps and J at the closest points."""
        p = self.params
        g = geometry(p, q)                                    # (3,) fingers at once
        L = np.array([p.l1, p.l1, p.l2, p.l3])
        base = np.stack([g.O2.value(), g.O5.value(), g.O6.value(), g.O7.value()], 1)          # (3, 4, 3)
        base_j = np.stack([g.O2.jac(), g.O5.jac(), g.O6.jac(), g.O7.jac()], 1)                 # (3, 4, 3, 4)
        dirs = np.stack([(g.O3.value() - g.O2.value()) / p.l1, (g.O4.value() - g.O5.value()) / p.l1,
                         (g.O7.value() - g.O6.value()) / p.l2, g.d7.value()], 1)
        dirs_j = np.stack([(g.O3.jac() - g.O2.jac()) / p.l1, (g.O4.jac() - g.O5.jac()) / p.l1,
                           (g.O7.jac() - g.O6.jac()) / p.l2, g.d7.jac()], 1)
        n = np.stack([x.value() for x in g.n], 1)                                             # (3, 4, 3)
        half = self.config.link_thickness / 2
        s = np.linspace(0.0, 1.0, N_SAMPLES)
        pts_f = base[:, :, None] + (s[:, None] * L[:, None, None])[None] * dirs[:, :, None] + half * n[:, :, None]
        pts_h = self.G[:, None, None] + np.einsum('fij,fksj->fksi', self.R, pts_f)             # (3, 4, S, 3)
        sdf = self.workpiece.sdf(pts_h)                                                       # (3, 4, S)
        j = np.argmin(sdf, -1)
        # parabolic refinement of the minimum between the neighbouring samples
        jj = np.clip(j, 1, N_SAMPLES - 2)
        y0, y1, y2 = (np.take_along_axis(sdf, (jj + d)[..., None], -1)[..., 0] for d in (-1, 0, 1))
        with np.errstate(invalid='ignore', divide='ignore'):
            den = y0 - 2 * y1 + y2
            off = np.where(np.isfinite(den) & (den > 0), 0.5 * (y0 - y2) / den, 0.0)
        off = np.clip(off, -1.0, 1.0)
        frac = np.clip((jj + off) / (N_SAMPLES - 1), 0.0, 1.0)
        frac = np.where((j == 0) | (j == N_SAMPLES - 1), j / (N_SAMPLES - 1), frac)
        k = frac * L                                                                           # (3, 4)
        point_f = base + k[..., None] * dirs + half * n
        point_h = self.G[:, None] + np.einsum('fij,fkj->fki', self.R, point_f)
        gap = self.workpiece.sdf(point_h)
        gap = np.minimum(gap, np.min(sdf, -1))
        Sj = base_j + k[..., None, None] * dirs_j                                              # (3, 4, 3, 4)
        J = np.einsum('fki,fkij->fkj', n, Sj)                                                  # (3, 4, 4)
        normal_h = np.einsum('fij,fkj->fki', self.R, n)
        nominal_k = np.array([p.k1, p.k2, p.k3, p.k4])
        nominal_h = self.G[:, None] + np.einsum('fij,fkj->fki', self.R, base + nominal_k[:, None] * dirs + half * n)
        return dict(gap=gap, k=k, J=J, point=point_h, normal=normal_h, nominal=nominal_h, d0=g.d0.v,
                    g=-self._lay.actuator_sign * g.d0.d, valid=g.reason == 0)

    # -- stepping ------------------------------------------------------------------------------------
    def step(self, f10: np.ndarray, dt: float) -> HandState:
        """Advance by dt (s) with actuator forces f10 (3,) N >= 0."""
        f10 = np.broadcast_to(np.asarray(f10, float), (N_FINGERS,)).copy()
        lk = self._lk                               # links at the current q (computed by the last step)
        tau = f10[:, None] * lk['g'] - self.K * (self.q - self.q_rest)                       # (3, 4)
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
        self._lk = self._links(self.q)
        self.state = self._observe(self._lk)
        return self.state

    def _observe(self, lk: dict) -> HandState:
        in_contact = self.force > 0.0
        speed = np.max(np.abs(self.qdot), axis=-1)
        status = np.where(in_contact.any(-1), np.where(speed < self.config.rest_speed, STALLED, CONTACT),
                          np.where((self.f10 > 0) | (speed >= self.config.rest_speed), MOVING, OPEN))
        position = np.where(in_contact[..., None], lk['point'], lk['nominal'])
        return HandState(t=self.t, q=self.q.copy(), qdot=self.qdot.copy(), d0=lk['d0'].copy(), f10=self.f10.copy(),
                         force=self.force.copy(), in_contact=in_contact, position=position, normal=lk['normal'],
                         gap=lk['gap'], k=lk['k'], status=status)
