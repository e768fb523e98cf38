"""Simulation adapter: the plant's robot state becomes the proprioceptive state a robot reports.

The proprioception layout (31) is the one the LCM state receiver produces on
hardware, so the controller sees the same port in both worlds:
base orientation quaternion wxyz (4), base angular velocity in the BASE frame
(3, what an IMU gyro measures), joint positions (12), joint velocities (12).
Base position and linear velocity (simulation-only truth) are dropped here and
never reach the actor's path.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

PROPRIOCEPTION_SIZE = 31
ROBOT_STATE_SIZE = 37


def quaternion_to_rotation(quat_wxyz: np.ndarray) -> np.ndarray:
    """R_WB (3x3) of a (not necessarily unit) quaternion wxyz.

    The closed form in numpy: it runs several times per control step, and going
    through pydrake's RotationMatrix(Quaternion) costs about 10x more.
    """
    w, x, y, z = np.asarray(quat_wxyz, float) / math.sqrt(float(np.dot(quat_wxyz, quat_wxyz)))
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def robot_state_to_proprioception(x: np.ndarray) -> np.ndarray:
    quat = x[0:4]
    R_WB = quaternion_to_rotation(quat)
    w_B = R_WB.T @ x[19:22]
    return np.concatenate([quat, w_B, x[7:19], x[25:37]])


class RobotStateToProprioception(LeafSystem):
    """Plant state of the robot (37) -> proprioception (31).

    .. pydrake_system::

        name: RobotStateToProprioception
        input_ports:
        - robot_state
        output_ports:
        - proprioception
    """

    def __init__(self):
        super().__init__()
        self.DeclareVectorInputPort("robot_state", ROBOT_STATE_SIZE)
        self.DeclareVectorOutputPort("proprioception", PROPRIOCEPTION_SIZE, self.CalcProprioception)

    def CalcProprioception(self, context, output: BasicVector):
        output.SetFromVector(robot_state_to_proprioception(self.get_input_port(0).Eval(context)))
