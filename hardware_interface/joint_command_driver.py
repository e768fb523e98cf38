"""The simulated robot's joint driver: runs the received joint command at the physics rate."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, EventStatus, LeafSystem

from hardware_interface.lcmtypes import joint_command_t
from hardware_interface.messages import JOINT_COMMAND_MODES
from models.morphology import NUM_JOINTS, Morphology
from systems.proprioception import ROBOT_STATE_SIZE

# The `driver_counters` output, in this order.
DRIVER_COUNTERS = ("commands_received", "rejected_malformed", "rejected_invalid", "timeout_steps")


@dataclass(frozen=True)
class DriverCheck:
    """What the driver concludes about the command message now on its input."""

    usable: bool
    reason: str  # "ok", "none" (Drake's placeholder), "malformed", "invalid" or "timeout"


class JointCommandDriver(LeafSystem):
    """What a robot's motor driver does with a joint_command_t, evaluated at every physics step.

    HOLD / PD: tau = kp (q_des - q) + kd (qd_des - qd) + tau_ff; DAMP: tau = -kd qd; both
    clipped to the morphology's torque limits. The gains, targets and mode are the
    message's own, so it is the supervisor's command that the simulated joints feel
    (the plant's built-in PD would use fixed gains). Without a usable command
    (nothing received yet: Drake's all-zero placeholder; a malformed or non-finite one;
    or one older than ``command_timeout``) the driver damps with the morphology's kd,
    as robot drivers do when their controller goes silent.

    A periodic update at ``time_step`` counts each new command seq (received, rejected
    as malformed or invalid) and the physics steps spent in the timeout damping; the
    counts are state in the Context (output ``driver_counters``, DRIVER_COUNTERS order).

    .. pydrake_system::

        name: JointCommandDriver
        input_ports:
        - joint_command_message
        - robot_state
        output_ports:
        - joint_torques
        - driver_counters
    """

    def __init__(self, morphology: Morphology, time_step: float, command_timeout: float = 0.1):
        super().__init__()
        for name, value in (("time_step", time_step), ("command_timeout", command_timeout)):
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name}: must be > 0 s, got {value!r}")
        self._timeout = float(command_timeout)
        self._tmax = np.asarray(morphology.torque_limit, float)
        self._kd_default = np.asarray(morphology.kd, float)
        self._message = self.DeclareAbstractInputPort("joint_command_message", AbstractValue.Make(joint_command_t()))
        self._state = self.DeclareVectorInputPort("robot_state", ROBOT_STATE_SIZE)
        self.DeclareVectorOutputPort("joint_torques", NUM_JOINTS, self.CalcJointTorques)
        self._counters = self.DeclareDiscreteState(len(DRIVER_COUNTERS) + 1)  # + last seq seen
        self.DeclarePeriodicDiscreteUpdateEvent(time_step, 0.0, self.DoCountCommands)
        self.DeclareVectorOutputPort("driver_counters", len(DRIVER_COUNTERS), self.CalcDriverCounters,
                                     prerequisites_of_calc={self.xd_ticket()})

    def check(self, msg, t: float) -> DriverCheck:
        if msg.seq == 0 and msg.mode == 0:
            return DriverCheck(False, "none")
        arrays = [msg.q_des, msg.qd_des, msg.kp, msg.kd, msg.tau_ff]
        if msg.num_joints != NUM_JOINTS or any(len(a) != NUM_JOINTS for a in arrays) or \
                msg.mode not in JOINT_COMMAND_MODES:
            return DriverCheck(False, "malformed")
        values = np.concatenate([np.asarray(a, float) for a in arrays])
        if not np.all(np.isfinite(values)) or min(msg.kp) < 0 or min(msg.kd) < 0:
            return DriverCheck(False, "invalid")
        if t - msg.utime / 1e6 > self._timeout:
            return DriverCheck(False, "timeout")
        return DriverCheck(True, "ok")

    def CalcJointTorques(self, context, output: BasicVector):
        msg, x = self._message.Eval(context), self._state.Eval(context)
        q, qd = x[7:19], x[25:37]
        if not self.check(msg, context.get_time()).usable:
            tau = -self._kd_default * qd
        elif msg.mode == joint_command_t.MODE_DAMP:
            tau = -np.asarray(msg.kd, float) * qd
        else:
            tau = (np.asarray(msg.kp, float) * (np.asarray(msg.q_des, float) - q)
                   + np.asarray(msg.kd, float) * (np.asarray(msg.qd_des, float) - qd) + np.asarray(msg.tau_ff, float))
        output.SetFromVector(np.clip(tau, -self._tmax, self._tmax))

    def DoCountCommands(self, context, discrete_state) -> EventStatus:
        counts = context.get_discrete_state(self._counters).value().copy()
        msg = self._message.Eval(context)
        verdict = self.check(msg, context.get_time())
        if verdict.reason != "none" and msg.seq != counts[-1]:
            counts[-1] = msg.seq
            index = {"malformed": 1, "invalid": 2}.get(verdict.reason, 0)
            counts[index] += 1
        if verdict.reason == "timeout":
            counts[3] += 1
        discrete_state.get_mutable_vector(self._counters).SetFromVector(counts)
        return EventStatus.Succeeded()

    def CalcDriverCounters(self, context, output: BasicVector):
        output.SetFromVector(context.get_discrete_state(self._counters).value()[:len(DRIVER_COUNTERS)])
