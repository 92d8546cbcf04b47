"""The hand stepped by MuJoCo, with the step interface of the quasi-static HandSim (no rclpy).

:class:`MujocoHandSim` builds the MJCF of :func:`hand_grasp.physics.hand_mjcf` (every link a body,
the loops closed by ``connect``, the springs, stops and damping of hand_sim's SimConfig) and offers
what hand_sim's node uses of :class:`hand_grasp.sim.quasistatic.HandSim`: ``step(f10, dt)``,
``steps(f10, dt, n)``, ``reset()``, ``set_workpiece(wp)``, ``state`` (a HandState), ``t``,
``params``, ``hand``, ``config``, ``workpiece``. The workpiece is fixed, or free (mass, friction,
gravity in the hand frame). docs/physics.md has the decisions.

State as HandState (hand frame = MuJoCo's world, SI): q, qdot the four theta hinges (the paper's
angles); d0 the actuator slide; force (3, 4) the sum of MuJoCo's normal forces of the contacts of
contact link k with the workpiece; position their force-weighted mean point; normal the direction
of the force on the workpiece; J (3, 4, 4) n_k . dp_k/dtheta of the closed mechanism (null space of
MuJoCo's equality Jacobian), so that ``torque`` = J^T f as today.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from hand_grasp.hand import N_FINGERS, HandLayout
from hand_grasp.model import FingerParams, home
from hand_grasp.model.limits import joint_limits
from hand_grasp.sim.quasistatic import HandState, SimConfig, finger_status
from hand_grasp.sim.workpiece import Workpiece

from .config import PALM_UP, PhysicsConfig  # noqa: F401  (PALM_UP: the engine's users import it here)
from .mjcf import MjcfOptions, THETA_JOINTS, hand_mjcf
from .pose import equality_jacobian, equality_rows, set_configuration

#: the four contact links, in the order of S1..S4
LINKS = ('alpha_a', 'alpha_b', 'intermediate', 'distal')
#: m, mj_geomDistance's search bound for the gaps (beyond: inf)
GAP_MAX = 0.05


@dataclass
class _Index:
    """Addresses in the MuJoCo model of one hand (built once per model)."""

    theta_q: np.ndarray = field(default_factory=lambda: np.zeros((N_FINGERS, 4), int))   # qpos of the thetas
    theta_v: np.ndarray = field(default_factory=lambda: np.zeros((N_FINGERS, 4), int))   # dof of the thetas
    slide_q: np.ndarray = field(default_factory=lambda: np.zeros(N_FINGERS, int))
    slide_v: np.ndarray = field(default_factory=lambda: np.zeros(N_FINGERS, int))
    dofs: list = field(default_factory=list)          # per finger: its dof indices
    eqs: list = field(default_factory=list)           # per finger: its equality ids
    link_geom: np.ndarray = field(default_factory=lambda: np.zeros((N_FINGERS, 4), int))
    link_body: np.ndarray = field(default_factory=lambda: np.zeros((N_FINGERS, 4), int))
    site: np.ndarray = field(default_factory=lambda: np.zeros((N_FINGERS, 4), int))    # S1..S4
    owner: dict = field(default_factory=dict)         # geom id -> (finger, link) of every finger geom
    palm: int = -1
    workpiece_geom: int = -1
    workpiece_body: int = -1


def _index(m: mujoco.MjModel, prefix: str) -> _Index:
    ix = _Index()
    for i in range(N_FINGERS):
        pf = f'{prefix}finger_{i + 1}_'
        for j, name in enumerate(THETA_JOINTS):
            jt = m.joint(pf + name)
            ix.theta_q[i, j], ix.theta_v[i, j] = int(jt.qposadr[0]), int(jt.dofadr[0])
        jt = m.joint(pf + 'actuator')
        ix.slide_q[i], ix.slide_v[i] = int(jt.qposadr[0]), int(jt.dofadr[0])
        jids = [k for k in range(m.njnt) if m.joint(k).name.startswith(pf)]
        ix.dofs.append(np.array(sorted(d for k in jids for d in range(
            int(m.jnt_dofadr[k]), int(m.jnt_dofadr[k]) + {0: 6, 1: 3, 2: 1, 3: 1}[int(m.jnt_type[k])]))))
        ix.eqs.append({k for k in range(m.neq) if m.equality(k).name.startswith(pf)})
        for k, link in enumerate(LINKS):
            ix.link_geom[i, k] = m.geom(f'{pf}{link}_contact').id
            ix.link_body[i, k] = m.body(pf + link).id
            ix.site[i, k] = m.site(f'{pf}S{k + 1}').id
        for g in range(m.ngeom):
            if m.geom(g).name.startswith(pf):
                ix.owner[g] = (i, -1)
    for i in range(N_FINGERS):
        for k in range(4):
            ix.owner[int(ix.link_geom[i, k])] = (i, k)
    ix.palm = m.geom(prefix + 'palm').id
    if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, 'workpiece') >= 0:
        ix.workpiece_geom = m.geom('workpiece').id
        ix.workpiece_body = int(m.geom_bodyid[ix.workpiece_geom])
    return ix


class MujocoHandSim:
    """Three fingers of the same parameters on a :class:`HandLayout` in MuJoCo, on a workpiece."""

    def __init__(self, params: FingerParams, config: SimConfig = SimConfig(), hand: HandLayout = HandLayout(),
                 workpiece: Workpiece = Workpiece(), physics: PhysicsConfig = PhysicsConfig(), *,
                 joint_prefix: str = '') -> None:
        config.validate()
        hand.validate()
        physics.validate()
        self.params, self.config, self.hand, self.physics = params, config, hand, physics
        self.prefix = joint_prefix
        self.home, self.limits = home(params), joint_limits(params)
        # the open posture of the quasi-static engine (HandSim.q_rest): the springs' free angles, clipped
        self.q_rest = np.clip(self.home.q + np.asarray(config.rest_offset), self.limits[:, 0], self.limits[:, 1])
        self.set_workpiece(workpiece)

    # -- model and state -------------------------------------------------------------------------
    @property
    def workpiece(self) -> Workpiece:
        """The workpiece at its current pose (a free one moves; hand frame, m, rad)."""
        wp = self._workpiece
        if not self.physics.free or self.ix.workpiece_body < 0:
            return wp
        b = self.ix.workpiece_body
        R = self.data.xmat[b].reshape(3, 3)
        rpy = (math.atan2(R[2, 1], R[2, 2]), -math.asin(max(-1.0, min(1.0, R[2, 0]))), math.atan2(R[1, 0], R[0, 0]))
        return Workpiece(wp.type, wp.size, (*(float(x) for x in self.data.xpos[b]), *rpy))

    def set_workpiece(self, wp: Workpiece) -> None:
        """Rebuild the model with workpiece ``wp`` and open the hand (a new model: tens of ms to compile)."""
        self._workpiece = wp
        opt = MjcfOptions(sim=self.config, timestep=self.physics.timestep, joint_prefix=self.prefix)
        xml = hand_mjcf(self.params, self.hand, opt, workpiece=wp, free=self.physics.free,
                        mass=self.physics.mass, friction=self.physics.friction)
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        self.ix = _index(self.model, self.prefix)
        self.reset()

    def set_gravity(self, g) -> None:
        """Gravity (3,) m/s^2 in the hand frame from now on (the hand turned, or accelerating: g - a)."""
        self.model.opt.gravity[:] = np.asarray(g, float)

    def reset(self) -> None:
        """Open the hand at the rest posture (every loop closed), the workpiece at its pose, at rest."""
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        self.set_gravity(self.physics.gravity)
        for i in range(N_FINGERS):
            set_configuration(m, d, self.params, self.q_rest, finger=i + 1, hand=self.hand, prefix=self.prefix)
        self.t = 0.0
        self.f10 = np.zeros(N_FINGERS)
        mujoco.mj_forward(m, d)
        self.state = self._observe()

    @property
    def dt_engine(self) -> float:
        """s, MuJoCo's step."""
        return float(self.model.opt.timestep)

    # -- stepping --------------------------------------------------------------------------------
    def steps(self, f10: np.ndarray, dt: float, n: int) -> HandState:
        """Advance n steps of dt (s) with actuator forces f10 (3,) N (or one for all) and observe once."""
        f10 = np.broadcast_to(np.asarray(f10, float), (N_FINGERS,)).copy()
        self.data.ctrl[:N_FINGERS] = f10
        self.f10 = f10
        sub = max(1, int(round(dt / self.dt_engine)))
        for _ in range(n * sub):
            mujoco.mj_step(self.model, self.data)
        self.t += n * dt
        mujoco.mj_forward(self.model, self.data)   # contacts and forces of the final state
        self.state = self._observe()
        return self.state

    def step(self, f10: np.ndarray, dt: float) -> HandState:
        """Advance by dt (s, a whole number of MuJoCo steps) with actuator forces f10 (3,) N >= 0."""
        return self.steps(f10, dt, 1)

    # -- observation -----------------------------------------------------------------------------
    def workpiece_position(self) -> np.ndarray:
        """m, (3,): the workpiece's centre in the hand frame (nan without a workpiece)."""
        if self.ix.workpiece_geom < 0:
            return np.full(3, np.nan)
        return self.data.geom_xpos[self.ix.workpiece_geom].copy()

    def other_contacts(self) -> dict[str, tuple[int, float]]:
        """Contacts the message has no place for: kind -> (number, N of normal force summed):
        finger_finger, finger_palm, workpiece_palm, workpiece_other_links (a finger's visual links
        do not collide; this is its non-contact geoms, kept for completeness)."""
        return dict(self._other)

    def _contacts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Normal force (3, 4) N, force-weighted point (3, 4, 3) m, normal on the workpiece (3, 4, 3)."""
        m, d, ix = self.model, self.data, self.ix
        force, point, normal = np.zeros((N_FINGERS, 4)), np.zeros((N_FINGERS, 4, 3)), np.zeros((N_FINGERS, 4, 3))
        other = {'finger_finger': [0, 0.0], 'finger_palm': [0, 0.0], 'workpiece_palm': [0, 0.0]}
        out = np.zeros(6)
        for c in range(d.ncon):
            con = d.contact[c]
            g1, g2 = int(con.geom1), int(con.geom2)
            mujoco.mj_contactForce(m, d, c, out)
            fn = float(out[0])
            wp1, wp2 = g1 == ix.workpiece_geom, g2 == ix.workpiece_geom
            if (wp1 or wp2) and (g2 if wp1 else g1) in ix.owner:
                i, k = ix.owner[g2 if wp1 else g1]
                if k < 0:
                    continue
                sign = -1.0 if wp1 else 1.0              # frame x: from geom1 to geom2
                force[i, k] += fn
                point[i, k] += fn * np.asarray(con.pos)
                normal[i, k] += fn * sign * np.asarray(con.frame[:3])
            else:
                kind = ('workpiece_palm' if (wp1 or wp2) else
                        'finger_palm' if ix.palm in (g1, g2) else 'finger_finger')
                other[kind][0] += 1
                other[kind][1] += fn
        self._other = {k: (v[0], v[1]) for k, v in other.items()}
        return force, point, normal

    def _nominal(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Per link: its S_k site (3, 4, 3) m, the unit direction to the workpiece (3, 4, 3), the gap
        (3, 4) m (inf: none or beyond GAP_MAX), k along the link (3, 4) m of the site."""
        m, d, ix = self.model, self.data, self.ix
        site = d.site_xpos[ix.site].copy()
        gap = np.full((N_FINGERS, 4), np.inf)
        to_wp = np.zeros((N_FINGERS, 4, 3))
        ft = np.zeros(6)
        for i in range(N_FINGERS):
            for k in range(4):
                g = int(ix.link_geom[i, k])
                if ix.workpiece_geom >= 0:
                    dist = mujoco.mj_geomDistance(m, d, g, ix.workpiece_geom, GAP_MAX, ft)
                    if dist < GAP_MAX:
                        gap[i, k] = dist
                    v = ft[3:] - ft[:3]
                    if np.linalg.norm(v) > 1e-12:
                        to_wp[i, k] = v / np.linalg.norm(v) * (1.0 if dist >= 0 else -1.0)
                if not np.any(to_wp[i, k]):                # no workpiece: towards the hand's axis
                    h = -site[i, k] * np.array([1.0, 1.0, 0.0])
                    to_wp[i, k] = h / max(np.linalg.norm(h), 1e-12)
        axis = d.geom_xmat[ix.link_geom].reshape(N_FINGERS, 4, 3, 3)[..., 2]
        half = m.geom_size[ix.link_geom][..., 1]
        start = d.geom_xpos[ix.link_geom] - half[..., None] * axis
        k_along = np.einsum('fki,fki->fk', site - start, axis)
        return site, to_wp, gap, k_along

    def _maps(self) -> tuple[np.ndarray, np.ndarray]:
        """Per finger (3, 18, 4): d(every dof)/d(theta) of the closed mechanism (the null space of
        MuJoCo's equality Jacobian, N pinv(N_theta)); and the rows of its dofs (list of index arrays)."""
        m, d, ix = self.model, self.data, self.ix
        Jeq = equality_jacobian(m, d)
        eq_id = np.asarray(d.efc_id)[equality_rows(d)]
        maps = []
        for i in range(N_FINGERS):
            rows = np.isin(eq_id, list(ix.eqs[i]))
            A = Jeq[np.ix_(rows, ix.dofs[i])]
            _, s, vt = np.linalg.svd(A)
            rank = int(np.sum(s > 1e-5 * s[0]))     # loaded, the loops open by um: 1e-8 vs 7e-3
            N = vt[rank:].T                                   # (18, null)
            theta = np.searchsorted(ix.dofs[i], ix.theta_v[i])
            maps.append(N @ np.linalg.pinv(N[theta]))        # (18, 4)
        return np.array(maps), ix.dofs

    def _jacobians(self, point: np.ndarray, normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """J (3, 4, 4) m: n_k . dp_k/dtheta at the points (3, 4, 3); dd0/dtheta (3, 4) m/rad."""
        m, d, ix = self.model, self.data, self.ix
        maps, dofs = self._maps()
        J = np.zeros((N_FINGERS, 4, 4))
        dd0 = np.zeros((N_FINGERS, 4))
        jp = np.zeros((3, m.nv))
        for i in range(N_FINGERS):
            dd0[i] = maps[i][np.searchsorted(dofs[i], ix.slide_v[i])]
            for k in range(4):
                mujoco.mj_jac(m, d, jp, None, point[i, k], int(ix.link_body[i, k]))
                J[i, k] = normal[i, k] @ jp[:, dofs[i]] @ maps[i]
        return J, dd0

    def _observe(self) -> HandState:
        d, ix = self.data, self.ix
        q = d.qpos[ix.theta_q].copy()
        qdot = d.qvel[ix.theta_v].copy()
        force, wpoint, wnormal = self._contacts()
        site, to_wp, gap, k_along = self._nominal()
        in_contact = force > 0.0
        w = np.where(in_contact, force, 1.0)[..., None]
        position = np.where(in_contact[..., None], wpoint / w, site)
        nrm = np.where(in_contact[..., None], wnormal, to_wp)
        nrm = nrm / np.maximum(np.linalg.norm(nrm, axis=-1, keepdims=True), 1e-12)
        J, dd0 = self._jacobians(position, nrm)
        status = finger_status(in_contact, qdot, self.f10, q, self.q_rest, self.config.rest_speed)
        return HandState(t=self.t, q=q, qdot=qdot, d0=d.qpos[ix.slide_q].copy(), f10=self.f10.copy(), force=force,
                         in_contact=in_contact, position=position, normal=nrm, gap=gap, k=k_along, status=status,
                         J=J, dd0=dd0, reason=np.zeros(N_FINGERS, np.uint16), refused=np.zeros(N_FINGERS, bool),
                         bound=np.zeros((N_FINGERS, 4)), solved=force.copy())   # FAULT: the quasi-static engine's
