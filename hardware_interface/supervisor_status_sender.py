"""The supervisor's status vector -> the supervisor status message: a pure translation."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from hardware_interface.lcmtypes import supervisor_status_t

# The `supervisor_status` vector port, in this order (the message's field names).
STATUS_FIELDS = ("mode", "latched_faults", "active_faults", "state_age", "operator_age", "heightmap_age", "ticks",
                 "states_accepted", "rejected_invalid", "rejected_joint_count", "rejected_utime",
                 "operator_messages", "commands_sent", "faults")
STATUS_SIZE = len(STATUS_FIELDS)
_FLOAT_FIELDS = ("state_age", "operator_age", "heightmap_age")


def status_dict(vector) -> dict:
    """The `supervisor_status` vector as {field: value} (ints for counters, modes and bits)."""
    v = np.asarray(vector, float)
    if v.shape != (STATUS_SIZE,):
        raise ValueError(f"supervisor_status: expected {STATUS_SIZE} values, got shape {v.shape}")
    return {name: float(x) if name in _FLOAT_FIELDS else int(round(x)) for name, x in zip(STATUS_FIELDS, v)}


class SupervisorStatusSender(LeafSystem):
    """Packs the ``supervisor_status`` vector (STATUS_FIELDS) into a ``supervisor_status_t``.

    seq is the supervisor's tick count, utime the diagram time in microseconds.

    .. pydrake_system::

        name: SupervisorStatusSender
        input_ports:
        - supervisor_status
        output_ports:
        - supervisor_status_message
    """

    def __init__(self):
        super().__init__()
        self._status = self.DeclareVectorInputPort("supervisor_status", STATUS_SIZE)
        self.DeclareAbstractOutputPort("supervisor_status_message", lambda: AbstractValue.Make(supervisor_status_t()),
                                       self.CalcStatusMessage)

    def CalcStatusMessage(self, context, output: AbstractValue):
        values = status_dict(self._status.Eval(context))
        msg = supervisor_status_t()
        msg.utime = int(round(context.get_time() * 1e6))
        msg.seq = values["ticks"]
        for name, value in values.items():
            setattr(msg, name, value)
        output.set_value(msg)
