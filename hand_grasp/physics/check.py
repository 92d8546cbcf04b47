"""The paper's criterion against MuJoCo (docs/physics.md): one finger alone, springs, stops and
gravity off as in the paper.

* (a) equilibrium: the generalized force of f10 on the actuator (MuJoCo's actuator moment) and of
  the criterion's forces -f_i n_i at S1..S4 (the workpiece's reactions, through ``mj_jacSite``),
  projected on the null space of MuJoCo's equality-constraint Jacobian, vanishes;
* (b) forces: four fixed, frictionless pins touch the contact capsules at S_i along n_i; MuJoCo's
  contact normal forces at rest (qvel = 0) against f;
* (c) ejection: from there the finger moves under f10; the contacts whose gap opens are the ones
  that separated. The criterion says a contact must separate exactly where some f_i < 0.
"""
from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from hand_grasp.model import FingerParams, evaluate, geometry

from .mjcf import MjcfOptions, finger_mjcf
from .pose import close_loops, equality_jacobian, set_configuration

PIN_RADIUS = 0.002          # m
PIN_PRESS = 1e-9            # m, how far each pin starts inside its capsule (so that the contact is active)
SEPARATION_GAP = 1e-5       # m, a contact whose gap exceeds this has separated
STOP_GAP = 1e-4             # m, the ejection run stops once a gap exceeds this
EJECTION_TIME = 0.1         # s, the longest run from the pins
REST_STEPS = 20             # steps run before the finger may be found at rest
REST_SPEED = 1e-6           # rad/s (m/s on the slide): at rest below this on every joint
NULL_RTOL = 1e-9            # singular values below this times the largest span the null space
#: the paper's setting: no springs, no stops, no gravity; hand_sim's damping and link thickness kept
CHECK_OPTIONS = MjcfOptions(springs=False, limits=False, gravity=False)


def null_space(A: np.ndarray, rtol: float = NULL_RTOL) -> np.ndarray:
    """(n, k) orthonormal basis of the null space of A (m, n), by SVD."""
    _, s, vt = np.linalg.svd(A)
    rank = int(np.sum(s > rtol * (s[0] if len(s) else 1.0)))
    return vt[rank:].T


def actuator_moment(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """(nu, nv): MuJoCo's actuator moment arms (dense), after mj_forward."""
    M = np.zeros((model.nu, model.nv))
    mujoco.mju_sparse2dense(M, data.actuator_moment, data.moment_rownnz, data.moment_rowadr, data.moment_colind)
    return M


def contact_wrench(model: mujoco.MjModel, data: mujoco.MjData, p: FingerParams, q: np.ndarray,
                   f: np.ndarray, prefix: str = '') -> np.ndarray:
    """(nv,) generalized force of the workpiece's reactions -f_i n_i (N) at the sites S_i."""
    g = geometry(p, np.asarray(q, float))
    tau = np.zeros(model.nv)
    jac = np.zeros((3, model.nv))
    for k in range(4):
        mujoco.mj_jacSite(model, data, jac, None, model.site(f'{prefix}finger_1_S{k + 1}').id)
        tau -= jac.T @ (f[k] * np.asarray(g.n[k].value(), float))
    return tau


@dataclass
class Equilibrium:
    """The virtual-work balance at one configuration."""

    residual: float       # |N^T (tau_act + tau_c)| / |N^T tau_act|
    violation: float      # m, the loops' largest violation
    nullity: int          # dimension of the constraint null space (4 joints + the two rods' idle spins)


class FingerRig:
    """One finger in MuJoCo with four pins, for (a), (b) and (c) at any configuration."""

    def __init__(self, p: FingerParams, mjcf_params: FingerParams | None = None,
                 opt: MjcfOptions = CHECK_OPTIONS) -> None:
        """``mjcf_params``: the design the MJCF is built from (None: p; another: a planted error)."""
        self.p, self.opt = p, opt
        pins = [(np.zeros(3) + 1.0 + k, PIN_RADIUS) for k in range(4)]      # placed per configuration
        self.model = mujoco.MjModel.from_xml_string(finger_mjcf(mjcf_params or p, opt, pins))
        self.data = mujoco.MjData(self.model)
        self.pins = [self.model.geom(f'pin_S{k}').id for k in range(1, 5)]
        links = ('alpha_a', 'alpha_b', 'intermediate', 'distal')
        self.links = [self.model.geom(f'finger_1_{b}_contact').id for b in links]
        self.theta_dofs = np.array([self.model.joint(f'finger_1_{j}').dofadr[0]
                                    for j in ('theta1', 'theta2', 'theta6', 'theta7')])

    def pose(self, q: np.ndarray) -> float:
        """Set q (4,) rad and close the loops with the theta joints held; the violation (m)."""
        set_configuration(self.model, self.data, self.p, q)
        return close_loops(self.model, self.data, self.theta_dofs)

    def equilibrium(self, q: np.ndarray, f: np.ndarray, f10: float) -> Equilibrium:
        """(a) at q (4,) rad for the criterion's f (4,) N and the actuator force f10 (N)."""
        viol = self.pose(q)
        N = null_space(equality_jacobian(self.model, self.data))
        tau_a = f10 * actuator_moment(self.model, self.data)[0]
        tau = tau_a + contact_wrench(self.model, self.data, self.p, q, f)
        return Equilibrium(float(np.linalg.norm(N.T @ tau) / np.linalg.norm(N.T @ tau_a)), viol, N.shape[1])

    def place_pins(self, q: np.ndarray) -> None:
        """Pin k touching contact capsule k at S_k, its centre along n_k (the configuration is set)."""
        g = geometry(self.p, np.asarray(q, float))
        h = self.opt.sim.link_thickness / 2
        for k, gid in enumerate(self.pins):
            n = np.asarray(g.n[k].value(), float)
            self.model.geom_pos[gid] = np.asarray(g.S[k].value(), float) + (h + PIN_RADIUS - PIN_PRESS) * n

    def press(self, q: np.ndarray, f10: float) -> None:
        """The finger at q (4,) rad against its four pins, at rest (qvel = 0), under f10 (N)."""
        self.pose(q)
        self.place_pins(q)
        self.data.ctrl[0] = f10
        self.data.time = 0.0
        mujoco.mj_forward(self.model, self.data)

    def contact_forces(self) -> np.ndarray:
        """(4,) N: MuJoCo's normal force of each pin on its contact link (0 where not touching)."""
        out = np.zeros(4)
        wrench = np.zeros(6)
        for c in range(self.data.ncon):
            con = self.data.contact[c]
            for k in range(4):
                if {con.geom1, con.geom2} == {self.pins[k], self.links[k]}:
                    mujoco.mj_contactForce(self.model, self.data, c, wrench)
                    out[k] += wrench[0]
        return out

    def gaps(self) -> np.ndarray:
        """(4,) m: the distance between each pin and its capsule (negative: penetration)."""
        ft = np.zeros(6)
        return np.array([mujoco.mj_geomDistance(self.model, self.data, a, b, 0.01, ft)
                         for a, b in zip(self.pins, self.links)])

    def run(self, q: np.ndarray, f10: float) -> tuple[np.ndarray, np.ndarray, float]:
        """(b) and (c): from rest against the pins at q under f10, step until the finger is at rest
        again (every |qvel| < REST_SPEED) or a gap opens beyond STOP_GAP, for EJECTION_TIME at most.
        Returns (the pins' normal forces at the end (4,) N, the contacts that separated (bool, 4),
        the time run, s)."""
        self.press(q, f10)
        g0 = self.gaps()
        steps = int(round(EJECTION_TIME / self.model.opt.timestep))
        for i in range(steps):
            mujoco.mj_step(self.model, self.data)
            if np.max(self.gaps() - g0) > STOP_GAP:
                break
            if i >= REST_STEPS and np.max(np.abs(self.data.qvel)) < REST_SPEED:
                break
        mujoco.mj_forward(self.model, self.data)
        return self.contact_forces(), self.gaps() - g0 > SEPARATION_GAP, float(self.data.time)


@dataclass
class CheckRow:
    """One configuration of the physics check (rad, N)."""

    q: np.ndarray
    f10: float
    f: np.ndarray
    mj_f: np.ndarray
    residual: float
    separated: np.ndarray
    agree: bool
    violation: float


def check_configurations(p: FingerParams, q: np.ndarray, f10: np.ndarray,
                         rig: FingerRig | None = None) -> list[CheckRow | None]:
    """(a), (b), (c) over configurations q (N, 4) rad with f10 (N,) N: one row per configuration,
    None where the criterion is undefined (a reason is set, f is NaN)."""
    rig = rig or FingerRig(p)
    rows = []
    for qi, fi in zip(np.asarray(q, float), np.asarray(f10, float)):
        c = evaluate(p, qi, fi)
        if not bool(c.valid):
            rows.append(None)
            continue
        eq = rig.equilibrium(qi, c.f, fi)
        mj_f, sep, _ = rig.run(qi, fi)
        unstable = bool(np.any(c.f < 0.0))
        rows.append(CheckRow(qi, float(fi), np.asarray(c.f, float), mj_f, eq.residual, sep,
                             unstable == bool(sep.any()), eq.violation))
    return rows


def random_configurations(p: FingerParams, n: int, seed: int = 0, f10: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """n configurations uniform in the joint limits (model/limits.py), rad, and f10 (N,) N."""
    from hand_grasp.model.limits import joint_limits
    lim = joint_limits(p)
    u = np.random.default_rng(seed).random((n, 4))
    return lim[:, 0] + u * (lim[:, 1] - lim[:, 0]), np.full(n, float(f10))
