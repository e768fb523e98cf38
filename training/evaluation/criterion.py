"""The success criterion of an evaluation segment (SR* counts the segments that pass it).

A segment succeeds when both hold:

1. **No failure** for its whole duration, as the monitor defines it
   (diagrams/monitor.py): finite state, no ground contact of a non-foot
   geometry, no self-collision, base above half its nominal standing height
   (measured from the ground under the base), base tilt at most 30 degrees.
   The first failure ends the segment.
2. **Tracking**: for every command interval (the command is resampled every
   ``resample_period``), over the samples taken ``settle_time`` or more after
   the interval began, the mean planar velocity error
   ``|v_cmd,xy - v_B,xy|`` is at most ``linear_abs + linear_rel |v_cmd,xy|``
   and the mean yaw-rate error ``|w_cmd - w_z|`` at most
   ``yaw_abs + yaw_rel |w_cmd|`` (base-frame velocities).

A robot that stands still under a zero command passes; one that stands still
under a command faster than ``linear_abs / (1 - linear_rel)`` (0.4 m/s by
default) or turning faster than ``yaw_abs / (1 - yaw_rel)`` (0.6 rad/s) fails.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(kw_only=True)
class SuccessCriterion:
    """Thresholds of the tracking part of the success criterion (see the module docstring)."""

    settle_time: float = 1.0
    """Seconds after each command change that are not judged (the robot accelerates), in [0, resample period)."""
    linear_abs: float = 0.2
    """Absolute allowance on the mean planar velocity error, m/s (>= 0)."""
    linear_rel: float = 0.5
    """Allowance on the planar velocity error per m/s of commanded speed, in [0, 1)."""
    yaw_abs: float = 0.3
    """Absolute allowance on the mean yaw-rate error, rad/s (>= 0)."""
    yaw_rel: float = 0.5
    """Allowance on the yaw-rate error per rad/s of commanded yaw rate, in [0, 1)."""
    require_tracking: bool = True
    """False: only the no-failure part counts (a pure survival rate)."""

    def __post_init__(self):
        for name in ("settle_time", "linear_abs", "yaw_abs"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ValueError(f"{name}: must be a finite number >= 0, got {v!r}")
        for name in ("linear_rel", "yaw_rel"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and 0 <= v < 1):
                raise ValueError(f"{name}: must be in [0, 1), got {v!r}")


def command_intervals(times: np.ndarray, period: float, settle_time: float) -> tuple[np.ndarray, np.ndarray]:
    """(interval index, settled mask) of sample `times` (s from the segment start): the command interval
    of `period` s each sample lies in, and whether it lies `settle_time` or more into that interval."""
    times = np.asarray(times, float)
    index = np.floor((times - 1e-9) / period).astype(int)
    return index, times - index * period >= settle_time - 1e-9


def judge_tracking(times: np.ndarray, commands: np.ndarray, velocities: np.ndarray, period: float,
                   criterion: SuccessCriterion) -> tuple[str, list[dict]]:
    """The tracking verdict ("" = passed, else why) and per-interval statistics.

    `times` (N,) are sample times from the segment start, `commands` (N, 3) the
    commands in effect, `velocities` (N, 3) the base-frame [v_x, v_y, w_z].
    """
    if criterion.settle_time >= period:
        raise ValueError(f"settle_time: must be below the command resample period ({period} s), "
                         f"got {criterion.settle_time!r}")
    times, commands, velocities = (np.asarray(a, float) for a in (times, commands, velocities))
    intervals, verdict = [], ""
    if times.size == 0:
        return verdict, intervals
    index, settled = command_intervals(times, period, criterion.settle_time)
    for k in np.unique(index):
        mask = (index == k) & settled
        if not mask.any():
            continue
        cmd, vel = commands[mask], velocities[mask]
        linear = float(np.mean(np.linalg.norm(cmd[:, :2] - vel[:, :2], axis=1)))
        yaw = float(np.mean(np.abs(cmd[:, 2] - vel[:, 2])))
        speed = float(np.mean(np.linalg.norm(cmd[:, :2], axis=1)))
        turn = float(np.mean(np.abs(cmd[:, 2])))
        linear_limit = criterion.linear_abs + criterion.linear_rel * speed
        yaw_limit = criterion.yaw_abs + criterion.yaw_rel * turn
        ok = linear <= linear_limit and yaw <= yaw_limit
        intervals.append({"interval": int(k), "command": cmd[-1].tolist(), "linear_error": linear,
                          "linear_limit": linear_limit, "yaw_error": yaw, "yaw_limit": yaw_limit, "passed": ok})
        if not ok and not verdict:
            what = (f"planar velocity error {linear:.3f} > {linear_limit:.3f} m/s" if linear > linear_limit
                    else f"yaw-rate error {yaw:.3f} > {yaw_limit:.3f} rad/s")
            verdict = f"tracking: {what} in command interval {int(k)}"
    return verdict, intervals
