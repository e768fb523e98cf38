"""The simulated robot's state -> robot_state_t, as its driver would publish it."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem

from diagrams.plant_setup import RobotIndices
from hardware_interface.lcmtypes import robot_state_t
from hardware_interface.messages import make_robot_state
from models.morphology import NUM_JOINTS
from systems.contacts import foot_contacts, summarize_contacts
from systems.proprioception import ROBOT_STATE_SIZE, robot_state_to_proprioception


class RobotStateSender(LeafSystem):
    """Plant state, applied torques and foot contacts -> the robot state message.

    The message carries what a robot measures: base orientation and gyro (base frame,
    via systems/proprioception.py), joint positions, velocities and torques, and foot
    contacts (foot collision geometry touching the terrain). utime is the simulation
    time in microseconds; seq counts the messages of a periodic publisher of period
    ``publish_period`` (seq 1 at t = 0), so it is a function of the time and needs no state.

    .. pydrake_system::

        name: RobotStateSender
        input_ports:
        - robot_state
        - joint_torques
        - contact_results
        output_ports:
        - robot_state_message
    """

    def __init__(self, indices: RobotIndices, publish_period: float):
        super().__init__()
        if not (np.isfinite(publish_period) and publish_period > 0):
            raise ValueError(f"publish_period: must be > 0 s, got {publish_period!r}")
        self._indices, self._period = indices, float(publish_period)
        self._state = self.DeclareVectorInputPort("robot_state", ROBOT_STATE_SIZE)
        self._torques = self.DeclareVectorInputPort("joint_torques", NUM_JOINTS)
        self._contacts = self.DeclareAbstractInputPort("contact_results", AbstractValue.Make(ContactResults()))
        self.DeclareAbstractOutputPort("robot_state_message", lambda: AbstractValue.Make(robot_state_t()),
                                       self.CalcRobotStateMessage)

    def CalcRobotStateMessage(self, context, output: AbstractValue):
        t = context.get_time()
        proprio = robot_state_to_proprioception(self._state.Eval(context))
        contacts = foot_contacts(summarize_contacts(self._contacts.Eval(context), self._indices), self._indices).tolist()
        output.set_value(make_robot_state(int(round(t * 1e6)), int(round(t / self._period)) + 1, proprio[0:4],
                                          proprio[4:7], proprio[7:19], proprio[19:31], self._torques.Eval(context),
                                          contacts))
