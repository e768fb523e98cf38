"""The reward's coefficients and their options (:class:`RewardWeights`), the ``rewards:`` section of a
training config. The kernels they weigh, and the conventions the field docstrings refer to ("module
docstring"), are in systems/reward_terms.py, which re-exports these names."""


import dataclasses
import math
from dataclasses import dataclass

import numpy as np

FOOT_CLEARANCE_HEIGHT = 0.25
"""Default swing-foot clearance target as a fraction of the nominal standing height (A1 0.3 m -> 7.5 cm)."""

LIN_VEL_FINE_SIGMA = 0.1
"""Default width sigma of the lin_vel_fine kernel, m/s."""


@dataclass(kw_only=True)
class RewardWeights:
    """Reward coefficients (the paper's table) and how they are applied."""

    lin_vel: float = 3.0
    """Base linear velocity tracking, kernel 1 - tanh(4 ||c_xy^des - v_xy||^2)."""
    ang_vel: float = 1.5
    """Base yaw-rate tracking, kernel 1 - tanh(2 (omega_z^des - omega_z)^2)."""
    orientation: float = -5.0
    """Base orientation, kernel tanh(R_B)^2 with R_B the tilt angle (rad) between base z and world z."""
    height: float = -20.0
    """Base height, kernel tanh((r_z - r_n)^2), r_z above the terrain under the base."""
    undesired_motion: float = -0.5
    """Undesired base motion, kernel v_z^2 + 0.25 (|omega_x| + |omega_y|)."""
    joint_position: float = -0.2
    """Joint position, kernel ||q - q^n||^2."""
    joint_velocity: float = -3e-4
    """Joint velocity, kernel ||qd||^2."""
    joint_acceleration: float = -1e-7
    """Joint acceleration, kernel ||(qd - qd_prev) / dt||^2."""
    joint_torque: float = -3.5e-5
    """Joint torque, kernel ||tau||^2."""
    action_smoothness: float = -0.12
    """First-order action smoothness, kernel ||q_des_t - q_des_{t-1}||^2."""
    action_smoothness_2: float = -0.05
    """Second-order action smoothness, kernel ||q_des_t - 2 q_des_{t-1} + q_des_{t-2}||^2."""
    foot_slip: float = -0.25
    """Foot slip, kernel sum_i c_f,i ||v_f,xy,i||."""
    air_time: float = 6.0
    """Air time, kernel {zero command: -sum_i T_swing,i; else sum_i first_contact_i (T_swing,i - 0.5)}.
    The paper prints -6; with its own bracket that sign rewards lifting feet while standing, so the
    sign is flipped to keep the intent (module docstring)."""
    foot_clearance: float = 0.0
    """Swing-foot clearance (ours, not the paper's; 0 = off), kernel sum_i max(1 - h_i / h_t, 0)^2 ||v_f,xy,i||,
    h_i the foot's bottom above the terrain under it, h_t = foot_clearance_height x the
    nominal standing height (module docstring). A penalty: use a negative weight."""
    swing_height: float = 0.0
    """Swing height (ours, not the paper's; 0 = off), paid at touchdown under a moving command, kernel
    sum_i first_contact_i min(a_i / h_t, 1), a_i the swing's highest foot height, h_t as foot_clearance's
    (module docstring). A reward: use a positive weight."""
    lin_vel_error: float = 0.0
    """Linear-velocity tracking error (ours, not the paper's; 0 = off), kernel ||c_xy^des - v_xy||^2: the
    squared error whose mean the evaluations' v_x and v_y RMSE take. lin_vel's kernel is flat beyond about
    0.8 m/s of error, this one pulls hardest right after a command jump (module docstring). A penalty: use
    a negative weight. A tracking term, so the penalty curriculum's k_c leaves it alone."""
    lin_vel_fine: float = 0.0
    """Fine linear-velocity tracking (ours, not the paper's; 0 = off), kernel exp(-||c_xy^des - v_xy||^2 /
    sigma^2), sigma = lin_vel_fine_sigma: a narrow kernel beside lin_vel's, which is flat where a settled
    offset lives (1 - tanh(4 e^2) pays 2 % less at e = 0.07 m/s than at 0; this one at sigma 0.1 pays 39 %
    less; module docstring). A reward: use a positive weight. A tracking term, so the penalty curriculum's
    k_c leaves it alone."""
    lin_vel_fine_sigma: float = LIN_VEL_FINE_SIGMA
    """Width sigma of the lin_vel_fine kernel, m/s, in (0, 10]."""
    foot_clearance_height: float = FOOT_CLEARANCE_HEIGHT
    """Clearance target h_t of the foot_clearance and swing_height terms, a fraction of the nominal
    standing height, in (0, 1)."""
    termination: float = -0.2
    """One-off penalty on the step that ends an episode early (self-collision or non-foot ground
    contact); never scaled by dt."""
    scale_by_dt: bool = True
    """Multiply every per-step term by the control period dt (legged_gym / rsl_rl convention)."""
    only_positive_rewards: bool = True
    """Clip the per-step sum of the terms at 0 before adding the termination penalty (legged_gym);
    see the module docstring for why."""
    air_time_min_swing: float = 0.025
    """Shortest loss of foot contact that counts as a swing for the air-time term, s, in [0, 1).
    Shorter gaps are contact flicker (a foot tapping under action noise, or bouncing on the compliant
    contact) and count as stance: without this, 85 % of the "swings" of a standing policy were 1-2
    control ticks, each a -0.03 touchdown penalty. legged_gym filters the same way (contact OR the
    previous step's contact, one 20 ms step); 0.025 s drops gaps of 1 and 2 ticks at 100 Hz. The price:
    at 100 Hz a walking policy can hop a foot for two ticks and pay nothing, and ours do (every shipped
    controller taps its feet 8-20 times a second for a median 20-30 ms, docs/training.md); 0 counts
    every loss of contact."""

    def __post_init__(self):
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if f.name == "air_time_min_swing":
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not (0 <= v < 1):
                    raise ValueError(f"air_time_min_swing: must be a number of seconds in [0, 1), got {v!r}")
                continue
            if f.name == "lin_vel_fine_sigma":
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not (0 < v <= 10):
                    raise ValueError(f"lin_vel_fine_sigma: must be a speed in m/s in (0, 10], got {v!r}")
                continue
            if f.name == "foot_clearance_height":
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not (0 < v < 1):
                    raise ValueError(f"foot_clearance_height: must be a fraction of the nominal height in (0, 1), "
                                     f"got {v!r}")
                continue
            if f.name in ("scale_by_dt", "only_positive_rewards"):
                if not isinstance(v, (bool, np.bool_)):
                    raise ValueError(f"{f.name}: must be a bool, got {v!r}")
                continue
            # bool is an int subclass; a True weight is a typo, not a coefficient.
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"{f.name}: reward weight must be a finite number in (-inf, inf), got {v!r}")
