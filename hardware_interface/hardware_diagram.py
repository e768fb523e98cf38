"""The hardware Diagram: LCM state receiver -> controller (unchanged) -> safety supervisor -> LCM command sender.

Like ``MakeHardwareStation(scenario, hardware=True)`` in RussTedrake/manipulation, it
is the LCM twin of the simulation closed loop (diagrams/closed_loop.py): the
controller sub-Diagram is built by the same ``make_controller`` and reads the same
ports (``proprioception``, ``velocity_command``, ``heightmap_noisy`` for PPAL), and
this Diagram exports the same controller outputs (``joint_position_command``,
``action``, ``velocity_estimate``, ``morphology_estimate``, ``observation_history``)
plus ``proprioception``, ``joint_command`` and ``supervisor_status``.

Transport is Drake's LcmSubscriberSystem / LcmPublisherSystem on the given DrakeLcm.
There is deliberately no LcmInterfaceSystem here: the hardware loop
(hardware_interface/realtime_loop.py) pumps the LCM itself, because it must see each
robot state message before it decides how far to advance the diagram time (which
follows the robot's utime). The publishers only publish when the loop forces them,
right after the supervisor's tick, so each tick sends exactly one command.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.framework import DiagramBuilder, TriggerType
from pydrake.systems.lcm import LcmPublisherSystem, LcmSubscriberSystem
from pydrake.systems.primitives import ConstantVectorSource

from diagrams.controller import make_controller
from hardware_interface.lcm_command_sender import LcmCommandSender
from hardware_interface.lcm_heightmap_receiver import LcmHeightmapReceiver
from hardware_interface.lcm_operator_receiver import LcmOperatorReceiver
from hardware_interface.lcm_state_receiver import LcmStateReceiver
from hardware_interface.lcmtypes import (
    heightmap_t,
    joint_command_t,
    operator_command_t,
    robot_state_t,
    supervisor_status_t,
)
from hardware_interface.messages import Channels
from hardware_interface.safety_supervisor import SafetySupervisor, SupervisorConfig
from hardware_interface.state_limits import StateLimits
from hardware_interface.supervisor_status_sender import SupervisorStatusSender
from models.morphology import Morphology
from systems.variants import variant as get_variant


@dataclass(frozen=True)
class HardwareConfig:
    """How the controller side talks to the robot."""

    supervisor: SupervisorConfig = field(default_factory=SupervisorConfig)
    state_limits: StateLimits = field(default_factory=StateLimits)
    channels: Channels = field(default_factory=Channels)
    joint_order: str = "policy"
    """Joint order of the robot's messages (hardware_interface/joint_order.py)."""
    velocity_command: tuple = (0.0, 0.0, 0.0)
    """The velocity command when no operator is required (``supervisor.require_operator=False``)."""


@dataclass
class HardwareDiagram:
    diagram: object
    controller: object
    supervisor: SafetySupervisor
    state_subscriber: object
    publishers: tuple
    morphology: Morphology
    variant_name: str
    config: HardwareConfig


def make_hardware_diagram(morphology: Morphology, networks, variant_name: str, lcm,
                          config: HardwareConfig | None = None) -> HardwareDiagram:
    config = HardwareConfig() if config is None else config
    ch, v = config.channels, get_variant(variant_name)
    period = config.supervisor.control_period
    builder = DiagramBuilder()
    state_sub = builder.AddNamedSystem("robot_state_subscriber",
                                       LcmSubscriberSystem.Make(ch.robot_state, robot_state_t, lcm))
    operator_sub = builder.AddNamedSystem("operator_command_subscriber",
                                          LcmSubscriberSystem.Make(ch.operator_command, operator_command_t, lcm))
    receiver = builder.AddNamedSystem("state_receiver",
                                      LcmStateReceiver(morphology, config.state_limits, config.joint_order))
    operator = builder.AddNamedSystem("operator_receiver", LcmOperatorReceiver())
    controller = builder.AddNamedSystem("controller", make_controller(networks, variant_name, morphology.nominal_q,
                                                                      period))
    supervisor = builder.AddNamedSystem("safety_supervisor",
                                        SafetySupervisor(morphology, config.supervisor, v.actor_heightmap))
    sender = builder.AddNamedSystem("command_sender", LcmCommandSender(config.joint_order))
    status_sender = builder.AddNamedSystem("status_sender", SupervisorStatusSender())
    forced = {TriggerType.kForced}
    command_pub = builder.AddNamedSystem("joint_command_publisher", LcmPublisherSystem.Make(
        ch.joint_command, joint_command_t, lcm, publish_triggers=forced))
    status_pub = builder.AddNamedSystem("supervisor_status_publisher", LcmPublisherSystem.Make(
        ch.supervisor_status, supervisor_status_t, lcm, publish_triggers=forced))

    builder.Connect(state_sub.get_output_port(), receiver.GetInputPort("robot_state_message"))
    builder.Connect(operator_sub.get_output_port(), operator.GetInputPort("operator_command_message"))
    builder.Connect(receiver.GetOutputPort("proprioception"), controller.GetInputPort("proprioception"))
    if config.supervisor.require_operator:
        builder.Connect(operator.GetOutputPort("velocity_command"), controller.GetInputPort("velocity_command"))
    else:
        velocity = np.asarray(config.velocity_command, float)
        if velocity.shape != (3,) or not np.all(np.isfinite(velocity)):
            raise ValueError(f"velocity_command: expected 3 finite numbers, got {config.velocity_command!r}")
        source = builder.AddNamedSystem("velocity_command", ConstantVectorSource(velocity))
        builder.Connect(source.get_output_port(), controller.GetInputPort("velocity_command"))
    if v.actor_heightmap:
        hm_sub = builder.AddNamedSystem("heightmap_subscriber",
                                        LcmSubscriberSystem.Make(ch.heightmap, heightmap_t, lcm))
        hm = builder.AddNamedSystem("heightmap_receiver", LcmHeightmapReceiver())
        builder.Connect(hm_sub.get_output_port(), hm.GetInputPort("heightmap_message"))
        builder.Connect(hm.GetOutputPort("heightmap_noisy"), controller.GetInputPort("heightmap_noisy"))
        builder.Connect(hm.GetOutputPort("heightmap_info"), supervisor.GetInputPort("heightmap_info"))
    builder.Connect(controller.GetOutputPort("joint_position_command"),
                    supervisor.GetInputPort("joint_position_command"))
    builder.Connect(receiver.GetOutputPort("proprioception"), supervisor.GetInputPort("proprioception"))
    builder.Connect(receiver.GetOutputPort("state_info"), supervisor.GetInputPort("state_info"))
    builder.Connect(operator.GetOutputPort("operator_info"), supervisor.GetInputPort("operator_info"))
    builder.Connect(supervisor.GetOutputPort("joint_command"), sender.GetInputPort("joint_command"))
    builder.Connect(supervisor.GetOutputPort("command_sequence"), sender.GetInputPort("command_sequence"))
    builder.Connect(supervisor.GetOutputPort("supervisor_status"), status_sender.get_input_port())
    builder.Connect(sender.get_output_port(), command_pub.get_input_port())
    builder.Connect(status_sender.get_output_port(), status_pub.get_input_port())

    for name in ("joint_position_command", "action", "velocity_estimate", "morphology_estimate",
                 "observation_history"):
        builder.ExportOutput(controller.GetOutputPort(name), name)
    builder.ExportOutput(receiver.GetOutputPort("proprioception"), "proprioception")
    builder.ExportOutput(supervisor.GetOutputPort("joint_command"), "joint_command")
    builder.ExportOutput(supervisor.GetOutputPort("supervisor_status"), "supervisor_status")
    diagram = builder.Build()
    diagram.set_name(f"hardware_{variant_name}_{morphology.name}")
    return HardwareDiagram(diagram, controller, supervisor, state_sub, (command_pub, status_pub), morphology,
                           variant_name, config)
