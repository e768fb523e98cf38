"""The controller sub-Diagram: observation history -> estimator -> policy.

The same Diagram is simulated, trained, analysed and deployed; only what is
wired to its ports changes. Ports (the LCM hardware Diagram uses the same names):

- input ``proprioception`` (31): base quaternion wxyz, base angular velocity in the
  base frame, joint positions, joint velocities (systems/proprioception.py).
- input ``velocity_command`` (3): v_x, v_y, omega_z.
- input ``heightmap_noisy`` (108): the noisy scan Hn (``ppal`` only).
- output ``joint_position_command`` (12): q_des = q^n + 0.6 a, held between ticks.
- outputs ``action`` (12), ``actor_observation`` (185 / 77), ``velocity_estimate`` (3),
  ``morphology_estimate`` (17), ``observation`` (45), ``observation_history`` (270):
  what training records and analysis inspects.

The joint PD is not inside: in simulation the plant runs it at the physics rate
(the fast default), on a robot its driver does, from the same q_des and the
morphology's gains.
"""

from __future__ import annotations

from pydrake.systems.framework import DiagramBuilder

from systems.estimator import Estimator
from systems.observation_history import ObservationHistory
from systems.policy import Policy
from systems.variants import variant as get_variant


def make_controller(networks, variant_name: str, nominal_q, control_period: float = 0.01,
                    stochastic: bool = False, seed: int = 0, noise_correlation: float = 0.0):
    """The controller Diagram of `variant_name` with `networks` (systems.networks.ControllerNetworks);
    `stochastic`, `seed` and `noise_correlation` are the Policy's (systems/policy.py)."""
    v = get_variant(variant_name)
    builder = DiagramBuilder()
    history = builder.AddNamedSystem("observation_history", ObservationHistory(nominal_q, control_period))
    estimator = builder.AddNamedSystem("estimator", Estimator(networks))
    policy = builder.AddNamedSystem(
        "policy", Policy(networks, variant_name, nominal_q, control_period, stochastic=stochastic, seed=seed,
                         noise_correlation=noise_correlation))
    builder.Connect(history.GetOutputPort("observation_history"), estimator.GetInputPort("observation_history"))
    builder.Connect(history.GetOutputPort("observation"), policy.GetInputPort("observation"))
    builder.Connect(estimator.GetOutputPort("velocity_estimate"), policy.GetInputPort("velocity_estimate"))
    builder.Connect(estimator.GetOutputPort("morphology_estimate"), policy.GetInputPort("morphology_estimate"))
    # q_des(t-1) for o^h: the policy's held output is the previous target at each tick.
    builder.Connect(policy.GetOutputPort("joint_position_command"),
                    history.GetInputPort("previous_joint_position_command"))
    builder.ExportInput(history.GetInputPort("proprioception"), "proprioception")
    builder.ExportInput(history.GetInputPort("velocity_command"), "velocity_command")
    if v.actor_heightmap:
        builder.ExportInput(policy.GetInputPort("heightmap_noisy"), "heightmap_noisy")
    for name in ("joint_position_command", "action", "actor_observation"):
        builder.ExportOutput(policy.GetOutputPort(name), name)
    for name in ("velocity_estimate", "morphology_estimate"):
        builder.ExportOutput(estimator.GetOutputPort(name), name)
    for name in ("observation", "observation_history"):
        builder.ExportOutput(history.GetOutputPort(name), name)
    diagram = builder.Build()
    diagram.set_name(f"controller_{variant_name}")
    return diagram


def set_controller_weights(controller, root_context, networks) -> None:
    """Load `networks` into the estimator and policy of `controller` inside `root_context`.

    The weights are Context parameters (see systems/policy.py), so this is how a
    rollout worker follows PPO from iteration to iteration without rebuilding.
    """
    for name in ("estimator", "policy"):
        system = controller.GetSubsystemByName(name)
        system.SetWeights(system.GetMyMutableContextFromRoot(root_context), networks)
