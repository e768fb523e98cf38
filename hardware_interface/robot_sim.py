"""The simulated robot that speaks LCM: a MultibodyPlant of the morphology with a robot-like driver.

It is the rehearsal target of ``ppal deploy``: it publishes ``robot_state_t`` every
``state_period`` (and, for PPAL, ``heightmap_t`` at the scan rate), and runs the
received ``joint_command_t`` in a JointCommandDriver at every physics step, as a
robot's motor drivers do. Drake's LcmInterfaceSystem pumps the LCM instance inside
the simulation, so a real-time Simulator (``ppal robot-sim``) or a test stepping it
with AdvanceTo both receive commands at the physics rate.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.lcm import LcmInterfaceSystem, LcmPublisherSystem, LcmSubscriberSystem

from diagrams.simulation import SimulationConfig, SimulationDiagram, make_simulation_diagram
from hardware_interface.heightmap_sender import HeightmapSender
from hardware_interface.joint_command_driver import DRIVER_COUNTERS, JointCommandDriver
from hardware_interface.lcmtypes import heightmap_t, joint_command_t, robot_state_t
from hardware_interface.messages import Channels
from hardware_interface.robot_state_sender import RobotStateSender
from models.heightmap_grid import scan_grid_for
from models.morphology import Morphology
from systems.heightmap_sensor import HeightmapSensor, HeightmapSensorConfig


@dataclass(frozen=True)
class RobotSimConfig:
    """The simulated robot's physics and driver settings."""

    time_step: float = 0.001
    """Physics step, s (the driver's PD runs at this rate). 1 ms, finer than SimulationConfig's 5 ms:
    the rehearsal stands in for a robot, and a gait that walks only at a coarse step (the 5 ms MorAL+
    and PPAL gaits, docs/training.md) should fail here rather than on the robot; the shipped MorAL+
    trained at 1 ms."""
    state_period: float = 0.01
    """Robot state publish period, s (a multiple of time_step)."""
    command_timeout: float = 0.1
    """The driver damps when the newest command is older than this, s."""
    publish_heightmap: bool = False
    """Also publish the noisy height scan (needed by a ``ppal`` controller)."""
    channels: Channels = field(default_factory=Channels)

    def __post_init__(self):
        SimulationConfig(time_step=self.time_step, control_period=self.state_period)  # checks both


@dataclass
class RobotSim:
    diagram: object
    sim: SimulationDiagram
    driver: JointCommandDriver
    state_publisher: object
    command_subscriber: object
    config: RobotSimConfig

    def set_initial_state(self, root_context) -> None:
        """The robot at rest in its nominal pose over the terrain's spawn point."""
        self.sim.set_spawn_state(root_context)

    def driver_mode(self, root_context) -> str:
        """What the driver does now: hold / pd / damp (the command's mode) or damp_<reason> without a usable one."""
        driver_context = self.driver.GetMyContextFromRoot(root_context)
        msg = self.driver.GetInputPort("joint_command_message").Eval(driver_context)
        verdict = self.driver.check(msg, root_context.get_time())
        if not verdict.usable:
            return f"damp_{verdict.reason}"
        return {1: "hold", 2: "pd", 3: "damp"}[msg.mode]

    def counters(self, root_context) -> dict:
        counts = self.driver.GetOutputPort("driver_counters").Eval(self.driver.GetMyContextFromRoot(root_context))
        out = {name: int(round(c)) for name, c in zip(DRIVER_COUNTERS, counts)}
        out["states_sent"] = int(np.floor(root_context.get_time() / self.config.state_period + 1e-9)) + 1
        return out


def make_robot_sim(morphology: Morphology, lcm, terrain=None, config: RobotSimConfig | None = None,
                   seed: int = 0) -> RobotSim:
    config = RobotSimConfig() if config is None else config
    ch = config.channels
    sim = make_simulation_diagram(morphology, SimulationConfig(time_step=config.time_step,
                                                               control_period=config.state_period,
                                                               pd_in_plant=False), terrain)
    builder = DiagramBuilder()
    builder.AddNamedSystem("simulation", sim.diagram)
    builder.AddNamedSystem("lcm", LcmInterfaceSystem(lcm))
    command_sub = builder.AddNamedSystem("joint_command_subscriber",
                                         LcmSubscriberSystem.Make(ch.joint_command, joint_command_t, lcm))
    driver = builder.AddNamedSystem("joint_command_driver",
                                    JointCommandDriver(morphology, config.time_step, config.command_timeout))
    state_sender = builder.AddNamedSystem("robot_state_sender", RobotStateSender(sim.indices, config.state_period))
    state_pub = builder.AddNamedSystem("robot_state_publisher", LcmPublisherSystem.Make(
        ch.robot_state, robot_state_t, lcm, publish_period=config.state_period))
    state = sim.diagram.GetOutputPort("robot_state")
    builder.Connect(command_sub.get_output_port(), driver.GetInputPort("joint_command_message"))
    builder.Connect(state, driver.GetInputPort("robot_state"))
    builder.Connect(driver.GetOutputPort("joint_torques"), sim.diagram.GetInputPort("joint_torques"))
    builder.Connect(state, state_sender.GetInputPort("robot_state"))
    builder.Connect(driver.GetOutputPort("joint_torques"), state_sender.GetInputPort("joint_torques"))
    builder.Connect(sim.diagram.GetOutputPort("contact_results"), state_sender.GetInputPort("contact_results"))
    builder.Connect(state_sender.get_output_port(), state_pub.get_input_port())
    if config.publish_heightmap:
        sensor_config = HeightmapSensorConfig(seed=seed)
        sensor = builder.AddNamedSystem("heightmap_sensor",
                                        HeightmapSensor(sim.terrain, scan_grid_for(morphology), sensor_config))
        period = sensor_config.scan_period  # one message per new scan
        hm_sender = builder.AddNamedSystem("heightmap_sender", HeightmapSender(period))
        hm_pub = builder.AddNamedSystem("heightmap_publisher", LcmPublisherSystem.Make(
            ch.heightmap, heightmap_t, lcm, publish_period=period))
        builder.Connect(state, sensor.GetInputPort("robot_state"))
        builder.Connect(sensor.GetOutputPort("heightmap_noisy"), hm_sender.get_input_port())
        builder.Connect(hm_sender.get_output_port(), hm_pub.get_input_port())
    builder.ExportOutput(state, "robot_state")
    builder.ExportOutput(driver.GetOutputPort("joint_torques"), "joint_torques")
    diagram = builder.Build()
    diagram.set_name(f"robot_sim_{morphology.name}")
    return RobotSim(diagram, sim, driver, state_pub, command_sub, config)
