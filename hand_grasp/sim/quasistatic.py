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

from hand_grasp.hand import CLOSED_TOL, JOINT_DAMPING, LINK_THICKNESS, N_FINGERS, SPRING_REST_OFFSET, SPRING_STIFFNESS, HandLayout
from hand_grasp.model import FingerParams, home, layout
from hand_grasp.model.geometry import block
from hand_grasp.model.limits import joint_limits
from hand_grasp.model.links import lengths
from hand_grasp.model.reasons import SINGULAR_MASK, UNDEFINED_MASK, reason_name

from .engine import ACTIVE_GAP, N_SAMPLES, Hand, Joints, buffers, hand_links, hand_step, new_links
from .workpiece import Workpiece

__all__ = ['ACTIVE_GAP', 'N_SAMPLES', 'CLOSED_EMPTY', 'CONTACT', 'FAULT', 'HandSim', 'HandState', 'MOVING', 'OPEN',
           'STALLED', 'SimConfig', 'fault_text', 'finger_status']

# finger status (ContactForces.STATUS_*)
OPEN, MOVING, CONTACT, STALLED, CLOSED_EMPTY, FAULT = 0, 1, 2, 3, 4, 5


def finger_status(in_contact: np.ndarray, qdot: np.ndarray, f10: np.ndarray, q: np.ndarray, q_rest: np.ndarray,
                  rest_speed: float) -> np.ndarray:
    """ContactForces.STATUS_* of each finger: in contact (3, 4) bool, qdot (3, 4) rad/s, f10 (3,) N, q (3, 4)
    rad, q_rest (4,) rad the open posture. Moving (a joint at rest_speed or faster): CONTACT or MOVING;
    at rest: STALLED in contact, CLOSED_EMPTY closed on nothing (f10 > 0, away from the open posture),
    else OPEN (no force, or one the springs' preload still holds)."""
    speed = np.abs(qdot).max(-1).tolist()
    away = (np.abs(q - q_rest).max(-1) > CLOSED_TOL).tolist()
    out = []
    for c, s, f, a in zip(in_contact.any(-1).tolist(), speed, np.asarray(f10).tolist(), away):
        if s >= rest_speed:
            out.append(CONTACT if c else MOVING)
        else:
            out.append(STALLED if c else CLOSED_EMPTY if f > 0 and a else OPEN)
    return np.array(out)


@dataclass(frozen=True)
class SimConfig:
    stiffness: tuple[float, float, float, float] = SPRING_STIFFNESS      # N m/rad, theta1, 2, 6, 7
    damping: tuple[float, float, float, float] = JOINT_DAMPING   # N m s/rad
    rest_offset: tuple[float, float, float, float] = SPRING_REST_OFFSET  # rad, the springs' free angles - home
    link_thickness: float = LINK_THICKNESS   # m: contact faces at half of it along the force directions
    rest_speed: float = 1e-3           # rad/s: below this a finger in contact is stalled

    def validate(self) -> None:
        for name, lo in (('stiffness', 0.0), ('damping', 1e-9)):
            v = getattr(self, name)
            if len(v) != 4 or not all(math.isfinite(x) and x >= lo for x in v):
                raise ValueError(f"parameter 'hand.{name}': 4 finite values >= {lo:g} (got {list(v)})")
        if len(self.rest_offset) != 4 or not all(math.isfinite(x) for x in self.rest_offset):
            raise ValueError(f"parameter 'hand.rest_offset': 4 finite values in rad (got {list(self.rest_offset)})")
        if not (math.isfinite(self.link_thickness) and self.link_thickness >= 0):
            raise ValueError(f"parameter 'hand.link_thickness': must be >= 0 m (got {self.link_thickness!r})")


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
    status: np.ndarray                # (3,) OPEN / MOVING / CONTACT / STALLED / CLOSED_EMPTY / FAULT
    J: np.ndarray                     # m, (3, 4, 4) J at the contact locations (finger frames)
    dd0: np.ndarray                   # m/rad, (3, 4) dd0/dq, the actuator length's gradient
    reason: np.ndarray = None         # uint16 (3,): the model's Reason bits at q (0: valid)
    refused: np.ndarray = None        # bool (3,): the last step clipped a force to its bound, or was refused
    bound: np.ndarray = None          # N, (3, 4): the last step's force bounds (engine.force_bound; 0: not in contact)
    solved: np.ndarray = None         # N, (3, 4): the last step's complementarity forces before the bound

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
        self._buf = buffers()
        self._wp = workpiece.arrays()
        self.K = np.asarray(config.stiffness, float)
        self.Cinv = 1.0 / np.asarray(config.damping, float)
        self.q_free = self.home.q + np.asarray(config.rest_offset)       # the springs' free angles (preload)
        self.q_rest = np.clip(self.q_free, self.limits[:, 0], self.limits[:, 1])   # where they hold the open hand
        #: the compiled engine's parameter blocks (engine.Hand, engine.Joints)
        self.engine_hand = Hand(block=self._block, G=self.G, R=self.R, L=self._L,
                                half=float(config.link_thickness) / 2, k_nominal=self._k_nominal,
                                actuator_sign=float(self._lay.actuator_sign))
        self.engine_joints = Joints(K=self.K, q_free=self.q_free, Cinv=self.Cinv, lim=self.limits)
        self.reset()

    # -- state ---------------------------------------------------------------------------------
    def reset(self) -> None:
        """Open the hand at the rest posture and clear the state."""
        self.t = 0.0
        self.q = np.tile(self.q_rest, (N_FINGERS, 1))
        self.qdot = np.zeros((N_FINGERS, 4))
        self.f10 = np.zeros(N_FINGERS)
        self.force = np.zeros((N_FINGERS, 4))
        self._clear_step()
        self._refresh()

    def _clear_step(self) -> None:
        """No step yet: nothing refused, no bound."""
        self.refused = np.zeros(N_FINGERS, bool)
        self.bound = np.zeros((N_FINGERS, 4))
        self.solved = np.zeros((N_FINGERS, 4))

    def set_configuration(self, q: np.ndarray) -> None:
        """Place the fingers at q (3, 4) rad (clipped to the joint limits), at rest."""
        self.q = np.clip(np.broadcast_to(np.asarray(q, float), (N_FINGERS, 4)), self.limits[:, 0], self.limits[:, 1])
        self.qdot = np.zeros((N_FINGERS, 4))
        self.force = np.zeros((N_FINGERS, 4))
        self._clear_step()
        self._refresh()

    def set_workpiece(self, wp) -> None:
        """Change the workpiece (a Workpiece, or workpiece.Spheres)."""
        self.workpiece = wp
        self._wp = wp.arrays()
        self.force = np.zeros((N_FINGERS, 4))
        self._clear_step()
        self._refresh()

    # -- geometry of the links in the hand frame -----------------------------------------------------
    def _links(self, q: np.ndarray) -> dict:
        """Contact faces of the 4 links of each finger, their gaps and J at the closest points (engine.hand_links)."""
        lk = new_links(N_FINGERS)
        hand_links(self.engine_hand, self._wp, np.ascontiguousarray(q, float), self._buf, lk)
        out = lk._asdict()
        out['links'] = lk                          # as the next hand_step takes them
        out['valid'] = out['reason'] == 0
        return out

    # -- stepping ------------------------------------------------------------------------------------
    def step(self, f10: np.ndarray, dt: float) -> HandState:
        """Advance by dt (s) with actuator forces f10 (3,) N >= 0 (engine.hand_step). A finger whose contact
        problem gives a force above its bound steps with that force clipped to the bound, and one whose
        configuration the model flags undefined stays where it is: its status is FAULT (:func:`fault_text`)."""
        f10 = np.asarray(f10, float)
        f10 = np.full(N_FINGERS, float(f10)) if f10.ndim == 0 else np.broadcast_to(f10, (N_FINGERS,)).copy()
        lk = self._lk                               # links at the current q (computed by the last step)
        q_new, qdot, force = np.empty((N_FINGERS, 4)), np.empty((N_FINGERS, 4)), np.empty((N_FINGERS, 4))
        self._clear_step()                 # hand_step fills them for this step
        hand_step(self.engine_joints, lk['links'], self.q, f10, dt, q_new, qdot, force, self.bound, self.solved,
                  self.refused, True)      # clip given: numba folds an omitted default in Python (6x the step)
        self.qdot = qdot
        self.q = q_new
        self.t += dt
        self.f10 = f10
        self.force = force
        self._refresh()
        return self.state

    def steps(self, f10: np.ndarray, dt: float, n: int) -> HandState:
        """n steps of dt (s) with actuator forces f10 (3,) N; the state after them (as the MuJoCo engine)."""
        for _ in range(n):
            self.step(f10, dt)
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
        status = finger_status(in_contact, self.qdot, self.f10, self.q, self.q_rest, self.config.rest_speed)
        reason = lk['reason'].copy()
        status = np.where(self.refused | (reason != 0), FAULT, status)
        position = np.where(in_contact[..., None], lk['point'], lk['nominal'])
        J, normal = lk['J'], lk['normal']
        if (reason & UNDEFINED_MASK).any():            # no points there: zeros, never NaN, in what is published
            J, normal, position = np.nan_to_num(J), np.nan_to_num(normal), np.nan_to_num(position)
        return HandState(t=self.t, q=self.q.copy(), qdot=self.qdot.copy(), d0=lk['d0'].copy(), f10=self.f10.copy(),
                         force=self.force.copy(), in_contact=in_contact, position=position, normal=normal,
                         gap=lk['gap'], k=lk['k'], status=status,
                         J=J, dd0=lk['dd0'], reason=reason, refused=self.refused.copy(), bound=self.bound.copy(),
                         solved=self.solved.copy())


def fault_text(st: HandState) -> list[str]:
    """Why each FAULT finger of ``st`` is one, a sentence per finger ('finger 2: ...'); [] when none."""
    out = []
    for i in np.flatnonzero(st.status == FAULT).tolist():
        code = int(st.reason[i])
        why = []
        if code & UNDEFINED_MASK:
            why.append(f'undefined configuration ({reason_name(code & UNDEFINED_MASK)}): step refused')
        elif code & SINGULAR_MASK:
            why.append(f'singular configuration ({reason_name(code & SINGULAR_MASK)}): the model\'s f is not defined here')
        over = np.flatnonzero(~(st.solved[i] <= st.bound[i])).tolist() if st.refused[i] else []
        if over:
            why.append('the contact solver gave ' + ', '.join(
                f'{_CONTACT_NAMES[c]} {st.solved[i, c]:.4g} N, above its bound {st.bound[i, c]:.4g} N' for c in over)
                + ' (the most the actuator and springs can load it): published and stepped at the bound')
        out.append(f'finger {i + 1}: ' + '; '.join(why or ['step refused']))
    return out


#: m: a workpiece deeper than this in the palm or in a link face at the open posture intersects it
INTERSECTION_TOL = 1e-4
_CONTACT_NAMES = ('S1', 'S2', 'S3', 'S4')


def workpiece_problem(params: FingerParams, config: SimConfig, hand: HandLayout, wp: Workpiece) -> str:
    """Why ``wp`` cannot be the workpiece of this hand ('' when it can): it intersects the palm (the disc
    z_H = 0 of radius palm_radius + finger_spacing, m) or a link of the open hand (HandSim's gaps at the
    open posture). The message names the parameters (workpiece.pose / workpiece.size)."""
    if wp.type == 'none':
        return ''
    r = hand.palm_radius + hand.finger_spacing
    g = r * np.linspace(-1.0, 1.0, 41)         # symmetric: the palm centre 0.0 exactly is a grid point
    x, y = np.meshgrid(g, g)
    inside = x ** 2 + y ** 2 <= r ** 2
    pts = np.stack([x[inside], y[inside], np.zeros(int(inside.sum()))], axis=-1)
    depth = -float(np.min(wp.sdf(pts)))
    where = f'{wp.type} {list(wp.size)} at pose {list(wp.pose)}'
    if depth > INTERSECTION_TOL:
        return (f"parameter 'workpiece.pose': the workpiece ({where}) intersects the palm by {depth * 1000:.1f} mm; "
                'raise it (z) or shrink workpiece.size')
    gap = HandSim(params, config, hand, wp).state.gap
    if np.nanmin(gap) < -INTERSECTION_TOL:
        i, c = np.unravel_index(int(np.nanargmin(gap)), gap.shape)
        return (f"parameter 'workpiece.pose': the workpiece ({where}) intersects finger {i + 1}'s link "
                f'{_CONTACT_NAMES[c]} of the open hand by {-gap[i, c] * 1000:.1f} mm; move it or shrink workpiece.size')
    return ''
