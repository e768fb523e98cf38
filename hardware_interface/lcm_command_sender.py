"""The supervisor's joint command vector -> the joint command message: a pure translation."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from hardware_interface.joint_order import vendor_permutation
from hardware_interface.lcmtypes import joint_command_t
from hardware_interface.messages import make_joint_command
from models.morphology import NUM_JOINTS

# The `joint_command` vector port: mode, then q_des, qd_des, kp, kd, tau_ff (12 each).
JOINT_COMMAND_FIELDS = ("q_des", "qd_des", "kp", "kd", "tau_ff")
JOINT_COMMAND_SIZE = 1 + len(JOINT_COMMAND_FIELDS) * NUM_JOINTS


def split_joint_command(vector) -> tuple[int, dict[str, np.ndarray]]:
    """(mode, {field: 12-vector}) of a `joint_command` vector."""
    v = np.asarray(vector, float)
    if v.shape != (JOINT_COMMAND_SIZE,):
        raise ValueError(f"joint_command: expected {JOINT_COMMAND_SIZE} values, got shape {v.shape}")
    return int(round(v[0])), {name: v[1 + i * NUM_JOINTS: 1 + (i + 1) * NUM_JOINTS]
                              for i, name in enumerate(JOINT_COMMAND_FIELDS)}


class LcmCommandSender(LeafSystem):
    """Packs the supervisor's command into a ``joint_command_t`` for Drake's LcmPublisherSystem.

    - input ``joint_command`` (61): mode (joint_command_t.MODE_*), q_des, qd_des, kp, kd,
      tau_ff (12 each, policy joint order).
    - input ``command_sequence`` (2): [seq, seq of the robot state it answers].
    - output ``joint_command_message``: utime = the diagram time (which follows the
      robot's utime) in microseconds. ``joint_order`` as in LcmStateReceiver.

    No state and no I/O of its own.

    .. pydrake_system::

        name: LcmCommandSender
        input_ports:
        - joint_command
        - command_sequence
        output_ports:
        - joint_command_message
    """

    def __init__(self, joint_order: str = "policy"):
        super().__init__()
        self._inverse = np.argsort(vendor_permutation(joint_order))  # policy -> vendor order
        self._command = self.DeclareVectorInputPort("joint_command", JOINT_COMMAND_SIZE)
        self._sequence = self.DeclareVectorInputPort("command_sequence", 2)
        self.DeclareAbstractOutputPort("joint_command_message", lambda: AbstractValue.Make(joint_command_t()),
                                       self.CalcJointCommandMessage)

    def CalcJointCommandMessage(self, context, output: AbstractValue):
        mode, fields = split_joint_command(self._command.Eval(context))
        seq, state_seq = (int(round(x)) for x in self._sequence.Eval(context))
        fields = {name: value[self._inverse] for name, value in fields.items()}
        output.set_value(make_joint_command(int(round(context.get_time() * 1e6)), seq, state_seq, mode, **fields))
