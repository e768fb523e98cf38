"""Velocity-command tracking error of a closed loop, sampled at the monitor's checks."""

from __future__ import annotations

import numpy as np

from systems.proprioception import quaternion_to_rotation


class TrackingError:
    """Accumulates |v_cmd_xy - v_xy| (base frame) and |omega_cmd - omega_z| over checks."""

    def __init__(self, closed_loop_diagram):
        self._state = closed_loop_diagram.GetOutputPort("robot_state")
        self._command = closed_loop_diagram.GetOutputPort("velocity_command")
        self._linear, self._yaw = [], []

    def accumulate(self, context) -> None:
        x = self._state.Eval(context)
        cmd = self._command.Eval(context)
        R_WB = quaternion_to_rotation(x[0:4])
        v_B = R_WB.T @ x[22:25]
        w_B = R_WB.T @ x[19:22]
        self._linear.append(float(np.linalg.norm(cmd[:2] - v_B[:2])))
        self._yaw.append(float(abs(cmd[2] - w_B[2])))

    def summary(self) -> dict:
        if not self._linear:
            return {"linear_m_s": None, "yaw_rad_s": None, "samples": 0}
        return {"linear_m_s": float(np.mean(self._linear)), "yaw_rad_s": float(np.mean(self._yaw)),
                "samples": len(self._linear)}
