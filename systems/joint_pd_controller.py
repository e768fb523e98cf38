"""Joint PD controller: tau = K_p (q_des - q) - K_d qdot, clipped to +-tau_max.

This is the paper's joint controller (Eq. "impedance_controller_simplified") as a
LeafSystem, for wiring a PD outside the plant: to a plant whose actuators have no
``drake:controller_gains``, to a hardware command sender, or in front of an
actuator model. The plant's built-in PD (see ``diagrams/simulation.py``) computes
the same law implicitly inside the physics step; tests/test_joint_pd.py shows the
two agree for the same state.

Two modes:

- ``update_period=None`` (default): direct feedthrough. The torque is computed
  every time the output is evaluated — at every physics step when wired to a
  discrete plant's actuation input, like a hardware PD loop running faster than
  the policy.
- ``update_period=T``: a periodic discrete update computes the torque from the
  inputs every T seconds and the output holds it (zero-order hold, like a robot's
  low-level loop at a fixed rate). The output is then the state: no feedthrough,
  and the torque of the first period is zero until the first update at t = 0
  (Drake runs periodic updates at t = 0 when the Simulator initializes).
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from models.morphology import NUM_JOINTS, Morphology


def pd_torques(q_des, q, qdot, kp, kd, tau_max) -> np.ndarray:
    """The clipped PD law, shared by the controller, the actuator network and tests."""
    tau = np.asarray(kp) * (np.asarray(q_des) - np.asarray(q)) - np.asarray(kd) * np.asarray(qdot)
    tau_max = np.asarray(tau_max)
    return np.clip(tau, -tau_max, tau_max)


def pd_gains_of(morphology: Morphology | None, kp=None, kd=None, tau_max=None):
    """(kp, kd, tau_max) 12-vectors from a Morphology or explicit values (explicit wins)."""
    def pick(explicit, name):
        value = explicit if explicit is not None else (
            getattr(morphology, name) if morphology is not None else None)
        if value is None:
            raise ValueError(f"{name}: give a Morphology or an explicit 12-vector")
        arr = np.asarray(value, dtype=float)
        if arr.shape != (NUM_JOINTS,) or not np.all(np.isfinite(arr)):
            raise ValueError(f"{name}: expected {NUM_JOINTS} finite numbers, got {value!r}")
        return arr

    kp, kd, tau_max = pick(kp, "kp"), pick(kd, "kd"), pick(tau_max, "torque_limit")
    if np.any(kp <= 0) or np.any(kd < 0) or np.any(tau_max <= 0):
        raise ValueError("gains: need kp > 0, kd >= 0 and torque_limit > 0")
    return kp, kd, tau_max


class JointPdController(LeafSystem):
    """Clipped joint PD on 12 joints (JOINT_NAMES order).

    .. pydrake_system::

        name: JointPdController
        input_ports:
        - joint_position_command
        - joint_positions
        - joint_velocities
        output_ports:
        - joint_torques

    ``joint_position_command`` is q_des (12), ``joint_positions`` q (12),
    ``joint_velocities`` qdot (12); ``joint_torques`` (12) in N m. Separate
    position and velocity ports (rather than one 24-vector) let the same system
    read a plant's state through two selectors or a hardware state message.
    """

    def __init__(self, morphology: Morphology | None = None, *, kp=None, kd=None, tau_max=None,
                 update_period: float | None = None):
        super().__init__()
        self._kp, self._kd, self._tau_max = pd_gains_of(morphology, kp, kd, tau_max)
        self._q_des = self.DeclareVectorInputPort("joint_position_command", NUM_JOINTS)
        self._q = self.DeclareVectorInputPort("joint_positions", NUM_JOINTS)
        self._qdot = self.DeclareVectorInputPort("joint_velocities", NUM_JOINTS)
        if update_period is None:
            self.DeclareVectorOutputPort("joint_torques", NUM_JOINTS, self.CalcJointTorques)
        else:
            if not (np.isfinite(update_period) and update_period > 0):
                raise ValueError(f"update_period: must be > 0 s or None, got {update_period!r}")
            held = self.DeclareDiscreteState(NUM_JOINTS)
            self.DeclarePeriodicDiscreteUpdateEvent(update_period, 0.0, self.DoUpdateHeldTorques)
            self.DeclareStateOutputPort("joint_torques", held)

    @property
    def kp(self) -> np.ndarray:
        return self._kp.copy()

    @property
    def kd(self) -> np.ndarray:
        return self._kd.copy()

    @property
    def tau_max(self) -> np.ndarray:
        return self._tau_max.copy()

    def _torques(self, context) -> np.ndarray:
        return pd_torques(self._q_des.Eval(context), self._q.Eval(context), self._qdot.Eval(context),
                          self._kp, self._kd, self._tau_max)

    def CalcJointTorques(self, context, output: BasicVector):
        output.SetFromVector(self._torques(context))

    def DoUpdateHeldTorques(self, context, discrete_state):
        discrete_state.get_mutable_vector(0).SetFromVector(self._torques(context))
