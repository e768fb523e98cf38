"""Robot state message -> the controller's proprioception, with validity: a pure translation."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem

from hardware_interface.joint_order import vendor_permutation
from hardware_interface.lcmtypes import robot_state_t
from hardware_interface.messages import NUM_FEET, STATE_INVALID, STATE_JOINT_COUNT, STATE_NONE, STATE_OK
from hardware_interface.state_limits import StateLimits
from models.morphology import NUM_JOINTS, Morphology
from systems.proprioception import PROPRIOCEPTION_SIZE

STATE_INFO_SIZE = 3  # [status code (messages.STATE_*), seq, utime in s]


class LcmStateReceiver(LeafSystem):
    """Decodes the robot state message on its input into the proprioception the controller reads.

    It only translates: no state, no I/O (Drake's LcmSubscriberSystem feeds it). Each
    output is a function of the message now on the input:

    - ``proprioception`` (31): quaternion wxyz, gyro (base frame), q, qd — the layout of
      systems/proprioception.py. When the message is not valid (Drake's all-zero
      placeholder before the first message, a wrong joint count, NaN or out-of-range
      values) it is a safe placeholder instead (identity orientation, zero rates, the
      nominal pose), so garbage never enters the controller; the supervisor, which reads
      ``state_info``, then never forwards what the controller makes of it.
    - ``joint_torques`` (12): measured torques (0 when not valid).
    - ``foot_contacts`` (4): 1 / 0 per foot, LF RF LH RH; -1 when the robot does not report them.
    - ``state_info`` (3): [status code (hardware_interface.messages STATE_NONE / OK /
      JOINT_COUNT / INVALID), seq, utime in s].

    ``joint_order`` names the order the message's joints are in (``policy`` for this
    project's drivers, ``unitree`` for a bridge that forwards Unitree's order unchanged);
    outputs are always in the policy's order.

    .. pydrake_system::

        name: LcmStateReceiver
        input_ports:
        - robot_state_message
        output_ports:
        - proprioception
        - joint_torques
        - foot_contacts
        - state_info
    """

    def __init__(self, morphology: Morphology, limits: StateLimits | None = None, joint_order: str = "policy"):
        super().__init__()
        self._limits = StateLimits() if limits is None else limits
        self._bounds = self._limits.bounds(morphology)
        self._permutation = vendor_permutation(joint_order)
        self._placeholder = np.concatenate([[1.0, 0, 0, 0], np.zeros(3), np.asarray(morphology.nominal_q, float),
                                            np.zeros(NUM_JOINTS)])
        self._message = self.DeclareAbstractInputPort("robot_state_message", AbstractValue.Make(robot_state_t()))
        self.DeclareVectorOutputPort("proprioception", PROPRIOCEPTION_SIZE, self.CalcProprioception)
        self.DeclareVectorOutputPort("joint_torques", NUM_JOINTS, self.CalcJointTorques)
        self.DeclareVectorOutputPort("foot_contacts", NUM_FEET, self.CalcFootContacts)
        self.DeclareVectorOutputPort("state_info", STATE_INFO_SIZE, self.CalcStateInfo)

    def classify(self, msg) -> int:
        """STATE_* code of `msg` (public so tests and tools can check a message the same way)."""
        if msg.seq == 0 and msg.utime == 0:
            return STATE_NONE
        n = msg.num_joints
        if n != NUM_JOINTS or not (len(msg.q) == len(msg.qd) == len(msg.tau) == n):
            return STATE_JOINT_COUNT
        if msg.num_feet not in (0, NUM_FEET) or len(msg.foot_contact) != msg.num_feet:
            return STATE_JOINT_COUNT
        quat, gyro = np.asarray(msg.quaternion, float), np.asarray(msg.gyro, float)
        arrays = {name: np.asarray(getattr(msg, name), float)[self._permutation] for name in ("q", "qd", "tau")}
        values = np.concatenate([quat, gyro, *arrays.values()])
        if not np.all(np.isfinite(values)):
            return STATE_INVALID
        if abs(np.linalg.norm(quat) - 1.0) > self._limits.quaternion_norm_tolerance:
            return STATE_INVALID
        if np.any(np.abs(gyro) > self._limits.max_gyro):
            return STATE_INVALID
        for name, (low, high) in self._bounds.items():
            if np.any(arrays[name] < low) or np.any(arrays[name] > high):
                return STATE_INVALID
        return STATE_OK

    def _valid_message(self, context):
        msg = self._message.Eval(context)
        return msg if self.classify(msg) == STATE_OK else None

    def CalcProprioception(self, context, output: BasicVector):
        msg = self._valid_message(context)
        if msg is None:
            output.SetFromVector(self._placeholder)
            return
        quat = np.asarray(msg.quaternion, float)
        output.SetFromVector(np.concatenate([quat / np.linalg.norm(quat), msg.gyro,
                                             np.asarray(msg.q, float)[self._permutation],
                                             np.asarray(msg.qd, float)[self._permutation]]))

    def CalcJointTorques(self, context, output: BasicVector):
        msg = self._valid_message(context)
        output.SetFromVector(np.zeros(NUM_JOINTS) if msg is None else np.asarray(msg.tau, float)[self._permutation])

    def CalcFootContacts(self, context, output: BasicVector):
        msg = self._valid_message(context)
        if msg is None or msg.num_feet != NUM_FEET:
            output.SetFromVector(-np.ones(NUM_FEET))
        else:
            output.SetFromVector(np.asarray(msg.foot_contact, float))

    def CalcStateInfo(self, context, output: BasicVector):
        msg = self._message.Eval(context)
        output.SetFromVector([float(self.classify(msg)), float(msg.seq), msg.utime / 1e6])
