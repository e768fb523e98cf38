"""ActuatorNetwork: the learned actuator model (Hwangbo et al. 2019) that may replace the joint PD.

Each episode, with probability p the robot's joints are driven by the actuator
network (torque from a short history of position errors q_des - q and joint
velocities, the same per-joint MLP for all 12 joints), otherwise by the analytic
clipped PD of :mod:`systems.joint_pd_controller`. The paper lets the network
"stochastically replace" the PD; drawing once per episode keeps the dynamics of
one episode consistent.

Timing. The inputs are sampled every ``time_step`` (set it to the plant's physics
step) into a buffer in the Context; the output is direct feedthrough from the
current sample plus the buffered samples ``history_spacing`` (0.01 s) and 2x that
ago. Evaluated at the physics steps — as a discrete plant does when this feeds
its actuation input — the net therefore sees exactly the spacing it was trained
on. At initialization the buffer is filled with the current sample (the robot
is taken to have been at rest there).

Randomness. The per-episode draw is ``numpy.random.default_rng([seed, episode]) < p``
where ``seed`` and ``p`` are numeric parameters and ``episode`` a counter in the
discrete state; each initialization event (``Simulator.Initialize``) draws and
increments the counter, so one Context reproduces its sequence of episodes and
a fresh default Context restarts it.

The network embodies the gains of the drives it was trained on (ANYmal-like,
80 N m/rad, 2 N m s/rad; see models/actuator_sea.py); its torque is clipped to
the morphology's torque limits.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from models.morphology import NUM_JOINTS, Morphology
from systems.actuator_net_model import NumpyActuatorNet
from systems.joint_pd_controller import pd_gains_of, pd_torques

# Layout of the numeric parameter vector and of the episode state.
_SEED, _PROBABILITY = 0, 1
_EPISODE, _USES_NETWORK = 0, 1


class ActuatorNetwork(LeafSystem):
    """Learned actuator torques for 12 joints, stochastically replacing the PD per episode.

    .. pydrake_system::

        name: ActuatorNetwork
        input_ports:
        - joint_position_command
        - joint_positions
        - joint_velocities
        output_ports:
        - joint_torques

    Ports as in :class:`systems.joint_pd_controller.JointPdController` (12 each,
    JOINT_NAMES order, N m out), so the two are interchangeable.
    """

    def __init__(self, net: NumpyActuatorNet, morphology: Morphology | None = None, *, kp=None, kd=None,
                 tau_max=None, time_step: float = 0.005, replacement_probability: float = 1.0, seed: int = 0):
        super().__init__()
        self._net = net
        self._kp, self._kd, self._tau_max = pd_gains_of(morphology, kp, kd, tau_max)
        spacing = net.config.history_spacing
        self._stride = round(spacing / time_step)
        if not (time_step > 0 and self._stride >= 1 and abs(self._stride * time_step - spacing) < 1e-9):
            raise ValueError(f"time_step: must divide the net's history spacing {spacing} s, got {time_step!r}")
        _check_probability(replacement_probability)
        self._depth = (net.config.history_length - 1) * self._stride  # buffered past samples
        self._q_des = self.DeclareVectorInputPort("joint_position_command", NUM_JOINTS)
        self._q = self.DeclareVectorInputPort("joint_positions", NUM_JOINTS)
        self._qdot = self.DeclareVectorInputPort("joint_velocities", NUM_JOINTS)
        # Buffer rows: sample k steps ago (k = 1..depth), each [e (12), qdot (12)].
        self._buffer = self.DeclareDiscreteState(self._depth * 2 * NUM_JOINTS)
        self._episode = self.DeclareDiscreteState(2)
        self._params = self.DeclareNumericParameter(BasicVector([float(seed), float(replacement_probability)]))
        self.DeclareInitializationDiscreteUpdateEvent(self.DoStartEpisode)
        self.DeclarePeriodicDiscreteUpdateEvent(time_step, 0.0, self.DoShiftHistory)
        self.DeclareVectorOutputPort("joint_torques", NUM_JOINTS, self.CalcJointTorques)

    # --- episode settings held in the Context -----------------------------------
    def SetReplacementSeed(self, context, seed: int) -> None:
        if int(seed) != seed or seed < 0:
            raise ValueError(f"seed: must be a non-negative integer, got {seed!r}")
        context.get_mutable_numeric_parameter(self._params).SetAtIndex(_SEED, float(seed))

    def SetReplacementProbability(self, context, p: float) -> None:
        _check_probability(p)
        context.get_mutable_numeric_parameter(self._params).SetAtIndex(_PROBABILITY, float(p))

    def UsesNetwork(self, context) -> bool:
        """Whether the current episode's torques come from the network."""
        return bool(context.get_discrete_state(self._episode).GetAtIndex(_USES_NETWORK) > 0.5)

    def EpisodeCount(self, context) -> int:
        """Episodes started (initialization events processed) in this Context."""
        return int(context.get_discrete_state(self._episode).GetAtIndex(_EPISODE))

    def HistoryFeatures(self, context) -> np.ndarray:
        """Net inputs (12, 2H): [e(t), e(t-s), ..., qdot(t), qdot(t-s), ...] per joint."""
        current = self._sample(context)
        past = context.get_discrete_state(self._buffer).get_value().reshape(self._depth, 2, NUM_JOINTS)
        rows = [current] + [past[k * self._stride - 1] for k in range(1, self._net.config.history_length)]
        stacked = np.stack(rows)  # (H, 2, 12)
        return np.concatenate([stacked[:, 0, :].T, stacked[:, 1, :].T], axis=1)

    # --- callbacks --------------------------------------------------------------
    def _sample(self, context) -> np.ndarray:
        q_des, q, qdot = self._q_des.Eval(context), self._q.Eval(context), self._qdot.Eval(context)
        return np.stack([q_des - q, qdot])

    def DoStartEpisode(self, context, discrete_state):
        seed, p = context.get_numeric_parameter(self._params).get_value()
        episode = context.get_discrete_state(self._episode).get_value()
        draw = np.random.default_rng([int(seed), int(episode[_EPISODE])]).random()
        discrete_state.get_mutable_vector(self._episode).SetFromVector(
            [episode[_EPISODE] + 1, 1.0 if draw < p else 0.0])
        discrete_state.get_mutable_vector(self._buffer).SetFromVector(
            np.tile(self._sample(context).reshape(-1), self._depth))

    def DoShiftHistory(self, context, discrete_state):
        past = context.get_discrete_state(self._buffer).get_value()
        discrete_state.get_mutable_vector(self._buffer).SetFromVector(
            np.concatenate([self._sample(context).reshape(-1), past[:-2 * NUM_JOINTS]]))

    def CalcJointTorques(self, context, output: BasicVector):
        if self.UsesNetwork(context):
            tau = np.clip(self._net(self.HistoryFeatures(context)), -self._tau_max, self._tau_max)
        else:
            tau = pd_torques(self._q_des.Eval(context), self._q.Eval(context), self._qdot.Eval(context),
                             self._kp, self._kd, self._tau_max)
        output.SetFromVector(tau)


def _check_probability(p: float) -> None:
    if not (np.isfinite(p) and 0.0 <= p <= 1.0):
        raise ValueError(f"replacement_probability: must be in [0, 1], got {p!r}")
