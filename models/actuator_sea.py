"""A series-elastic actuator (SEA) simulator: training data for the actuator network.

The paper trains its actuator network (Hwangbo et al. 2019) on logs of ANYmal's
ANYdrive SEAs, which are not public. This module stands in for the hardware: a
per-joint drive model with the parts that make an SEA's torque depend on history
(the reason a network on a short history is needed at all):

    joint PD (inside the drive)  tau_des = clip(kp (q_des - q) - kd qdot, +-tau_max)
    torque loop on the spring    tau_cmd = clip(tau_des + K_t (tau_des - tau_s) - D_t k_s (w - qdot), +-tau_max)
    current loop                 tau_m   first-order lag of tau_cmd (time constant T_c)
    rotor through the gearbox    J_r N^2 dw/dt = tau_m - tau_s - friction(w)
    spring                       tau_s   = k_s (theta - q) + d_s (w - qdot)      (the joint torque)

theta, w are the gearbox output (motor side of the spring); every quantity is
expressed on the joint side of the gearbox (motor torques times N). The output
torque is the spring torque tau_s. Integration: semi-implicit Euler at a fixed
small step (0.5 ms, about a drive's control rate), which is stable for the
spring-rotor mode here (omega dt ~ 0.2 << 2).

Defaults are ANYmal-like and APPROXIMATE: kp/kd/tau_max match the ANYmal B/C
reference robots in ``models/reference_robots.py`` (80 N m/rad, 2 N m s/rad,
80 N m); gear ratio, rotor inertia, spring stiffness, friction, loop gains and
noise levels are plausible values for a 50:1 harmonic-drive SEA of this size,
not published ANYdrive figures.

Everything vectorises over channels (independent joints); every random draw goes
through a seeded ``numpy.random.Generator``.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

DATASET_COLUMNS = ("q_des", "q", "qd", "tau")
"""Columns of an actuator dataset (rad, rad, rad/s, N m); an optional ``episode`` column
(integer) marks independent sequences so that histories never straddle two of them."""


@dataclass(frozen=True, kw_only=True)
class SeaParameters:
    """Parameters of one drive (joint side of the gearbox unless stated)."""

    kp: float = 80.0
    """Drive joint-PD stiffness, N m/rad (ANYmal reference gains)."""
    kd: float = 2.0
    """Drive joint-PD damping, N m s/rad (ANYmal reference gains)."""
    torque_limit: float = 80.0
    """Saturation of the PD torque and of the motor torque, N m (ANYmal reference limit)."""
    gear_ratio: float = 50.0
    """Gearbox reduction N (approximate: harmonic drive)."""
    rotor_inertia: float = 3.0e-5
    """Motor rotor inertia on the motor side, kg m^2 (approximate); reflected: J_r N^2."""
    spring_stiffness: float = 2000.0
    """Series spring stiffness k_s, N m/rad (approximate)."""
    spring_damping: float = 0.5
    """Structural damping of the spring d_s, N m s/rad (approximate)."""
    torque_loop_gain: float = 3.0
    """Proportional gain K_t of the drive's spring-torque loop (dimensionless, approximate)."""
    torque_loop_damping: float = 0.02
    """Derivative gain D_t of the torque loop, s (damps the spring-rotor mode, approximate)."""
    current_time_constant: float = 0.0008
    """Time constant T_c of the current (motor torque) loop, s (approximate)."""
    coulomb_friction: float = 1.0
    """Gearbox Coulomb friction, N m (approximate)."""
    viscous_friction: float = 0.1
    """Gearbox viscous friction, N m s/rad (approximate)."""
    friction_velocity: float = 0.02
    """Velocity scale of the tanh-smoothed Coulomb friction, rad/s (numerical)."""
    time_step: float = 0.0005
    """Fixed integration step, s."""
    position_noise: float = 5.0e-4
    """Std of the logged joint position noise, rad (approximate encoder noise)."""
    velocity_noise: float = 0.02
    """Std of the logged joint velocity noise, rad/s (approximate)."""
    torque_noise: float = 0.2
    """Std of the logged torque noise, N m (approximate spring-deflection sensing)."""

    def __post_init__(self):
        for name in ("kp", "torque_limit", "gear_ratio", "rotor_inertia", "spring_stiffness",
                     "current_time_constant", "friction_velocity", "time_step"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name}: must be a finite number > 0, got {v!r}")
        for name in ("kd", "spring_damping", "torque_loop_gain", "torque_loop_damping",
                     "coulomb_friction", "viscous_friction", "position_noise", "velocity_noise",
                     "torque_noise"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name}: must be a finite number >= 0, got {v!r}")

    @property
    def reflected_inertia(self) -> float:
        """Rotor inertia seen at the joint side of the gearbox, kg m^2."""
        return self.rotor_inertia * self.gear_ratio**2


class SeaDrive:
    """The motor-side state of `num_channels` independent drives and its integration."""

    def __init__(self, params: SeaParameters | None = None, num_channels: int = 1):
        self.params = SeaParameters() if params is None else params
        self.theta = np.zeros(num_channels)  # gearbox output angle, rad
        self.omega = np.zeros(num_channels)  # its velocity, rad/s
        self.motor_torque = np.zeros(num_channels)  # current-loop output, N m (joint side)
        self._lag = math.exp(-self.params.time_step / self.params.current_time_constant)

    def reset(self, q, tau=0.0) -> None:
        """At rest, spring preloaded to `tau` at joint angle `q`."""
        q = np.broadcast_to(np.asarray(q, float), self.theta.shape)
        tau = np.broadcast_to(np.asarray(tau, float), self.theta.shape)
        self.theta = q + tau / self.params.spring_stiffness
        self.omega = np.zeros_like(self.theta)
        self.motor_torque = tau.copy()

    def spring_torque(self, q, qd) -> np.ndarray:
        p = self.params
        return p.spring_stiffness * (self.theta - q) + p.spring_damping * (self.omega - qd)

    def integrate(self, q_des, q, qd) -> np.ndarray:
        """Advance one time_step with the joint at (q, qd); returns the spring torque at its start."""
        p = self.params
        tau_s = self.spring_torque(q, qd)
        tau_des = np.clip(p.kp * (q_des - q) - p.kd * qd, -p.torque_limit, p.torque_limit)
        # Torque loop: the spring deflection is the drive's torque sensor.
        tau_cmd = tau_des + p.torque_loop_gain * (tau_des - tau_s) \
            - p.torque_loop_damping * p.spring_stiffness * (self.omega - qd)
        tau_cmd = np.clip(tau_cmd, -p.torque_limit, p.torque_limit)
        self.motor_torque = self._lag * self.motor_torque + (1.0 - self._lag) * tau_cmd
        friction = p.coulomb_friction * np.tanh(self.omega / p.friction_velocity) + p.viscous_friction * self.omega
        self.omega = self.omega + p.time_step * (self.motor_torque - tau_s - friction) / p.reflected_inertia
        self.theta = self.theta + p.time_step * self.omega
        return tau_s


class SeaActuator:
    """Maps a stream of (q_des, q, qdot) samples, `sample_period` apart, to joint torques.

    The joint motion is prescribed (moving at qdot through each period); for a
    sample at time t, ``step`` returns the torque measured at t and then advances
    the drive to t + sample_period with q_des held, as a logger at the control tick sees it.
    """

    def __init__(self, params: SeaParameters | None = None, num_channels: int = 1,
                 sample_period: float = 0.01):
        self.drive = SeaDrive(params, num_channels)
        p = self.drive.params
        self.substeps = round(sample_period / p.time_step)
        if self.substeps < 1 or abs(self.substeps * p.time_step - sample_period) > 1e-9:
            raise ValueError(f"sample_period: must be a multiple of time_step ({p.time_step}), got {sample_period!r}")

    def reset(self, q, tau=0.0) -> None:
        self.drive.reset(q, tau)

    def step(self, q_des, q, qd) -> np.ndarray:
        q_des, q, qd = (np.asarray(a, float) for a in (q_des, q, qd))
        tau = self.drive.spring_torque(q, qd)
        h = self.drive.params.time_step
        for k in range(self.substeps):
            self.drive.integrate(q_des, q + qd * (k * h), qd)
        return tau


@dataclass(frozen=True, kw_only=True)
class ExcitationRanges:
    """Random loads and commands of the data-generating test bench (one joint per channel)."""

    load_inertia: tuple[float, float] = (0.02, 0.4)
    """Link inertia about the joint, kg m^2."""
    gravity_torque: tuple[float, float] = (0.0, 15.0)
    """Amplitude m g l of a pendulum-like load torque, N m."""
    contact_torque: float = 40.0
    """External torques (stance-like) are drawn from U(-this, this), N m, half the time zero."""
    contact_duration: tuple[float, float] = (0.1, 0.6)
    """How long one external torque lasts, s."""
    command_offset: float = 1.0
    """Command centre drawn from U(-this, this), rad; re-drawn on random jumps."""
    sine_amplitude: float = 0.3
    """Each of three command sines has amplitude U(0, this), rad."""
    sine_frequency: tuple[float, float] = (0.2, 3.0)
    """Frequencies of the command sines, Hz."""
    jump_probability: float = 0.01
    """Per control tick, the chance that the command centre jumps (step responses, saturation)."""
    command_jitter: float = 0.02
    """Std of per-tick command noise, rad (policy jitter)."""


def generate_sea_dataset(seconds: float, seed: int, params: SeaParameters | None = None,
                         sample_period: float = 0.01, num_channels: int = 64,
                         ranges: ExcitationRanges | None = None) -> dict[str, np.ndarray]:
    """`seconds` of logs in total (split over `num_channels` independent test benches).

    Each channel is one drive coupled to a random load (inertia, pendulum torque,
    switching external torque) and driven by a random command (offset + sines +
    jumps + jitter) held over each sample period. Returns flat arrays keyed by
    DATASET_COLUMNS plus ``episode`` (the channel), each channel contiguous in time.
    """
    params = SeaParameters() if params is None else params
    ranges = ExcitationRanges() if ranges is None else ranges
    rng = np.random.default_rng(seed)
    c = num_channels
    n = max(3, round(seconds / sample_period / c))
    substeps = round(sample_period / params.time_step)
    h = params.time_step

    inertia = rng.uniform(*ranges.load_inertia, c)
    mgl = rng.uniform(*ranges.gravity_torque, c)
    amp = rng.uniform(0, ranges.sine_amplitude, (3, c))
    freq = rng.uniform(*ranges.sine_frequency, (3, c))
    phase = rng.uniform(0, 2 * np.pi, (3, c))
    centre = rng.uniform(-ranges.command_offset, ranges.command_offset, c)
    ext = np.zeros(c)
    ext_left = np.zeros(c)

    q = centre.copy()
    qd = np.zeros(c)
    drive = SeaDrive(params, c)
    drive.reset(q)
    log = {k: np.empty((c, n)) for k in DATASET_COLUMNS}
    for i in range(n):
        t = i * sample_period
        jump = rng.random(c) < ranges.jump_probability
        centre = np.where(jump, rng.uniform(-ranges.command_offset, ranges.command_offset, c), centre)
        q_des = centre + np.sum(amp * np.sin(2 * np.pi * freq * t + phase), axis=0) \
            + rng.normal(0, ranges.command_jitter, c)
        ext_left -= sample_period
        renew = ext_left <= 0
        ext = np.where(renew, rng.uniform(-ranges.contact_torque, ranges.contact_torque, c)
                       * (rng.random(c) < 0.5), ext)
        ext_left = np.where(renew, rng.uniform(*ranges.contact_duration, c), ext_left)

        log["q_des"][:, i], log["q"][:, i], log["qd"][:, i] = q_des, q, qd
        log["tau"][:, i] = drive.spring_torque(q, qd)
        for _ in range(substeps):
            tau_s = drive.integrate(q_des, q, qd)
            qdd = (tau_s + ext - mgl * np.sin(q) - 0.05 * qd) / inertia
            qd = qd + h * qdd
            q = q + h * qd

    noise = {"q": params.position_noise, "qd": params.velocity_noise, "tau": params.torque_noise}
    for key, std in noise.items():
        log[key] = log[key] + rng.normal(0, std, log[key].shape)
    out = {k: v.reshape(-1) for k, v in log.items()}
    out["episode"] = np.repeat(np.arange(c), n)
    return out


def write_dataset_csv(path: str | Path, data: dict[str, np.ndarray]) -> None:
    """Write a dataset (DATASET_COLUMNS, and ``episode`` when present) as CSV with a header."""
    columns = list(DATASET_COLUMNS) + (["episode"] if "episode" in data else [])
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(columns)
        for row in zip(*(data[k] for k in columns)):
            writer.writerow([repr(float(v)) if k != "episode" else int(v) for k, v in zip(columns, row)])
