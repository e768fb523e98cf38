"""Velocity-command tracking of a closed loop, sampled at the monitor's checks.

Errors are command minus base velocity in the base frame, (v_x, v_y, omega_z),
the quantities ``ppal evaluate``'s tracking RMSE uses (training/evaluation/segment.py),
over every sample: transients after a command change count, as they do there.
"""

from __future__ import annotations

import math

import numpy as np

from systems.proprioception import quaternion_to_rotation

AXES = ("v_x", "v_y", "v_yaw")


class TrackingRecorder:
    """Records (t, command, base-frame [v_x, v_y, omega_z]) at every call of :meth:`accumulate`."""

    def __init__(self, closed_loop_diagram):
        self._state = closed_loop_diagram.GetOutputPort("robot_state")
        self._command = closed_loop_diagram.GetOutputPort("velocity_command")
        self.times, self.commands, self.velocities = [], [], []

    def accumulate(self, context) -> None:
        x = self._state.Eval(context)
        R_WB = quaternion_to_rotation(x[0:4])
        v_B, w_B = R_WB.T @ x[22:25], R_WB.T @ x[19:22]
        self.times.append(float(context.get_time()))
        self.commands.append(np.array(self._command.Eval(context), float))
        self.velocities.append(np.array([v_B[0], v_B[1], w_B[2]]))

    def arrays(self, until: float = math.inf):
        """(times (N,), commands (N, 3), velocities (N, 3)) of the samples at or before `until`."""
        t = np.asarray(self.times, float)
        keep = t <= until + 1e-9
        return (t[keep], np.asarray(self.commands, float).reshape(-1, 3)[keep],
                np.asarray(self.velocities, float).reshape(-1, 3)[keep])

    def summary(self, schedule=None, until: float = math.inf) -> dict:
        """RMSE per axis over all samples (up to `until`, e.g. a fall), the mean planar and yaw-rate
        errors, and with a CommandSchedule the same per phase."""
        t, c, v = self.arrays(until)
        out = _errors(c, v)
        if schedule is not None:
            index = schedule.phase_index(t)  # a phase owns [start, end): the source switches at the start
            out["phases"] = [{"name": p.name, "command": list(map(float, p.command)),
                              "mean_velocity": (v[index == i].mean(axis=0).tolist() if np.any(index == i)
                                                else None),
                              **_errors(c[index == i], v[index == i])}
                             for i, p in enumerate(schedule.phases)]
        return out


def _errors(commands: np.ndarray, velocities: np.ndarray) -> dict:
    n = len(commands)
    if n == 0:
        return {"samples": 0, **{f"rmse_{a}": None for a in AXES}, "mean_linear_error": None,
                "mean_yaw_error": None}
    e = commands - velocities
    return {"samples": n, **{f"rmse_{a}": float(np.sqrt(np.mean(e[:, i] ** 2))) for i, a in enumerate(AXES)},
            "mean_linear_error": float(np.mean(np.linalg.norm(e[:, :2], axis=1))),
            "mean_yaw_error": float(np.mean(np.abs(e[:, 2])))}
