"""The tracking floor: the velocity-tracking RMSE that no controller can beat in an evaluation protocol.

The protocols jump the command every ``resample_period`` (4 s) to a fresh uniform draw, and the RMSE
columns pool every sample, the response to each jump included. A body cannot change its velocity
instantly: on flat ground the ground's horizontal force is at most mu times the weight, so its centre of
mass accelerates horizontally at most ``mu g`` (6.87 m/s^2 at the protocols' mu = 0.7). This module
replays a protocol's command streams (the same seeds and draws as :mod:`training.evaluation.protocols`,
no simulation) through an *ideal tracker*: a velocity that moves towards the command in effect at its
acceleration limit and holds it exactly once there. Its RMSE, sampled as the segments sample (every
``check_period`` from the first check on, the robot at rest at t = 0), is the floor a controller's RMSE
cannot go below at that acceleration.

Each component has its own floor: v_x's ideal tracker spends the whole acceleration limit on v_x (a
controller minimising only v_x's error could), so the floor of each component is a lower bound on that
component's RMSE alone; the planar floor moves (v_x, v_y) along the straight line to the command, the
fastest way to shrink the planar error. The bounds are loose on purpose: turning while walking needs a
centripetal acceleration too, the base is not the centre of mass, and a gait cannot spend the friction
limit on every step, so a real robot's floor lies above these.
"""

from __future__ import annotations

import numpy as np

from systems.velocity_command_source import CommandRanges, draw_command

GRAVITY = 9.81


def sample_times(seconds: float, check_period: float) -> np.ndarray:
    """The check times of a segment (diagrams/monitor.run_monitored): k * check_period, k = 1, 2, ...,
    the last clipped to `seconds`."""
    if not (seconds > 0 and check_period > 0):
        raise ValueError(f"seconds, check_period: must be > 0, got {seconds!r}, {check_period!r}")
    n = int(np.ceil(seconds / check_period - 1e-9))
    return np.minimum(np.arange(1, n + 1) * check_period, seconds)


def command_stream(ranges: CommandRanges, seed: int, times: np.ndarray) -> np.ndarray:
    """(N, 3) commands in effect over (t_{n-1}, t_n] for sample times `times` (VelocityCommandSource: draw k
    from ``k * resample_period`` on; an event at t takes effect after t, as the segment's check at t reads)."""
    index = np.maximum(0, np.floor((np.asarray(times, float) - 1e-9) / ranges.resample_period).astype(int))
    draws = {k: draw_command(ranges, seed, k) for k in np.unique(index)}
    return np.array([draws[k] for k in index]).reshape(-1, 3)


def ideal_tracking(times: np.ndarray, commands: np.ndarray, acceleration: float) -> np.ndarray:
    """Velocities (N, D) of the ideal tracker of `commands` (N, D) at `times` (N,), from rest at t = 0: over
    each (t_{n-1}, t_n] it moves straight towards that interval's command at `acceleration` (norm over the D
    columns) until it is there. D = 1 gives one component's floor, D = 2 the planar one."""
    if not (np.isfinite(acceleration) and acceleration > 0):
        raise ValueError(f"acceleration: must be a finite number > 0, got {acceleration!r}")
    times = np.asarray(times, float)
    commands = np.asarray(commands, float).reshape(len(times), -1)
    v = np.zeros(commands.shape[1])
    out = np.empty_like(commands)
    previous = 0.0
    for n, (t, c) in enumerate(zip(times, commands)):
        gap = c - v
        reach = acceleration * (t - previous)
        norm = float(np.linalg.norm(gap))
        v = c.copy() if norm <= reach else v + gap * (reach / norm)
        out[n] = v
        previous = t
    return out


def tracking_floor(ranges: CommandRanges, seeds, acceleration: float, yaw_acceleration: float | None = None,
                   seconds: float = 20.0, check_period: float = 0.02) -> dict:
    """The floor RMSEs over the segments of `seeds` (squared errors pooled over every sample, as the
    reports pool them): ``v_x``, ``v_y``, ``planar`` at linear `acceleration` (m/s^2) and, given
    `yaw_acceleration` (rad/s^2), ``v_yaw``; ``samples``, ``segments``."""
    times = sample_times(seconds, check_period)
    sums = {"v_x": 0.0, "v_y": 0.0, "planar": 0.0, "v_yaw": 0.0}
    seeds = [int(s) for s in seeds]
    if not seeds:
        raise ValueError("seeds: needs at least one segment seed")
    for seed in seeds:
        c = command_stream(ranges, seed, times)
        for i, name in enumerate(("v_x", "v_y")):
            sums[name] += float(np.sum((c[:, i] - ideal_tracking(times, c[:, i:i + 1], acceleration)[:, 0]) ** 2))
        sums["planar"] += float(np.sum((c[:, :2] - ideal_tracking(times, c[:, :2], acceleration)) ** 2))
        if yaw_acceleration is not None:
            sums["v_yaw"] += float(np.sum((c[:, 2] - ideal_tracking(times, c[:, 2:3], yaw_acceleration)[:, 0]) ** 2))
    samples = len(seeds) * len(times)
    out = {name: float(np.sqrt(total / samples)) for name, total in sums.items()}
    if yaw_acceleration is None:
        del out["v_yaw"]
    return {**out, "acceleration": float(acceleration), "yaw_acceleration": yaw_acceleration,
            "samples": samples, "segments": len(seeds)}
