"""Operator command message -> velocity command and request, with validity: a pure translation."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem

from hardware_interface.lcmtypes import operator_command_t
from hardware_interface.messages import OPERATOR_REQUESTS, STATE_INVALID, STATE_NONE, STATE_OK
from systems.velocity_command_source import CommandRanges

OPERATOR_INFO_SIZE = 3  # [status code (STATE_NONE / OK / INVALID), seq, mode_request]


class LcmOperatorReceiver(LeafSystem):
    """Decodes the operator's command (which doubles as the heartbeat).

    - ``velocity_command`` (3): v_x, v_y, omega_z when the message is valid, else zero.
      Valid: finite, within the training command ranges (``CommandRanges``; the
      policy never saw faster commands), and a known mode request.
    - ``operator_info`` (3): [status code (hardware_interface.messages STATE_NONE for
      Drake's all-zero placeholder, STATE_OK, STATE_INVALID), seq, mode_request].

    No state and no I/O: heartbeat ages are tracked by the supervisor from the arrival
    of new sequence numbers, so operator and robot clocks need not agree.

    .. pydrake_system::

        name: LcmOperatorReceiver
        input_ports:
        - operator_command_message
        output_ports:
        - velocity_command
        - operator_info
    """

    def __init__(self, ranges: CommandRanges | None = None):
        super().__init__()
        ranges = CommandRanges() if ranges is None else ranges
        self._max = np.array([ranges.v_x_max, ranges.v_y_max, ranges.omega_z_max], float)
        self._message = self.DeclareAbstractInputPort("operator_command_message",
                                                      AbstractValue.Make(operator_command_t()))
        self.DeclareVectorOutputPort("velocity_command", 3, self.CalcVelocityCommand)
        self.DeclareVectorOutputPort("operator_info", OPERATOR_INFO_SIZE, self.CalcOperatorInfo)

    def classify(self, msg) -> int:
        if msg.seq == 0 and msg.mode_request == 0:
            return STATE_NONE
        v = np.asarray(msg.velocity_command, float)
        if msg.mode_request not in OPERATOR_REQUESTS or not np.all(np.isfinite(v)) or np.any(np.abs(v) > self._max):
            return STATE_INVALID
        return STATE_OK

    def CalcVelocityCommand(self, context, output: BasicVector):
        msg = self._message.Eval(context)
        ok = self.classify(msg) == STATE_OK
        output.SetFromVector(np.asarray(msg.velocity_command, float) if ok else np.zeros(3))

    def CalcOperatorInfo(self, context, output: BasicVector):
        msg = self._message.Eval(context)
        output.SetFromVector([float(self.classify(msg)), float(msg.seq), float(msg.mode_request)])
