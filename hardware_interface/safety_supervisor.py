"""The safety supervisor between the controller and the command sender."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import EventStatus, LeafSystem

from hardware_interface.lcm_heightmap_receiver import HEIGHTMAP_INFO_SIZE
from hardware_interface.lcm_operator_receiver import OPERATOR_INFO_SIZE
from hardware_interface.lcm_state_receiver import STATE_INFO_SIZE
from hardware_interface.lcmtypes import joint_command_t as J
from hardware_interface.lcmtypes import operator_command_t as O
from hardware_interface.lcmtypes import supervisor_status_t as S
from hardware_interface.messages import STATE_JOINT_COUNT, STATE_NONE, STATE_OK
from hardware_interface.supervisor_status_sender import STATUS_FIELDS, STATUS_SIZE
from models.morphology import NUM_JOINTS, Morphology
from systems.proprioception import PROPRIOCEPTION_SIZE


@dataclass(frozen=True)
class SupervisorConfig:
    """Safety settings; the defaults are what `ppal deploy` uses."""

    control_period: float = 0.01
    """The controller's period, s (> 0)."""
    stale_state_limit: float | None = None
    """A robot state older than this (s) is stale -> damping; None: 2 control periods."""
    soft_start_duration: float = 1.0
    """Ramp from the measured pose to the nominal pose, s (> 0)."""
    soft_start_gain_scale: float = 0.3
    """Gains at the start of the ramp as a fraction of the morphology's (0, 1]; they rise to 1."""
    require_operator: bool = True
    """Wait for operator commands and damp when their heartbeat stops."""
    operator_timeout: float = 0.5
    """Operator heartbeat loss after this many seconds without a new message (> 0)."""
    heightmap_timeout: float = 0.5
    """PPAL only: a heightmap older than this (s) is a fault (> 0; scans come at 5 Hz)."""
    damping_gain_scale: float = 1.0
    """kd in damping mode as a multiple of the morphology's kd (> 0)."""
    policy_range_margin: float = 0.5
    """A policy target farther than this (rad) outside the joint limits is a fault; closer is clamped (>= 0)."""

    def __post_init__(self):
        positive = ("control_period", "soft_start_duration", "operator_timeout", "heightmap_timeout",
                    "damping_gain_scale")
        for name in positive:
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"{name}: must be > 0, got {value!r}")
        if self.stale_state_limit is not None and not (np.isfinite(self.stale_state_limit)
                                                       and self.stale_state_limit > 0):
            raise ValueError(f"stale_state_limit: must be > 0 s or None, got {self.stale_state_limit!r}")
        if not (np.isfinite(self.soft_start_gain_scale) and 0 < self.soft_start_gain_scale <= 1):
            raise ValueError(f"soft_start_gain_scale: must be in (0, 1], got {self.soft_start_gain_scale!r}")
        if not (np.isfinite(self.policy_range_margin) and self.policy_range_margin >= 0):
            raise ValueError(f"policy_range_margin: must be >= 0 rad, got {self.policy_range_margin!r}")

    @property
    def stale_limit(self) -> float:
        return 2 * self.control_period if self.stale_state_limit is None else self.stale_state_limit


# Slots of the `memory` discrete state group.
_MEMORY = ("last_state_seq", "last_state_utime", "last_operator_seq", "last_operator_arrival", "last_request",
           "last_heightmap_seq", "last_heightmap_arrival", "soft_start_t0", "last_command_time")
_M = {name: i for i, name in enumerate(_MEMORY)}
_ST = {name: i for i, name in enumerate(STATUS_FIELDS)}
# Ages are compared with one microsecond (the utime resolution) of slack: the hardware loop ticks
# half a microsecond after the state's utime, and a limit of exactly 2 periods must not trip on that.
_TIME_EPS = 1e-6


class SafetySupervisor(LeafSystem):
    """Soft start, fault detection and latching, clamps: what reaches the robot's joints.

    Each tick (a forced discrete update: the hardware loop ticks it once per robot state
    message and on its watchdog when states stop) it

    1. counts the robot state if its seq is new: accepted, or rejected as invalid
       (NaN / out of range), wrong joint count or non-increasing utime;
    2. flags a stale state (no accepted state for ``stale_limit``), operator heartbeat
       loss, e-stop, a malformed operator message, a missing / stale / invalid heightmap
       (PPAL) and a NaN or far out-of-range policy output;
    3. latches every fault (``latched_faults``) until an operator RESET arrives while no
       fault is active, then soft-starts again from the measured pose;
    4. picks the command: damping (no valid state yet, or any fault latched: tau = -kd qd);
       soft start (targets ramp linearly from the measured pose q0 to the nominal pose
       over ``soft_start_duration`` while the gains rise from ``soft_start_gain_scale``
       to the morphology's); the policy's targets (RUNNING); or the nominal pose
       (HOLD, on operator request). Every non-damping target is clamped to the joint
       limits, to a step of at most ``velocity_limit * dt`` from the previous target, and
       so that the PD torque at the measured state stays within the torque limits.

    Counters, latched faults, the ramp's start and the last command live in the Context.

    Inputs: ``joint_position_command`` (12, the policy's q_des), ``proprioception`` (31)
    and ``state_info`` (3) from LcmStateReceiver, ``operator_info`` (3) from
    LcmOperatorReceiver, ``heightmap_info`` (2, declared with ``use_heightmap``).
    Outputs: ``joint_command`` (61, see LcmCommandSender), ``command_sequence`` (2),
    ``supervisor_status`` (STATUS_FIELDS), all held state.

    .. pydrake_system::

        name: SafetySupervisor
        input_ports:
        - joint_position_command
        - proprioception
        - state_info
        - operator_info
        - heightmap_info (use_heightmap only)
        output_ports:
        - joint_command
        - command_sequence
        - supervisor_status
    """

    def __init__(self, morphology: Morphology, config: SupervisorConfig | None = None, use_heightmap: bool = False):
        super().__init__()
        self._config = SupervisorConfig() if config is None else config
        m = morphology
        self._lower, self._upper = np.asarray(m.joint_lower, float), np.asarray(m.joint_upper, float)
        self._vmax, self._tmax = np.asarray(m.velocity_limit, float), np.asarray(m.torque_limit, float)
        self._kp, self._kd = np.asarray(m.kp, float), np.asarray(m.kd, float)
        self._nominal = np.asarray(m.nominal_q, float)
        self._use_heightmap = bool(use_heightmap)

        self._policy = self.DeclareVectorInputPort("joint_position_command", NUM_JOINTS)
        self._proprio = self.DeclareVectorInputPort("proprioception", PROPRIOCEPTION_SIZE)
        self._state_info = self.DeclareVectorInputPort("state_info", STATE_INFO_SIZE)
        self._operator_info = self.DeclareVectorInputPort("operator_info", OPERATOR_INFO_SIZE)
        self._heightmap_info = (self.DeclareVectorInputPort("heightmap_info", HEIGHTMAP_INFO_SIZE)
                                if self._use_heightmap else None)

        status0 = np.zeros(STATUS_SIZE)
        status0[_ST["mode"]] = S.MODE_WAITING
        status0[[_ST["state_age"], _ST["operator_age"], _ST["heightmap_age"]]] = -1.0
        memory0 = np.zeros(len(_MEMORY))
        memory0[[_M["last_state_utime"], _M["last_operator_arrival"], _M["last_heightmap_arrival"],
                 _M["soft_start_t0"], _M["last_command_time"]]] = -1.0
        self._status = self.DeclareDiscreteState(status0)
        self._command = self.DeclareDiscreteState(self._damping_command(self._nominal))
        self._sequence = self.DeclareDiscreteState(2)
        self._memory = self.DeclareDiscreteState(memory0)
        self._q0 = self.DeclareDiscreteState(self._nominal)
        self.DeclareForcedDiscreteUpdateEvent(self.DoSupervise)
        self.DeclareStateOutputPort("joint_command", self._command)
        self.DeclareStateOutputPort("command_sequence", self._sequence)
        self.DeclareStateOutputPort("supervisor_status", self._status)

    @property
    def config(self) -> SupervisorConfig:
        return self._config

    def _damping_command(self, q) -> np.ndarray:
        return np.concatenate([[J.MODE_DAMP], q, np.zeros(NUM_JOINTS), np.zeros(NUM_JOINTS),
                               self._config.damping_gain_scale * self._kd, np.zeros(NUM_JOINTS)])

    def DoSupervise(self, context, discrete_state) -> EventStatus:
        cfg, t = self._config, context.get_time()
        status = context.get_discrete_state(self._status).value().copy()
        memory = context.get_discrete_state(self._memory).value().copy()
        last_command = context.get_discrete_state(self._command).value()
        q0 = context.get_discrete_state(self._q0).value().copy()
        proprio = self._proprio.Eval(context)
        q, qd = proprio[7:19], proprio[19:31]
        mode = int(status[_ST["mode"]])
        latched = int(status[_ST["latched_faults"]])
        active = 0

        # 1. The robot state: count each new message once, by verdict.
        code, seq, utime = self._state_info.Eval(context)
        if code != STATE_NONE and seq != memory[_M["last_state_seq"]]:
            memory[_M["last_state_seq"]] = seq
            if code == STATE_OK and memory[_M["last_state_utime"]] >= 0 and utime <= memory[_M["last_state_utime"]]:
                status[_ST["rejected_utime"]] += 1
                active |= S.FAULT_STATE_UTIME
            elif code == STATE_OK:
                status[_ST["states_accepted"]] += 1
                memory[_M["last_state_utime"]] = utime
            elif code == STATE_JOINT_COUNT:
                status[_ST["rejected_joint_count"]] += 1
                active |= S.FAULT_STATE_JOINT_COUNT
            else:
                status[_ST["rejected_invalid"]] += 1
                active |= S.FAULT_STATE_INVALID
        have_state = memory[_M["last_state_utime"]] >= 0
        state_age = t - memory[_M["last_state_utime"]] if have_state else -1.0
        if have_state and state_age > cfg.stale_limit + _TIME_EPS:
            active |= S.FAULT_STATE_STALE
        state_usable = have_state and code == STATE_OK and not (active & ~S.FAULT_STATE_STALE)

        # 2. The operator: heartbeat from the arrival of new seqs (operator and robot clocks may differ).
        reset = False
        ocode, oseq, request = self._operator_info.Eval(context)
        if ocode != STATE_NONE and oseq != memory[_M["last_operator_seq"]]:
            memory[_M["last_operator_seq"]] = oseq
            memory[_M["last_operator_arrival"]] = t
            status[_ST["operator_messages"]] += 1
            if ocode != STATE_OK:
                active |= S.FAULT_OPERATOR_INVALID
            else:
                memory[_M["last_request"]] = request
                active |= S.FAULT_ESTOP if request == O.REQUEST_ESTOP else 0
                reset = request == O.REQUEST_RESET
        operator_seen = memory[_M["last_operator_arrival"]] >= 0
        operator_age = t - memory[_M["last_operator_arrival"]] if operator_seen else -1.0
        if cfg.require_operator and operator_seen and operator_age > cfg.operator_timeout + _TIME_EPS:
            active |= S.FAULT_OPERATOR_TIMEOUT
        request = int(memory[_M["last_request"]])
        wants_policy = request == O.REQUEST_RUN or (not cfg.require_operator and request != O.REQUEST_HOLD)

        heightmap_age = -1.0
        if self._use_heightmap:
            hcode, hseq = self._heightmap_info.Eval(context)
            if hcode != STATE_NONE and hseq != memory[_M["last_heightmap_seq"]]:
                memory[_M["last_heightmap_seq"]] = hseq
                memory[_M["last_heightmap_arrival"]] = t
            if memory[_M["last_heightmap_arrival"]] >= 0:
                heightmap_age = t - memory[_M["last_heightmap_arrival"]]
            heightmap_ok = hcode == STATE_OK and 0 <= heightmap_age <= cfg.heightmap_timeout + _TIME_EPS

        # 3. Latch, reset, and the mode machine.
        if reset and active == 0:
            latched = 0
            mode = S.MODE_WAITING  # re-enters the soft start below, from the measured pose
        if latched or active:
            mode = S.MODE_DAMPING
        elif mode == S.MODE_WAITING and state_usable and (
                not cfg.require_operator or request in (O.REQUEST_RUN, O.REQUEST_HOLD, O.REQUEST_RESET)):
            mode, q0, memory[_M["soft_start_t0"]] = S.MODE_SOFT_START, q.copy(), t
        alpha = 1.0
        if mode == S.MODE_SOFT_START:
            alpha = min(1.0, max(0.0, (t - memory[_M["soft_start_t0"]]) / cfg.soft_start_duration))
            if alpha >= 1.0:
                mode = S.MODE_RUNNING if wants_policy else S.MODE_HOLD
        elif mode == S.MODE_HOLD and wants_policy:
            mode = S.MODE_RUNNING
        elif mode == S.MODE_RUNNING and not wants_policy:
            mode = S.MODE_HOLD
        if mode == S.MODE_RUNNING:
            policy = self._policy.Eval(context)
            margin = cfg.policy_range_margin
            if (not np.all(np.isfinite(policy)) or np.any(policy < self._lower - margin)
                    or np.any(policy > self._upper + margin)):
                active |= S.FAULT_POLICY_INVALID
            if self._use_heightmap and not heightmap_ok:
                active |= S.FAULT_HEIGHTMAP
            if active:
                mode = S.MODE_DAMPING
        newly = active & ~latched
        status[_ST["faults"]] += bin(newly).count("1")
        latched |= active

        # 4. The command.
        if mode in (S.MODE_WAITING, S.MODE_DAMPING) or not state_usable:
            command = self._damping_command(q if state_usable else last_command[1:1 + NUM_JOINTS])
        else:
            if mode == S.MODE_SOFT_START:
                target = q0 + alpha * (self._nominal - q0)
                scale = cfg.soft_start_gain_scale + (1.0 - cfg.soft_start_gain_scale) * alpha
                kp, kd, joint_mode = scale * self._kp, scale * self._kd, J.MODE_HOLD
            elif mode == S.MODE_HOLD:
                target, kp, kd, joint_mode = self._nominal, self._kp, self._kd, J.MODE_HOLD
            else:
                target, kp, kd, joint_mode = self._policy.Eval(context), self._kp, self._kd, J.MODE_PD
            target = np.clip(target, self._lower, self._upper)
            # Velocity step: from the previous target (or the measured pose after damping).
            previous = last_command[1:1 + NUM_JOINTS] if last_command[0] != J.MODE_DAMP else q
            dt = cfg.control_period if memory[_M["last_command_time"]] < 0 else min(
                cfg.control_period, t - memory[_M["last_command_time"]])
            step = self._vmax * max(dt, 0.0)
            target = np.clip(target, previous - step, previous + step)
            # Torque: |kp (q_des - q) - kd qd| <= tau_max at the measured state.
            target = np.clip(target, q + (-self._tmax + kd * qd) / kp, q + (self._tmax + kd * qd) / kp)
            command = np.concatenate([[joint_mode], target, np.zeros(NUM_JOINTS), kp, kd, np.zeros(NUM_JOINTS)])

        status[_ST["mode"]] = mode
        status[_ST["latched_faults"]] = latched
        status[_ST["active_faults"]] = active
        status[_ST["state_age"]] = state_age
        status[_ST["operator_age"]] = operator_age
        status[_ST["heightmap_age"]] = heightmap_age
        status[_ST["ticks"]] += 1
        status[_ST["commands_sent"]] += 1
        memory[_M["last_command_time"]] = t
        discrete_state.get_mutable_vector(self._status).SetFromVector(status)
        discrete_state.get_mutable_vector(self._command).SetFromVector(command)
        discrete_state.get_mutable_vector(self._sequence).SetFromVector(
            [status[_ST["commands_sent"]], memory[_M["last_state_seq"]]])
        discrete_state.get_mutable_vector(self._memory).SetFromVector(memory)
        discrete_state.get_mutable_vector(self._q0).SetFromVector(q0)
        return EventStatus.Succeeded()
