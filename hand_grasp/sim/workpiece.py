"""Workpieces: sphere, cylinder, box (or none), with size and pose in the hand frame (m, rad).

Each gives the signed distance of points to its surface (negative inside), vectorized.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

TYPES = ('none', 'sphere', 'cylinder', 'box')
SIZE_LEN = {'none': (0,), 'sphere': (1,), 'cylinder': (2,), 'box': (3,)}
SIZE_DOC = {'none': '[]', 'sphere': '[radius]', 'cylinder': '[radius, length]', 'box': '[x, y, z]'}

# Where each type sits when no pose is given: centred in the grasp (docs/sim.md).
DEFAULT_POSE = {
    'none': (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    'sphere': (0.0, 0.0, 0.045, 0.0, 0.0, 0.0),
    'cylinder': (0.0, 0.0, 0.045, math.pi / 2, 0.0, 0.0),   # axis along y_H, between fingers 2 and 3
    'box': (0.0, 0.0, 0.045, 0.0, 0.0, 0.0),
}
DEFAULT_SIZE = {'none': (), 'sphere': (0.03,), 'cylinder': (0.025, 0.12), 'box': (0.05, 0.05, 0.05)}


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
    pose: tuple[float, ...] = DEFAULT_POSE['none']   # x, y, z (m), roll, pitch, yaw (rad), hand frame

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
        pose = tuple(float(x) for x in (pose or DEFAULT_POSE[type_]))
        if len(pose) != 6 or not all(math.isfinite(x) for x in pose):
            raise WorkpieceError("parameter 'workpiece.pose': [x, y, z, roll, pitch, yaw] (m, rad), 6 finite "
                                 f"values (got {list(pose)})")
        return Workpiece(type_, size, pose)

    @property
    def rotation(self) -> np.ndarray:
        return rpy_matrix(*self.pose[3:])

    def sdf(self, points: np.ndarray) -> np.ndarray:
        """m, signed distance of points (..., 3) in the hand frame to the surface (+inf for none)."""
        points = np.asarray(points, dtype=float)
        if self.type == 'none':
            return np.full(points.shape[:-1], np.inf)
        local = (points - np.asarray(self.pose[:3])) @ self.rotation      # R^T (p - c)
        if self.type == 'sphere':
            return np.linalg.norm(local, axis=-1) - self.size[0]
        if self.type == 'cylinder':               # axis along the local z
            r, length = self.size
            d = np.stack([np.hypot(local[..., 0], local[..., 1]) - r, np.abs(local[..., 2]) - length / 2], -1)
        else:
            d = np.abs(local) - np.asarray(self.size) / 2
        outside = np.linalg.norm(np.maximum(d, 0.0), axis=-1)
        return outside + np.minimum(np.max(d, axis=-1), 0.0)
