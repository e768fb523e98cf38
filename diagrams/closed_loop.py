"""The closed-loop simulation: plant, terrain, heightmap sensor, command source, controller, critic input.

``make_closed_loop(...)`` wires the simulation Diagram (diagrams/simulation.py)
to the controller Diagram (diagrams/controller.py) through the proprioception
adapter, adds the velocity command source, the heightmap sensor (H and Hn) and
the privileged (critic) observation. Exported outputs: ``robot_state``,
``velocity_command``, ``joint_position_command``, ``action``,
``actor_observation``, ``critic_observation``, ``velocity_estimate``,
``morphology_estimate``, ``observation_history``, ``heightmap``,
``heightmap_noisy``, ``contact_results``.
"""

from __future__ import annotations

from dataclasses import dataclass

from pydrake.systems.framework import DiagramBuilder

from diagrams.controller import make_controller
from diagrams.simulation import SimulationConfig, SimulationDiagram, make_simulation_diagram
from models.heightmap_grid import scan_grid_for
from systems.heightmap_sensor import HeightmapSensor, HeightmapSensorConfig
from systems.privileged_observation import PrivilegedObservation
from systems.proprioception import RobotStateToProprioception
from systems.variants import variant as get_variant
from systems.velocity_command_source import CommandRanges, VelocityCommandSource


@dataclass
class ClosedLoop:
    diagram: object
    sim: SimulationDiagram
    controller: object
    command_source: VelocityCommandSource
    heightmap_sensor: HeightmapSensor
    variant_name: str

    def set_initial_state(self, root_context, seed: int = 0) -> None:
        """Spawn the robot and seed this episode's command and scan streams."""
        self.sim.set_spawn_state(root_context)
        self.command_source.SetSeed(self.command_source.GetMyMutableContextFromRoot(root_context), seed)
        self.heightmap_sensor.SetEpisodeSeed(self.heightmap_sensor.GetMyMutableContextFromRoot(root_context), seed)


def make_closed_loop(morphology, networks, variant_name: str, terrain=None, config: SimulationConfig | None = None,
                     command_ranges: CommandRanges | None = None, sensor_config: HeightmapSensorConfig | None = None,
                     stochastic: bool = False, seed: int = 0, meshcat=None) -> ClosedLoop:
    v = get_variant(variant_name)
    config = SimulationConfig() if config is None else config
    sim = make_simulation_diagram(morphology, config, terrain, meshcat)
    builder = DiagramBuilder()
    builder.AddNamedSystem("simulation", sim.diagram)
    proprio = builder.AddNamedSystem("proprioception", RobotStateToProprioception())
    commands = builder.AddNamedSystem("velocity_command_source", VelocityCommandSource(command_ranges, seed))
    sensor = builder.AddNamedSystem(
        "heightmap_sensor", HeightmapSensor(sim.terrain, scan_grid_for(morphology), sensor_config))
    controller = builder.AddNamedSystem(
        "controller", make_controller(networks, variant_name, morphology.nominal_q, config.control_period,
                                      stochastic, seed))
    critic = builder.AddNamedSystem(
        "privileged_observation", PrivilegedObservation(morphology, sim.terrain, sim.indices, v.critic_heightmap))

    state = sim.diagram.GetOutputPort("robot_state")
    builder.Connect(state, proprio.get_input_port())
    builder.Connect(state, sensor.GetInputPort("robot_state"))
    builder.Connect(proprio.get_output_port(), controller.GetInputPort("proprioception"))
    builder.Connect(commands.get_output_port(), controller.GetInputPort("velocity_command"))
    if v.actor_heightmap:
        builder.Connect(sensor.GetOutputPort("heightmap_noisy"), controller.GetInputPort("heightmap_noisy"))
    builder.Connect(controller.GetOutputPort("joint_position_command"),
                    sim.diagram.GetInputPort("joint_position_command"))
    builder.Connect(state, critic.GetInputPort("robot_state"))
    builder.Connect(controller.GetOutputPort("observation"), critic.GetInputPort("observation"))
    builder.Connect(sim.diagram.GetOutputPort("body_poses"), critic.GetInputPort("body_poses"))
    builder.Connect(sim.diagram.GetOutputPort("contact_results"), critic.GetInputPort("contact_results"))
    if v.critic_heightmap:
        builder.Connect(sensor.GetOutputPort("heightmap"), critic.GetInputPort("heightmap"))

    builder.ExportOutput(state, "robot_state")
    builder.ExportOutput(sim.diagram.GetOutputPort("contact_results"), "contact_results")
    builder.ExportOutput(commands.get_output_port(), "velocity_command")
    for name in ("joint_position_command", "action", "actor_observation", "velocity_estimate",
                 "morphology_estimate", "observation_history"):
        builder.ExportOutput(controller.GetOutputPort(name), name)
    builder.ExportOutput(critic.get_output_port(), "critic_observation")
    builder.ExportOutput(sensor.GetOutputPort("heightmap"), "heightmap")
    builder.ExportOutput(sensor.GetOutputPort("heightmap_noisy"), "heightmap_noisy")
    diagram = builder.Build()
    diagram.set_name(f"closed_loop_{variant_name}_{morphology.name}")
    return ClosedLoop(diagram, sim, controller, commands, sensor, variant_name)
