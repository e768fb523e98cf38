"""The closed-loop simulation: plant, terrain, heightmap sensor, command source, controller, critic input.

``make_closed_loop(...)`` wires the simulation Diagram (diagrams/simulation.py)
to the controller Diagram (diagrams/controller.py) through the proprioception
adapter, adds the velocity command source (random and seeded, or a scripted
schedule), the heightmap sensor (H and Hn) and the privileged (critic) observation. Exported outputs: ``robot_state``,
``body_poses``, ``body_spatial_velocities``, ``joint_torques`` (12: the torques applied
over the step that just ended - the torque controller's output, or with the plant PD the
PD law at the current state, which is what the plant's implicit PD applied), ``velocity_command``, ``joint_position_command``, ``action``,
``actor_observation``, ``critic_observation``, ``velocity_estimate``,
``morphology_estimate``, ``observation_history``, ``heightmap``,
``heightmap_noisy``, ``contact_results``.

Joint control (``joint_controller``):

- ``"plant_pd"`` (default, fastest): the plant's built-in PD at the physics rate.
- ``"pd"``: the JointPdController LeafSystem on a torque-controlled plant, evaluated at
  every physics step (hardware-like, same torques as the plant PD for the same inputs).
- ``"actuator_net"``: the ActuatorNetwork (shipped SEA-trained net) replacing the PD with
  probability ``actuator_net_probability`` per episode, else the analytic PD.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain

from diagrams.command_schedule import make_schedule_source
from diagrams.controller import make_controller
from diagrams.simulation import SimulationConfig, SimulationDiagram, make_simulation_diagram
from models.heightmap_grid import scan_grid_for
from systems.actuator_net_model import DEFAULT_CHECKPOINT, load_actuator_net
from systems.actuator_network import ActuatorNetwork
from systems.heightmap_sensor import HeightmapSensor, HeightmapSensorConfig
from systems.joint_pd_controller import JointPdController
from systems.privileged_observation import PrivilegedObservation
from systems.proprioception import RobotStateToProprioception
from systems.variants import variant as get_variant
from systems.velocity_command_source import CommandRanges, VelocityCommandSource


@dataclass
class ClosedLoop:
    diagram: object
    sim: SimulationDiagram
    controller: object
    command_source: object  # VelocityCommandSource, or the TrajectorySource of a command schedule
    heightmap_sensor: HeightmapSensor
    variant_name: str
    joint_controller: str = "plant_pd"

    def set_initial_state(self, root_context, seed: int = 0) -> None:
        """Spawn the robot and seed this episode's command and scan streams."""
        self.sim.set_spawn_state(root_context)
        if isinstance(self.command_source, VelocityCommandSource):  # a schedule has nothing to seed
            self.command_source.SetSeed(self.command_source.GetMyMutableContextFromRoot(root_context), seed)
        self.heightmap_sensor.SetEpisodeSeed(self.heightmap_sensor.GetMyMutableContextFromRoot(root_context), seed)


def make_closed_loop(morphology, networks, variant_name: str, terrain=None, config: SimulationConfig | None = None,
                     command_ranges: CommandRanges | None = None, sensor_config: HeightmapSensorConfig | None = None,
                     stochastic: bool = False, seed: int = 0, meshcat=None, joint_controller: str = "plant_pd",
                     actuator_net_probability: float = 1.0, command_schedule=None,
                     noise_correlation: float = 0.0) -> ClosedLoop:
    """The closed loop of the module docstring. Commands come from a seeded VelocityCommandSource
    over `command_ranges`, or, given `command_schedule` (diagrams/command_schedule.py), follow that
    script (then `command_ranges` must be None)."""
    v = get_variant(variant_name)
    if joint_controller not in JOINT_CONTROLLERS:
        raise ValueError(f"joint_controller: must be one of {JOINT_CONTROLLERS}, got {joint_controller!r}")
    config = SimulationConfig() if config is None else config
    config = dataclasses.replace(config, pd_in_plant=joint_controller == "plant_pd")
    sim = make_simulation_diagram(morphology, config, terrain, meshcat)
    builder = DiagramBuilder()
    builder.AddNamedSystem("simulation", sim.diagram)
    proprio = builder.AddNamedSystem("proprioception", RobotStateToProprioception())
    if command_schedule is None:
        source = VelocityCommandSource(command_ranges, seed, tick=config.control_period)
        commands = builder.AddNamedSystem("velocity_command_source", source)
    else:
        if command_ranges is not None:
            raise ValueError("command_schedule: give either command_ranges or a command schedule, not both")
        commands = builder.AddNamedSystem("velocity_command_schedule", make_schedule_source(command_schedule))
    sensor = builder.AddNamedSystem(
        "heightmap_sensor", HeightmapSensor(sim.terrain, scan_grid_for(morphology), sensor_config))
    controller = builder.AddNamedSystem(
        "controller", make_controller(networks, variant_name, morphology.nominal_q, config.control_period,
                                      stochastic, seed, noise_correlation))
    critic = builder.AddNamedSystem(
        "privileged_observation", PrivilegedObservation(morphology, sim.terrain, sim.indices, v.critic_heightmap))

    state = sim.diagram.GetOutputPort("robot_state")
    builder.Connect(state, proprio.get_input_port())
    builder.Connect(state, sensor.GetInputPort("robot_state"))
    builder.Connect(proprio.get_output_port(), controller.GetInputPort("proprioception"))
    builder.Connect(commands.get_output_port(), controller.GetInputPort("velocity_command"))
    if v.actor_heightmap:
        builder.Connect(sensor.GetOutputPort("heightmap_noisy"), controller.GetInputPort("heightmap_noisy"))
    q_des = controller.GetOutputPort("joint_position_command")
    if joint_controller == "plant_pd":
        builder.Connect(q_des, sim.diagram.GetInputPort("joint_position_command"))
        # Not in the loop: the PD law at the current state, which is the torque the plant's implicit
        # PD applied over the step that just ended (tests/test_joint_pd.py). Evaluated only when read.
        torque = builder.AddNamedSystem("joint_torque_monitor", JointPdController(morphology))
    else:
        torque = builder.AddNamedSystem(
            "joint_torque_controller", _torque_controller(joint_controller, morphology, config,
                                                          actuator_net_probability, seed))
        builder.Connect(torque.GetOutputPort("joint_torques"), sim.diagram.GetInputPort("joint_torques"))
    connect_joint_torque_inputs(builder, torque, state, q_des)
    builder.Connect(state, critic.GetInputPort("robot_state"))
    builder.Connect(controller.GetOutputPort("observation"), critic.GetInputPort("observation"))
    builder.Connect(sim.diagram.GetOutputPort("body_poses"), critic.GetInputPort("body_poses"))
    builder.Connect(sim.diagram.GetOutputPort("contact_results"), critic.GetInputPort("contact_results"))
    if v.critic_heightmap:
        builder.Connect(sensor.GetOutputPort("heightmap"), critic.GetInputPort("heightmap"))

    builder.ExportOutput(state, "robot_state")
    for name in ("contact_results", "body_poses", "body_spatial_velocities"):
        builder.ExportOutput(sim.diagram.GetOutputPort(name), name)
    builder.ExportOutput(torque.GetOutputPort("joint_torques"), "joint_torques")
    builder.ExportOutput(commands.get_output_port(), "velocity_command")
    for name in ("joint_position_command", "action", "actor_observation", "velocity_estimate",
                 "morphology_estimate", "observation_history"):
        builder.ExportOutput(controller.GetOutputPort(name), name)
    builder.ExportOutput(critic.get_output_port(), "critic_observation")
    builder.ExportOutput(sensor.GetOutputPort("heightmap"), "heightmap")
    builder.ExportOutput(sensor.GetOutputPort("heightmap_noisy"), "heightmap_noisy")
    diagram = builder.Build()
    diagram.set_name(f"closed_loop_{variant_name}_{morphology.name}")
    return ClosedLoop(diagram, sim, controller, commands, sensor, variant_name, joint_controller)


JOINT_CONTROLLERS = ("plant_pd", "pd", "actuator_net")


def connect_joint_torque_inputs(builder, torque_system, state_port, q_des_port) -> None:
    """Feed a joint torque system q and q-dot selected from the robot state (37), and q_des."""
    q_rows, qd_rows = np.zeros((12, 37)), np.zeros((12, 37))
    q_rows[:, 7:19], qd_rows[:, 25:37] = np.eye(12), np.eye(12)
    select_q = builder.AddNamedSystem("select_joint_positions", MatrixGain(q_rows))
    select_qd = builder.AddNamedSystem("select_joint_velocities", MatrixGain(qd_rows))
    builder.Connect(state_port, select_q.get_input_port())
    builder.Connect(state_port, select_qd.get_input_port())
    builder.Connect(select_q.get_output_port(), torque_system.GetInputPort("joint_positions"))
    builder.Connect(select_qd.get_output_port(), torque_system.GetInputPort("joint_velocities"))
    builder.Connect(q_des_port, torque_system.GetInputPort("joint_position_command"))


def _torque_controller(kind: str, morphology, config: SimulationConfig, probability: float, seed: int):
    if kind == "pd":
        return JointPdController(morphology)
    return ActuatorNetwork(load_actuator_net(DEFAULT_CHECKPOINT), morphology, time_step=config.time_step,
                           replacement_probability=probability, seed=seed)
