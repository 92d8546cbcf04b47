"""Workpieces: sphere, cylinder, box (or none), with size and pose in the hand frame (m, rad).

Each gives the signed distance of points to its surface (negative inside), vectorized.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple, Sequence

import numpy as np

from hand_grasp.model.dualmath import CACHE, njit

TYPES = ('none', 'sphere', 'cylinder', 'box')
SIZE_LEN = {'none': (0,), 'sphere': (1,), 'cylinder': (2,), 'box': (3,)}
SIZE_DOC = {'none': '[]', 'sphere': '[radius]', 'cylinder': '[radius, length]', 'box': '[x, y, z]'}

DEFAULT_SIZE = {'none': (), 'sphere': (0.035,), 'cylinder': (0.03, 0.12), 'box': (0.05, 0.05, 0.05)}
#: m, the gap between the palm (z_H = 0) and a workpiece placed by default
PALM_CLEARANCE = 0.005
# orientation when no pose is given: the cylinder's axis along y_H, between fingers 2 and 3
DEFAULT_RPY = {'none': (0.0, 0.0, 0.0), 'sphere': (0.0, 0.0, 0.0), 'cylinder': (math.pi / 2, 0.0, 0.0),
               'box': (0.0, 0.0, 0.0)}


def default_pose(type_: str, size: Sequence[float]) -> tuple[float, ...]:
    """Where a workpiece sits when no pose is given: centred over the palm, PALM_CLEARANCE above it
    (docs/sim.md)."""
    if type_ == 'none':
        return (0.0,) * 6
    half = size[2] / 2 if type_ == 'box' else size[0]       # the lying cylinder's radius, the sphere's
    return (0.0, 0.0, half + PALM_CLEARANCE, *DEFAULT_RPY[type_])


class SdfArrays(NamedTuple):
    """A workpiece as the compiled :func:`sdf_points` takes it (its first five arguments, in order)."""

    kind: int                  # TYPES index, or SPHERES
    centre: np.ndarray         # m, (3,), hand frame
    rot: np.ndarray            # (3, 3): the workpiece's axes in the hand frame
    size: np.ndarray           # m, (3,): the type's sizes, zero-padded
    balls: np.ndarray          # m, (M, 3): a Spheres workpiece's centres ((0, 3) otherwise)


class WorkpieceError(ValueError):
    """Invalid workpiece: the message names the parameter."""


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rotation R = Rz(yaw) Ry(pitch) Rx(roll) (REP-103 fixed-axis roll, pitch, yaw)."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw),
                              math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


@dataclass(frozen=True)
class Workpiece:
    type: str = 'none'
    size: tuple[float, ...] = ()
    pose: tuple[float, ...] = (0.0,) * 6              # x, y, z (m), roll, pitch, yaw (rad), hand frame

    @staticmethod
    def make(type_: str, size: Sequence[float] | None = None, pose: Sequence[float] | None = None) -> 'Workpiece':
        """Validated workpiece; an empty size or pose takes the type's default."""
        if type_ not in TYPES:
            raise WorkpieceError(f"parameter 'workpiece.type': must be one of {', '.join(TYPES)} (got {type_!r})")
        size = tuple(float(x) for x in (size or DEFAULT_SIZE[type_]))
        if len(size) not in SIZE_LEN[type_]:
            raise WorkpieceError(f"parameter 'workpiece.size': a {type_} takes {SIZE_DOC[type_]} in m "
                                 f"(got {list(size)})")
        if not all(math.isfinite(x) and x > 0 for x in size):
            raise WorkpieceError(f"parameter 'workpiece.size': sizes must be finite and > 0 m (got {list(size)})")
        pose = tuple(float(x) for x in (pose or default_pose(type_, size)))
        if len(pose) != 6 or not all(math.isfinite(x) for x in pose):
            raise WorkpieceError("parameter 'workpiece.pose': [x, y, z, roll, pitch, yaw] (m, rad), 6 finite "
                                 f"values (got {list(pose)})")
        return Workpiece(type_, size, pose)

    @property
    def rotation(self) -> np.ndarray:
        return rpy_matrix(*self.pose[3:])

    def arrays(self) -> SdfArrays:
        """The workpiece for the compiled :func:`sdf_points`."""
        size = np.zeros(3)
        size[:len(self.size)] = self.size
        return SdfArrays(TYPES.index(self.type), np.asarray(self.pose[:3], float), np.ascontiguousarray(self.rotation),
                         size, np.zeros((0, 3)))

    def sdf(self, points: np.ndarray) -> np.ndarray:
        """m, signed distance of points (..., 3) in the hand frame to the surface (+inf for none)."""
        points = np.asarray(points, dtype=float)
        flat = np.ascontiguousarray(points.reshape(-1, 3))
        out = np.empty(len(flat))
        sdf_points(*self.arrays(), flat, out)
        return out.reshape(points.shape[:-1])


@dataclass(frozen=True)
class Spheres:
    """Small spheres of one radius at given centres (m, hand frame): a workpiece for tests and probes
    (the union's signed distance)."""

    centres: np.ndarray        # m, (M, 3)
    radius: float              # m
    type: str = 'spheres'

    def arrays(self) -> SdfArrays:
        """The union of spheres for the compiled :func:`sdf_points`."""
        return SdfArrays(SPHERES, np.zeros(3), np.eye(3), np.array([self.radius, 0.0, 0.0]),
                         np.ascontiguousarray(np.asarray(self.centres, float).reshape(-1, 3)))

    def sdf(self, points: np.ndarray) -> np.ndarray:
        points = np.asarray(points, dtype=float)
        flat = np.ascontiguousarray(points.reshape(-1, 3))
        out = np.empty(len(flat))
        sdf_points(*self.arrays(), flat, out)
        return out.reshape(points.shape[:-1])


SPHERES = len(TYPES)          # the compiled kind of a Spheres workpiece


@njit(cache=CACHE)
def sdf_points(kind, centre, rot, size, balls, pts, out):
    """Signed distances (m) of pts (N, 3): kind 0 none (+inf), 1 sphere [r], 2 cylinder [r, length]
    (local z axis), 3 box [x, y, z], SPHERES the union of spheres of radius size[0] at balls (M, 3)."""
    for i in range(pts.shape[0]):
        if kind == 0:
            out[i] = math.inf
            continue
        if kind == SPHERES:
            best = math.inf
            for m in range(balls.shape[0]):
                dx, dy, dz = pts[i, 0] - balls[m, 0], pts[i, 1] - balls[m, 1], pts[i, 2] - balls[m, 2]
                best = min(best, math.sqrt(dx * dx + dy * dy + dz * dz) - size[0])
            out[i] = best
            continue
        # local = R^T (p - c)
        dx, dy, dz = pts[i, 0] - centre[0], pts[i, 1] - centre[1], pts[i, 2] - centre[2]
        lx = rot[0, 0] * dx + rot[1, 0] * dy + rot[2, 0] * dz
        ly = rot[0, 1] * dx + rot[1, 1] * dy + rot[2, 1] * dz
        lz = rot[0, 2] * dx + rot[1, 2] * dy + rot[2, 2] * dz
        if kind == 1:
            out[i] = math.sqrt(lx * lx + ly * ly + lz * lz) - size[0]
            continue
        if kind == 2:
            a = math.sqrt(lx * lx + ly * ly) - size[0]
            b = abs(lz) - size[1] / 2
            outside = math.sqrt(max(a, 0.0) ** 2 + max(b, 0.0) ** 2)
            out[i] = outside + min(max(a, b), 0.0)
            continue
        a, b, c = abs(lx) - size[0] / 2, abs(ly) - size[1] / 2, abs(lz) - size[2] / 2
        outside = math.sqrt(max(a, 0.0) ** 2 + max(b, 0.0) ** 2 + max(c, 0.0) ** 2)
        out[i] = outside + min(max(a, max(b, c)), 0.0)
