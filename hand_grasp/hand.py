"""The hand: three fingers on a palm, and where their closing planes point (the grasp modes).

Used alike by the simulator (hand_grasp.sim) and the monitor (hand_grasp.monitor), neither of which
imports the other; numpy only.

Hand frame H (REP-103): origin at the palm centre, z_H out of the palm, x_H from finger 1 towards
fingers 2 and 3; the palm plane z_H = 0 holds the fingers' flexion axes O1. Finger i stands on the
palm at its base point B_i, the point P1 of its flexion axis: finger 1 at (-R, 0, 0), fingers 2 and
3 at (R, +-s, 0). Its frame F (model.geometry) sits at G_i, the point C of finger i at home (the
paper's G_i), z1 cos(x/2) in front of B_i and z1 sin(x/2) = l1/2 above it, with z_F = z_H and x_F its
closing direction at home. Finger 1 closes along +x_H; fingers 2
and 3 close towards -x_H turned by the neutral yaw (docs/sim.md): with theta2 the
closing planes of fingers 2 and 3 turn (about 75 deg per rad) between the cylindrical arrangement
(parallel, opposing finger 1) and the spherical one (towards the palm centre). Finger 3 is the mirror
image of finger 2 (its base transform is a reflection, y_F -> -y_F), so that the same theta2 change
turns both the same way: theta2 below home turns them towards the cylindrical arrangement.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Sequence

import numpy as np

if TYPE_CHECKING:
    from hand_grasp.model import FingerParams

N_FINGERS = 3
#: rad: a finger farther than this (a joint) from its open posture has closed; nearer, at rest, it is open
#: (the simulator's CLOSED_EMPTY / OPEN, the monitor's NO_CONTACT / open)
CLOSED_TOL = 1e-3


# N, the largest actuator force that hand_sim and stability_monitor accept by default (their
# parameter max_actuator_force): one the simulator handles. To be re-tuned with the simulator.
MAX_ACTUATOR_FORCE = 20.0

# The return springs of the joints theta1, theta2, theta6, theta7 (docs/sim.md gives the reasons):
# stiffness (N m/rad) and free angle minus home (rad). theta1, theta6, theta7 are wound beyond their
# stops (the open hand: theta1 0.4 rad open, theta6 and theta7 straight), so each holds its joint with
# a preload until the actuator lifts it: theta1 at 0.08 N, theta6 at 0.75 N, theta7 at 1.25 N (the
# Table, straight finger) - the proximal phalanx moves first, then the intermediate, then the distal.
# theta2's spring is free at neutral and soft, so that the contact torques on S1, S2 turn the closing
# planes towards the workpiece's shape, and brings every finger back to neutral when released.
SPRING_STIFFNESS = (0.01, 0.01, 0.005, 0.0015)
SPRING_REST_OFFSET = (-0.6, 0.0, -1.26, -3.67)
# N m s/rad, the joints' damping (theta1, 2, 6, 7): loads a moving finger only, nothing at rest
JOINT_DAMPING = (0.002, 0.002, 0.001, 0.0004)
# m, thickness of the links: their contact faces lie at half of it along the force directions
LINK_THICKNESS = 0.008


def actuator_force_problem(data: Sequence[float], max_force: float = MAX_ACTUATOR_FORCE) -> str:
    """Why an actuator_force command (N: one value for every finger, or one per finger) is invalid;
    '' when it is valid. ``max_force`` (N) is the largest value accepted."""
    if len(data) not in (1, N_FINGERS):
        return f'actuator_force needs 1 or {N_FINGERS} values, got {len(data)}'
    if not all(math.isfinite(x) for x in data):
        return f'actuator_force has a non-finite value: {list(data)}'
    if any(x < 0 for x in data):
        return f'actuator_force must be >= 0 N (> 0 closes), got {list(data)}'
    if any(x > max_force for x in data):
        return f'actuator_force must be <= {max_force:g} N (max_actuator_force), got {list(data)}'
    return ''


@dataclass(frozen=True)
class HandLayout:
    palm_radius: float = 0.035    # m, R: |x| of the fingers' base points B_i (P1 on the flexion axis)
    # m, 2 s: distance between the base points of fingers 2 and 3; 75 mm so that the two spherical
    # mechanisms, which swing towards each other as theta2 turns them parallel, do not cross on a
    # cylinder, nor finger 1's distal phalanx reach them (docs/sim.md, "Fingers meeting")
    finger_spacing: float = 0.075

    def validate(self) -> None:
        for name in ('palm_radius', 'finger_spacing'):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"parameter 'hand.{name}': must be > 0 m (got {v!r})")

    @property
    def beta(self) -> float:
        """rad, angle between the cylindrical and the spherical closing directions of fingers 2, 3."""
        return math.atan2(self.finger_spacing / 2, self.palm_radius)

    def base(self, i: int, p: 'FingerParams') -> tuple[np.ndarray, np.ndarray]:
        """(G_i (3,), R_i (3, 3)) of finger i = 1..3 of design p: p_H = G_i + R_i p_F."""
        from hand_grasp.model import layout
        R, s = self.palm_radius, self.finger_spacing / 2
        if i == 1:
            b, yaw = (-R, 0.0, 0.0), 0.0
        elif i == 2:
            b, yaw = (R, s, 0.0), math.pi + self.beta / 2
        elif i == 3:
            b, yaw = (R, -s, 0.0), math.pi - self.beta / 2
        else:
            raise ValueError(f'finger index must be 1..3 (got {i})')
        c, sn = math.cos(yaw), math.sin(yaw)
        rot = np.array([[c, -sn, 0.0], [sn, c, 0.0], [0.0, 0.0, 1.0]])
        if i == 3:
            rot = rot @ np.diag([1.0, -1.0, 1.0])          # mirror image of finger 2
        return np.array(b) - rot @ layout(p).P1, rot

    def bases(self, p: 'FingerParams') -> tuple[np.ndarray, np.ndarray]:
        """G (3, 3) and R (3, 3, 3) of the three fingers of design p."""
        gs, rs = zip(*(self.base(i, p) for i in range(1, N_FINGERS + 1)))
        return np.stack(gs), np.stack(rs)


# (theta2 - home) times this sign > 0: the finger turns towards the cylindrical arrangement
# (the yaw of finger 2 grows with theta2 and must shrink; finger 3 is its mirror image).
THETA2_SIGNS = (1.0, -1.0, -1.0)
