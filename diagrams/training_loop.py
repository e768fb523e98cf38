"""The Diagram PPO trains on: the closed loop (diagrams/closed_loop.py) plus the RewardSystem.

``make_training_loop(...)`` nests the closed-loop Diagram — the very controller
Diagram that is simulated, evaluated and deployed, with its Policy in
stochastic mode — next to a :class:`systems.reward.RewardSystem` and
re-exports every closed-loop output together with ``reward_terms``,
``termination`` and ``foot_contact``.
"""

from __future__ import annotations

from dataclasses import dataclass

from pydrake.systems.framework import DiagramBuilder

from diagrams.closed_loop import ClosedLoop, make_closed_loop
from systems.reward import RewardSystem
from systems.reward_terms import RewardWeights

CLOSED_LOOP_OUTPUTS = (
    "robot_state", "contact_results", "body_poses", "body_spatial_velocities", "joint_torques", "velocity_command",
    "joint_position_command", "action", "actor_observation", "velocity_estimate", "morphology_estimate",
    "observation_history", "critic_observation", "heightmap", "heightmap_noisy")


@dataclass
class TrainingLoop:
    diagram: object
    closed_loop: ClosedLoop
    reward: RewardSystem
    default_context: object

    @property
    def sim(self):
        return self.closed_loop.sim

    def set_initial_state(self, root_context, seed: int, positions=None) -> None:
        """Reset every state of the Diagram to its default, spawn the robot, seed the episode's streams.

        Parameters (the networks' weights) are kept: only the state (discrete and abstract) is
        copied from a default Context made at build time.
        """
        root_context.SetDiscreteState(self.default_context.get_discrete_state())
        for i in range(self.default_context.num_abstract_states()):
            root_context.get_mutable_abstract_state(i).SetFrom(self.default_context.get_abstract_state(i))
        self.closed_loop.sim.set_spawn_state(root_context, positions)
        loop = self.closed_loop
        loop.command_source.SetSeed(loop.command_source.GetMyMutableContextFromRoot(root_context), seed)
        loop.heightmap_sensor.SetEpisodeSeed(loop.heightmap_sensor.GetMyMutableContextFromRoot(root_context), seed)
        policy = loop.controller.GetSubsystemByName("policy")
        policy.set_seed(policy.GetMyMutableContextFromRoot(root_context), seed)


def make_training_loop(morphology, networks, variant_name: str, terrain=None, config=None, command_ranges=None,
                       sensor_config=None, reward_weights: RewardWeights | None = None, seed: int = 0,
                       joint_controller: str = "plant_pd", noise_correlation: float = 0.0) -> TrainingLoop:
    loop = make_closed_loop(morphology, networks, variant_name, terrain, config, command_ranges, sensor_config,
                            stochastic=True, seed=seed, joint_controller=joint_controller,
                            noise_correlation=noise_correlation)
    builder = DiagramBuilder()
    builder.AddNamedSystem("closed_loop", loop.diagram)
    control_period = loop.sim.config.control_period
    reward = builder.AddNamedSystem(
        "reward", RewardSystem(morphology, loop.sim.terrain, loop.sim.indices, reward_weights, control_period))
    for name in ("robot_state", "velocity_command", "joint_position_command", "joint_torques", "body_poses",
                 "body_spatial_velocities", "contact_results"):
        builder.Connect(loop.diagram.GetOutputPort(name), reward.GetInputPort(name))
    for name in CLOSED_LOOP_OUTPUTS:
        builder.ExportOutput(loop.diagram.GetOutputPort(name), name)
    for name in ("reward_terms", "termination", "foot_contact"):
        builder.ExportOutput(reward.GetOutputPort(name), name)
    diagram = builder.Build()
    diagram.set_name(f"training_loop_{variant_name}_{morphology.name}")
    default_context = diagram.CreateDefaultContext()
    if default_context.num_continuous_states():
        raise RuntimeError("training loop: resets assume no continuous state (the plant is discrete)")
    return TrainingLoop(diagram, loop, reward, default_context)
