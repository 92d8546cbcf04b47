"""What MuJoCo adds to hand_sim's parameters (SI), without importing mujoco: hand_sim reads and
validates them whichever engine it runs."""
from __future__ import annotations

import math
from dataclasses import dataclass

#: m/s^2, gravity in the hand frame with the palm facing up (a free part rests on the palm)
PALM_UP = (0.0, 0.0, -9.81)


@dataclass(frozen=True)
class PhysicsConfig:
    """What MuJoCo adds to hand_sim's parameters (SI)."""

    free: bool = False                               # the workpiece on a free joint (else fixed in the hand frame)
    mass: float = 0.1                                # kg, of a free workpiece
    friction: float = 0.8                            # Coulomb coefficient workpiece - links (the workpiece's wins)
    gravity: tuple[float, float, float] = PALM_UP    # m/s^2, in the hand frame (the hand's orientation)
    timestep: float = 2e-4                           # s, MuJoCo's step

    def validate(self) -> None:
        """ValueError naming the hand_sim parameter."""
        if not (math.isfinite(self.mass) and self.mass > 0):
            raise ValueError(f"parameter 'workpiece.mass': must be > 0 kg (got {self.mass!r})")
        if not (math.isfinite(self.friction) and self.friction >= 0):
            raise ValueError(f"parameter 'workpiece.friction': must be >= 0 (got {self.friction!r})")
        if len(self.gravity) != 3 or not all(math.isfinite(g) and abs(g) <= 100 for g in self.gravity):
            raise ValueError(f"parameter 'hand.gravity': 3 finite values in m/s^2, each within 100 "
                             f"(got {list(self.gravity)})")
        if not (math.isfinite(self.timestep) and 1e-5 <= self.timestep <= 1e-3):
            raise ValueError(f"parameter 'physics.timestep': must be in [1e-5, 1e-3] s (got {self.timestep!r})")
