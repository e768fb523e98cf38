"""What a plausible robot state looks like: the receiver's range check, from the morphology's limits."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from models.morphology import Morphology


@dataclass(frozen=True)
class StateLimits:
    """Bounds beyond which a robot state message is rejected as invalid (never forwarded).

    The margins are loose on purpose: they catch sensor garbage and unit errors, not a
    robot that briefly overshoots a limit (the supervisor's clamps handle commands).
    """

    joint_position_margin: float = 0.3
    """rad beyond the morphology's joint limits still accepted (>= 0)."""
    joint_velocity_factor: float = 3.0
    """|qd| up to this multiple of the velocity limit is accepted (>= 1)."""
    joint_torque_factor: float = 3.0
    """|tau| up to this multiple of the torque limit is accepted (>= 1)."""
    quaternion_norm_tolerance: float = 0.1
    """| |quaternion| - 1 | accepted, in (0, 1)."""
    max_gyro: float = 30.0
    """rad/s per axis of base angular velocity accepted (> 0)."""

    def __post_init__(self):
        checks = {
            "joint_position_margin": self.joint_position_margin >= 0,
            "joint_velocity_factor": self.joint_velocity_factor >= 1,
            "joint_torque_factor": self.joint_torque_factor >= 1,
            "quaternion_norm_tolerance": 0 < self.quaternion_norm_tolerance < 1,
            "max_gyro": self.max_gyro > 0,
        }
        for name, ok in checks.items():
            value = getattr(self, name)
            if not (np.isfinite(value) and ok):
                raise ValueError(f"{name}: out of its allowed range (see StateLimits), got {value!r}")

    def bounds(self, morphology: Morphology) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        lower, upper = np.asarray(morphology.joint_lower, float), np.asarray(morphology.joint_upper, float)
        v = self.joint_velocity_factor * np.asarray(morphology.velocity_limit, float)
        tau = self.joint_torque_factor * np.asarray(morphology.torque_limit, float)
        return {"q": (lower - self.joint_position_margin, upper + self.joint_position_margin),
                "qd": (-v, v), "tau": (-tau, tau)}
