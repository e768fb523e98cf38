"""ObservationHistory: the proprioceptive observation o^h (45) and its 6-step history o^H (270).

o^h = [e_z^B (3), omega_B (3), q - q^n (12), qdot (12), q_des(t-1) (12), command (3)]
where e_z^B is the world z axis expressed in the base frame (gravity direction,
what the paper calls the base orientation unit vector) and q_des(t-1) is the
previous joint target the policy sent.

o^H = [o^h(t), o^h(t - dt), ..., o^h(t - 5 dt)], newest first (the paper's
<o^h_{t=0}, ..., o^h_{t=5}>), dt = the control period (0.01 s).

Timing: the current o^h is computed from the inputs when evaluated (direct
feedthrough), the five older ones come from discrete state that a periodic
update at the control period shifts. A policy that updates at the same ticks
therefore acts on the measurement of that tick. Before five ticks have passed
(episode start) the missing entries repeat the oldest one available, the
current o^h at the very start, so the estimator never sees zero padding.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from systems.proprioception import PROPRIOCEPTION_SIZE, quaternion_to_rotation
from systems.variants import HISTORY_LENGTH, PROPRIO_OBS_SIZE

NUM_JOINTS = 12


OBS_ANGULAR_VELOCITY = slice(3, 6)
"""Where omega_B sits in o^h (the layout of the module docstring)."""
OBS_COMMAND = slice(42, 45)
"""Where the velocity command sits in o^h."""


def proprioceptive_observation(proprioception: np.ndarray, nominal_q: np.ndarray,
                               previous_q_des: np.ndarray, command: np.ndarray) -> np.ndarray:
    """o^h (45) from proprioception (31), q^n, q_des(t-1) and the velocity command."""
    R_WB = quaternion_to_rotation(proprioception[0:4])
    e_z_B = R_WB.T @ np.array([0.0, 0.0, 1.0])
    q, qd = proprioception[7:19], proprioception[19:31]
    return np.concatenate([e_z_B, proprioception[4:7], q - nominal_q, qd, previous_q_des, command])


class ObservationHistory(LeafSystem):
    """Builds o^h and o^H from the proprioceptive state, the command and the previous target.

    .. pydrake_system::

        name: ObservationHistory
        input_ports:
        - proprioception
        - velocity_command
        - previous_joint_position_command
        output_ports:
        - observation
        - observation_history

    State (per episode, in the Context): the five older o^h (225) and how many of
    them are filled (1).
    """

    def __init__(self, nominal_q, control_period: float = 0.01, history_length: int = HISTORY_LENGTH):
        super().__init__()
        if not control_period > 0:
            raise ValueError(f"control_period: must be > 0 s, got {control_period!r}")
        if history_length < 1:
            raise ValueError(f"history_length: must be >= 1, got {history_length!r}")
        self._nominal_q = np.asarray(nominal_q, float).copy()
        if self._nominal_q.shape != (NUM_JOINTS,):
            raise ValueError(f"nominal_q: expected 12 values, got shape {self._nominal_q.shape}")
        self._past = history_length - 1
        self.DeclareVectorInputPort("proprioception", PROPRIOCEPTION_SIZE)
        self.DeclareVectorInputPort("velocity_command", 3)
        self.DeclareVectorInputPort("previous_joint_position_command", NUM_JOINTS)
        self._buffer = self.DeclareDiscreteState(max(self._past, 1) * PROPRIO_OBS_SIZE)
        self._filled = self.DeclareDiscreteState(1)
        self.DeclarePeriodicDiscreteUpdateEvent(control_period, 0.0, self.DoShiftHistory)
        self.DeclareVectorOutputPort("observation", PROPRIO_OBS_SIZE, self.CalcObservation)
        self.DeclareVectorOutputPort("observation_history", history_length * PROPRIO_OBS_SIZE,
                                     self.CalcObservationHistory)

    def _current(self, context) -> np.ndarray:
        return proprioceptive_observation(
            self.get_input_port(0).Eval(context), self._nominal_q,
            self.get_input_port(2).Eval(context), self.get_input_port(1).Eval(context))

    def CalcObservation(self, context, output: BasicVector):
        output.SetFromVector(self._current(context))

    def CalcObservationHistory(self, context, output: BasicVector):
        current = self._current(context)
        filled = int(context.get_discrete_state(self._filled).GetAtIndex(0))
        past = context.get_discrete_state(self._buffer).get_value().reshape(-1, PROPRIO_OBS_SIZE)[: self._past]
        rows = [current]
        for i in range(self._past):
            rows.append(past[i] if i < filled else rows[-1])
        output.SetFromVector(np.concatenate(rows))

    def DoShiftHistory(self, context, discrete_state):
        if self._past == 0:
            return
        past = context.get_discrete_state(self._buffer).get_value().reshape(-1, PROPRIO_OBS_SIZE)
        shifted = np.vstack([self._current(context), past[:-1]])
        discrete_state.get_mutable_vector(self._buffer).SetFromVector(shifted.ravel())
        filled = context.get_discrete_state(self._filled).GetAtIndex(0)
        discrete_state.get_mutable_vector(self._filled).SetAtIndex(0, min(filled + 1, self._past))
