"""The paper's 13 reward terms (its "Reward term definitions" table), batched over N environments,
and two terms of ours, ``foot_clearance`` and ``swing_height``, off by default.

Each term is a *kernel* (a named function ``r_<term>(inputs)`` returning the
unweighted (N,) value) times a weight from :class:`RewardWeights`. The
defaults are the paper's coefficients, with one deliberate sign change
(``air_time``, see below).

Conventions (all documented choices):

- **dt scaling** (``RewardWeights.scale_by_dt``, default True): as in
  legged_gym / rsl_rl, which the MorAL line of work builds on, every per-step
  term is multiplied by the control period ``dt`` so that the return over an
  episode is an integral over time and does not change with the control rate.
  The one-off early-termination penalty (``termination``, -0.2) is not scaled:
  it is an event, not a rate.
- **gravity_base** is the world up axis e_z^W expressed in the base frame,
  ``R_WB^T (0, 0, 1)``: (0, 0, 1) when the base is level. It is the same
  vector as the observation's e_z^B (systems/observation_history.py).
- **Orientation** R_B is the tilt angle between base z and world z,
  ``atan2(||g_xy||, g_z)`` on gravity_base (roll and pitch; yaw is free, as it
  must be for a robot that is commanded to turn).
- **Zero command**: ``||(v_x, v_y, omega_z)|| < ZERO_COMMAND_THRESHOLD``
  (1e-6). Zero commands are drawn as exact zeros
  (systems/velocity_command_source.draw_command), and a uniform draw is never
  that small, so the threshold only absorbs float noise.
- **Air time**: the paper prints ``r_air,i = -6 {||c||^2 = 0: -T_swing; else:
  T_swing - 0.5}``. Taken literally that rewards lifting feet while standing
  and penalises swings longer than 0.5 s while walking: the opposite of its
  intent (legged_gym's ``feet_air_time``, which MorAL follows, rewards
  ``(T_swing - 0.5)`` at touchdown while moving). We keep the paper's bracket
  as the kernel and flip the weight to **+6**:
  moving command: ``sum_i first_contact_i (last_swing_duration_i - 0.5)``
  (rewarded at touchdown, legged_gym style, so each swing is counted once);
  zero command: ``-sum_i swing_time_i`` (every step a foot is in the air is
  penalised). Losses of contact shorter than ``air_time_min_swing`` (0.025 s)
  are not swings (the RewardSystem filters them; see that field).
- **Only positive rewards** (``RewardWeights.only_positive_rewards``, default
  True, legged_gym's option of the same name): the per-step sum of the
  terms is clipped at zero before the termination penalty is added. With the
  paper's weights a young policy's per-step penalties (slip, base motion, air
  time, ...) outweigh its tracking rewards, so every step alive costs
  about -0.002 and the -0.2 penalty is repaid after ~100 steps: dying early
  would pay. Clipped, staying alive is never worse than falling. The logged
  per-term rewards are unclipped.
- **Foot clearance** (ours; weight 0 = the paper's reward): the paper puts its
  controllers' failures on stairs and large steps down to "the absence of an
  explicit foot-clearance term" (its hardware results), and ours shuffle: the
  shipped flat controllers' feet stay within 1-3 cm of the ground. The
  kernel ``sum_i max(1 - h_i / h_t, 0)^2 ||v_f,xy,i||`` charges each foot that
  moves horizontally while lower than ``h_t``: h_i is the bottom of the foot
  sphere above the terrain under its centre, h_t = ``foot_clearance_height`` x
  the robot's nominal standing height. The shortfall is relative, so the term
  weighs an A1 (h_t 7.5 cm) and an ANYmal C (14 cm) alike. One-sided: a higher
  foot is never charged; a foot lifted straight up, put down or planted is not
  charged either (its horizontal speed is 0). Not gated by contact, on purpose:
  charging only the feet in the air let a policy escape it by sliding its feet
  along the ground instead (foot_slip charges that 6x less), which the first
  run with it did (docs/training.md, MorAL_blind stage 9).
- **Swing height** (ours; weight 0 = the paper's reward): the same clearance as a
  reward paid once per swing at its touchdown, as the air-time term is, so that
  neither slowing down nor sliding the feet escapes it (both did escape
  foot_clearance). Moving command: ``sum_i first_contact_i min(a_i / h_t, 1)``,
  a_i the highest foot height of the swing that just ended (sampled at the
  control ticks), h_t as foot_clearance's; zero command: 0. Swings the air-time
  term does not count (``air_time_min_swing``) earn nothing, so the 20 ms
  taps our controllers move with do not pay; a weight equal to air_time's (6)
  makes a swing of full height worth more than its air-time cost at any length.
- **Linear-velocity error** (ours; weight 0 = the paper's reward): ``||c_xy^des - v_xy||^2``,
  the squared planar tracking error itself. lin_vel's ``1 - tanh(4 e^2)`` has a slope of 8 e
  sech^2(4 e^2), which peaks near e = 0.36 m/s and is nearly 0 beyond 0.8, so it pays little for
  closing a fresh command jump quickly; this term's slope 2 e grows with the error. Like the two
  tracking terms it is left out of the penalty curriculum (TRACKING_TERMS). At -3 and -10 it did not
  speed up the step response of our MorAL+ (docs/training.md).
- **Fine linear-velocity tracking** (ours; weight 0 = the paper's reward):
  ``exp(-||c_xy^des - v_xy||^2 / sigma^2)``, sigma = ``lin_vel_fine_sigma`` (0.1 m/s by default).
  The other end of lin_vel_error: lin_vel's slope 8 e sech^2(4 e^2) is nearly 0 near e = 0 (0.56 per
  m/s at 0.07, 2 % of the kernel lost), so a settled offset of a few cm/s costs the policy almost
  nothing against the penalties; this kernel's slope (2 e / sigma^2) exp(-e^2 / sigma^2) is 8.6 per m/s
  there at sigma 0.1 and vanishes within a jump (e > 3 sigma). A tracking term, left out of the penalty
  curriculum (TRACKING_TERMS).
"""


import math
from dataclasses import dataclass

import numpy as np

from systems.reward_weights import FOOT_CLEARANCE_HEIGHT, LIN_VEL_FINE_SIGMA, RewardWeights  # also re-exported

ZERO_COMMAND_THRESHOLD = 1e-6
"""A command whose norm ||(v_x, v_y, omega_z)|| is below this is a zero (stand still) command."""

AIR_TIME_TARGET = 0.5
"""Swing duration (s) from which a touchdown is rewarded under a moving command (the paper's 0.5)."""

REWARD_TERMS = (
    "lin_vel", "ang_vel", "orientation", "height", "undesired_motion", "joint_position", "joint_velocity",
    "joint_acceleration", "joint_torque", "action_smoothness", "action_smoothness_2", "foot_slip", "air_time",
    "foot_clearance", "swing_height", "lin_vel_error", "lin_vel_fine",
)
"""The paper's 13 terms in the order of its reward table, then ours (foot_clearance, swing_height,
lin_vel_error, lin_vel_fine, weight 0 by default); also RewardWeights' field names."""

# Field name -> trailing shape (after the leading env dimension N).
_SHAPES = {
    "command": (3,), "base_lin_vel": (3,), "base_ang_vel": (3,), "gravity_base": (3,),
    "base_height": (), "nominal_height": (),
    "q": (12,), "q_nominal": (12,), "qd": (12,), "qd_prev": (12,), "tau": (12,),
    "q_des": (12,), "q_des_prev": (12,), "q_des_prev2": (12,),
    "foot_contact": (4,), "foot_velocity_xy": (4, 2), "swing_time": (4,), "last_swing_duration": (4,),
    "first_contact": (4,), "foot_height": (4,), "last_swing_apex": (4,),
}
_BOOL_FIELDS = ("foot_contact", "first_contact")


@dataclass(kw_only=True)
class RewardInputs:
    """One control step of N environments (every array has the leading env dimension N)."""

    command: np.ndarray
    """(N, 3) desired (v_x, v_y, omega_z), base frame (m/s, rad/s)."""
    base_lin_vel: np.ndarray
    """(N, 3) base linear velocity in the base frame, m/s."""
    base_ang_vel: np.ndarray
    """(N, 3) base angular velocity in the base frame, rad/s."""
    gravity_base: np.ndarray
    """(N, 3) world up axis e_z^W in the base frame, R_WB^T (0,0,1); (0,0,1) when level."""
    base_height: np.ndarray
    """(N,) base height above the terrain under the base, m."""
    nominal_height: np.ndarray
    """(N,) nominal base height of each env's robot, m."""
    q: np.ndarray
    """(N, 12) joint positions, rad."""
    q_nominal: np.ndarray
    """(N, 12) nominal joint positions q^n, rad."""
    qd: np.ndarray
    """(N, 12) joint velocities, rad/s."""
    qd_prev: np.ndarray
    """(N, 12) joint velocities one control step earlier, rad/s."""
    tau: np.ndarray
    """(N, 12) applied joint torques, N m."""
    q_des: np.ndarray
    """(N, 12) joint targets of this step, rad."""
    q_des_prev: np.ndarray
    """(N, 12) joint targets of the previous step, rad."""
    q_des_prev2: np.ndarray
    """(N, 12) joint targets two steps back, rad."""
    foot_contact: np.ndarray
    """(N, 4) bool, foot in ground contact (LF, RF, LH, RH)."""
    foot_velocity_xy: np.ndarray
    """(N, 4, 2) foot tangential velocity in the world frame, m/s."""
    swing_time: np.ndarray
    """(N, 4) time since takeoff for feet in the air, 0 for feet in contact, s (kept by the caller)."""
    last_swing_duration: np.ndarray
    """(N, 4) duration of the swing that ended at this step's touchdown, s (read where first_contact)."""
    first_contact: np.ndarray
    """(N, 4) bool, touchdown on this step."""
    foot_height: np.ndarray
    """(N, 4) bottom of each foot sphere above the terrain under its centre, m (foot_clearance)."""
    last_swing_apex: np.ndarray
    """(N, 4) highest foot_height of the swing that ended at this step's touchdown, m (read where
    first_contact; swing_height)."""
    dt: float
    """Control period, s (> 0)."""

    @classmethod
    def trusted(cls, **fields) -> "RewardInputs":
        """Build without the shape and finiteness checks, for a caller that always passes correctly
        shaped float/bool arrays (the RewardSystem, every control step: the checks cost more than
        the terms). Anything else should use the checked constructor."""
        inputs = cls.__new__(cls)
        inputs.__dict__.update(fields)
        return inputs

    def __post_init__(self):
        if isinstance(self.dt, bool) or not isinstance(self.dt, (int, float)) or not (
                math.isfinite(self.dt) and self.dt > 0):
            raise ValueError(f"dt: control period must be a finite number in (0, inf), got {self.dt!r}")
        n = None
        for name, tail in _SHAPES.items():
            value = np.asarray(getattr(self, name), dtype=bool if name in _BOOL_FIELDS else float)
            if n is None:
                if value.ndim < 1:
                    raise ValueError(f"{name}: expected shape (N, {', '.join(map(str, tail))}), got a scalar")
                n = value.shape[0]
            if value.shape != (n, *tail):
                raise ValueError(f"{name}: expected shape {(n, *tail)}, got {value.shape}")
            if name not in _BOOL_FIELDS and not np.all(np.isfinite(value)):
                raise ValueError(f"{name}: every entry must be finite")
            setattr(self, name, value)

    @property
    def num_envs(self) -> int:
        return self.command.shape[0]


def is_zero_command(command: np.ndarray) -> np.ndarray:
    """(N,) bool: the command is the stand-still command (norm below ZERO_COMMAND_THRESHOLD)."""
    return np.linalg.norm(np.asarray(command, float), axis=-1) < ZERO_COMMAND_THRESHOLD


def _sq(x: np.ndarray) -> np.ndarray:
    return np.sum(np.square(x), axis=-1)


def r_lin_vel_error(s: RewardInputs) -> np.ndarray:
    return _sq(s.command[:, :2] - s.base_lin_vel[:, :2])


def r_lin_vel(s: RewardInputs) -> np.ndarray:
    return 1.0 - np.tanh(4.0 * r_lin_vel_error(s))


def r_lin_vel_fine(s: RewardInputs, sigma: float = LIN_VEL_FINE_SIGMA) -> np.ndarray:
    return np.exp(-r_lin_vel_error(s) / (sigma * sigma))


def r_ang_vel(s: RewardInputs) -> np.ndarray:
    return 1.0 - np.tanh(2.0 * np.square(s.command[:, 2] - s.base_ang_vel[:, 2]))


def tilt_angle(gravity_base: np.ndarray) -> np.ndarray:
    """(N,) angle between base z and world z, rad; atan2 stays accurate near 0 where acos does not."""
    g = np.asarray(gravity_base, float)
    return np.arctan2(np.linalg.norm(g[:, :2], axis=-1), g[:, 2])


def r_orientation(s: RewardInputs) -> np.ndarray:
    return np.square(np.tanh(tilt_angle(s.gravity_base)))


def r_height(s: RewardInputs) -> np.ndarray:
    return np.tanh(np.square(s.base_height - s.nominal_height))


def r_undesired_motion(s: RewardInputs) -> np.ndarray:
    return np.square(s.base_lin_vel[:, 2]) + 0.25 * (np.abs(s.base_ang_vel[:, 0]) + np.abs(s.base_ang_vel[:, 1]))


def r_joint_position(s: RewardInputs) -> np.ndarray:
    return _sq(s.q - s.q_nominal)


def r_joint_velocity(s: RewardInputs) -> np.ndarray:
    return _sq(s.qd)


def r_joint_acceleration(s: RewardInputs) -> np.ndarray:
    # Finite difference over one control period: the acceleration the policy caused this step.
    return _sq((s.qd - s.qd_prev) / s.dt)


def r_joint_torque(s: RewardInputs) -> np.ndarray:
    return _sq(s.tau)


def r_action_smoothness(s: RewardInputs) -> np.ndarray:
    return _sq(s.q_des - s.q_des_prev)


def r_action_smoothness_2(s: RewardInputs) -> np.ndarray:
    return _sq(s.q_des - 2.0 * s.q_des_prev + s.q_des_prev2)


def r_foot_slip(s: RewardInputs) -> np.ndarray:
    # The paper's norm, not its square: slip is penalised proportionally to the sliding speed.
    return np.sum(s.foot_contact * np.linalg.norm(s.foot_velocity_xy, axis=-1), axis=-1)


def r_air_time(s: RewardInputs) -> np.ndarray:
    zero = is_zero_command(s.command)
    # Standing: every moment a foot is in the air counts against it.
    standing = -np.sum(s.swing_time, axis=-1)
    # Moving: one reward per swing, at its touchdown, for swings longer than AIR_TIME_TARGET.
    moving = np.sum(s.first_contact * (s.last_swing_duration - AIR_TIME_TARGET), axis=-1)
    return np.where(zero, standing, moving)


def r_foot_clearance(s: RewardInputs, height_fraction: float = FOOT_CLEARANCE_HEIGHT) -> np.ndarray:
    shortfall = np.maximum(1.0 - s.foot_height / (height_fraction * s.nominal_height[:, None]), 0.0)
    return np.sum(np.square(shortfall) * np.linalg.norm(s.foot_velocity_xy, axis=-1), axis=-1)


def r_swing_height(s: RewardInputs, height_fraction: float = FOOT_CLEARANCE_HEIGHT) -> np.ndarray:
    reached = np.clip(s.last_swing_apex / (height_fraction * s.nominal_height[:, None]), 0.0, 1.0)
    return np.where(is_zero_command(s.command), 0.0, np.sum(s.first_contact * reached, axis=-1))


KERNELS = {
    "lin_vel": r_lin_vel, "ang_vel": r_ang_vel, "orientation": r_orientation, "height": r_height,
    "undesired_motion": r_undesired_motion, "joint_position": r_joint_position,
    "joint_velocity": r_joint_velocity, "joint_acceleration": r_joint_acceleration,
    "joint_torque": r_joint_torque, "action_smoothness": r_action_smoothness,
    "action_smoothness_2": r_action_smoothness_2, "foot_slip": r_foot_slip, "air_time": r_air_time,
    "foot_clearance": r_foot_clearance, "swing_height": r_swing_height, "lin_vel_error": r_lin_vel_error,
    "lin_vel_fine": r_lin_vel_fine,
}
assert tuple(KERNELS) == REWARD_TERMS
_KERNEL_PARAMETERS = {
    "foot_clearance": "foot_clearance_height", "swing_height": "foot_clearance_height",
    "lin_vel_fine": "lin_vel_fine_sigma",
}
"""The kernels that take a parameter, and the RewardWeights field it comes from (their second argument)."""


def compute_rewards(inputs: RewardInputs, weights: RewardWeights | None = None) -> dict[str, np.ndarray]:
    """Every term, weighted (and times dt when weights.scale_by_dt), as (N,) arrays keyed by REWARD_TERMS."""
    w = RewardWeights() if weights is None else weights
    scale = inputs.dt if w.scale_by_dt else 1.0
    return {name: getattr(w, name) * scale * (kernel(inputs, getattr(w, _KERNEL_PARAMETERS[name]))
                                              if name in _KERNEL_PARAMETERS else kernel(inputs))
            for name, kernel in KERNELS.items()}


TRACKING_TERMS = ("lin_vel", "ang_vel", "lin_vel_error", "lin_vel_fine")
"""The terms a penalty curriculum leaves alone (training/curriculum/penalties.py)."""


def total_reward(terms: dict[str, np.ndarray], terminated: np.ndarray, weights: RewardWeights | None = None,
                 penalty_scale: float = 1.0) -> np.ndarray:
    """(N,) sum of the terms (clipped at 0 with ``only_positive_rewards``) plus the (unscaled)
    termination penalty where `terminated`. Every term but TRACKING_TERMS is multiplied by
    `penalty_scale` (the curriculum factor k_c; 1 = the paper's weights)."""
    w = RewardWeights() if weights is None else weights
    missing = [t for t in REWARD_TERMS if t not in terms]
    if missing:
        raise ValueError(f"terms: missing reward term(s) {missing}; expected all of {REWARD_TERMS}")
    if not (math.isfinite(penalty_scale) and 0 <= penalty_scale <= 1):
        raise ValueError(f"penalty_scale: must be in [0, 1], got {penalty_scale!r}")
    total = np.sum([np.asarray(terms[t], float) * (1.0 if t in TRACKING_TERMS else penalty_scale)
                    for t in REWARD_TERMS], axis=0)
    terminated = np.asarray(terminated, dtype=bool)
    if terminated.shape != total.shape:
        raise ValueError(f"terminated: expected shape {total.shape}, got {terminated.shape}")
    if w.only_positive_rewards:
        total = np.maximum(total, 0.0)
    return total + w.termination * terminated
