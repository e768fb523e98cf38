"""systems/estimator.py and systems/policy.py: ports, layout, outputs vs the torch networks, randomness."""

import numpy as np
import pytest
import torch
from pydrake.systems.analysis import Simulator

from models.reference_robots import reference_robot
from systems.estimator import Estimator
from systems.networks import NetworkConfig, make_networks
from systems.policy import Policy, actor_observation_layout, correlated_noise

NOMINAL_Q = np.array(reference_robot("a1").nominal_q)


def _trained_like(variant_name, seed=0, **config):
    """Networks whose normalisers have non-trivial statistics, so normalisation is exercised."""
    networks = make_networks(variant_name, seed, NetworkConfig(**config))
    rng = np.random.default_rng(seed)
    for norm in (networks.estimator_normalizer, networks.actor_normalizer, networks.critic_normalizer):
        norm.update(torch.as_tensor(rng.normal(0.3, 1.5, (32, norm.size)), dtype=torch.float32))
    return networks.eval()


def _fix_random_inputs(system, context, seed=0):
    rng = np.random.default_rng(seed)
    values = {}
    for i in range(system.num_input_ports()):
        port = system.get_input_port(i)
        values[port.get_name()] = rng.standard_normal(port.size())
        port.FixValue(context, values[port.get_name()])
    return values


def _torch_actor_mean(networks, observation):
    return networks.actor_mean(torch.as_tensor(observation, dtype=torch.float32)).numpy().astype(float)


# --- Estimator ------------------------------------------------------------------------------------
def test_estimator_matches_the_torch_estimator():
    networks = _trained_like("ppal")
    system = Estimator(networks)
    context = system.CreateDefaultContext()
    history = _fix_random_inputs(system, context)["observation_history"]
    expected = networks.estimate(torch.as_tensor(history, dtype=torch.float32)).numpy()
    velocity = system.GetOutputPort("velocity_estimate").Eval(context)
    morphology = system.GetOutputPort("morphology_estimate").Eval(context)
    np.testing.assert_allclose(np.concatenate([velocity, morphology]), expected, rtol=1e-5, atol=1e-6)
    assert velocity.shape == (3,) and morphology.shape == (17,)


def test_estimator_ports_and_feedthrough():
    system = Estimator(make_networks("moral", 0))
    assert system.num_input_ports() == 1 and system.GetInputPort("observation_history").size() == 270
    assert [system.get_output_port(i).get_name() for i in range(2)] == ["velocity_estimate", "morphology_estimate"]
    assert system.HasDirectFeedthrough(0, 0) and system.HasDirectFeedthrough(0, 1)
    assert system.num_discrete_state_groups() == 0 and system.num_continuous_states() == 0


def test_estimator_follows_its_input():
    system = Estimator(make_networks("ppal", 0))
    context = system.CreateDefaultContext()
    port = system.GetInputPort("observation_history")
    port.FixValue(context, np.zeros(270))
    first = system.GetOutputPort("velocity_estimate").Eval(context).copy()
    port.FixValue(context, np.ones(270))  # the cached network output must be invalidated
    assert not np.allclose(system.GetOutputPort("velocity_estimate").Eval(context), first)


# --- Policy ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("name, size", [("moral", 77), ("moral_blind", 77), ("moral_plus", 77), ("ppal", 185)])
def test_policy_ports_and_sizes(name, size):
    system = Policy(make_networks(name, 0), name, NOMINAL_Q)
    inputs = [system.get_input_port(i).get_name() for i in range(system.num_input_ports())]
    expected = ["velocity_estimate", "observation", "morphology_estimate"]
    assert inputs == expected + (["heightmap_noisy"] if name == "ppal" else [])
    assert system.HasInputPort("heightmap_noisy") == (name == "ppal")
    outputs = {system.get_output_port(i).get_name(): system.get_output_port(i).size()
               for i in range(system.num_output_ports())}
    assert outputs == {"joint_position_command": 12, "action": 12, "actor_observation": size}
    assert not system.HasAnyDirectFeedthrough()
    assert actor_observation_layout(name)["morphology_estimate"].stop == size


def test_actor_observation_layout_order():
    assert actor_observation_layout("ppal") == {
        "velocity_estimate": slice(0, 3), "observation": slice(3, 48), "nominal_q": slice(48, 60),
        "heightmap_noisy": slice(60, 168), "morphology_estimate": slice(168, 185)}
    assert actor_observation_layout("moral_blind") == {
        "velocity_estimate": slice(0, 3), "observation": slice(3, 48), "nominal_q": slice(48, 60),
        "morphology_estimate": slice(60, 77)}


def test_policy_initial_state_holds_the_nominal_pose():
    system = Policy(make_networks("ppal", 0), "ppal", NOMINAL_Q)
    context = system.CreateDefaultContext()
    np.testing.assert_array_equal(system.GetOutputPort("joint_position_command").Eval(context), NOMINAL_Q)
    np.testing.assert_array_equal(system.GetOutputPort("action").Eval(context), np.zeros(12))


@pytest.mark.parametrize("name", ["ppal", "moral_blind"])
def test_deterministic_update_is_nominal_plus_scaled_actor_mean(name):
    networks = _trained_like(name, seed=4)
    system = Policy(networks, name, NOMINAL_Q, control_period=0.01, stochastic=False)
    context = system.CreateDefaultContext()
    inputs = _fix_random_inputs(system, context, seed=1)
    parts = [inputs["velocity_estimate"], inputs["observation"], NOMINAL_Q]
    if name == "ppal":
        parts.append(inputs["heightmap_noisy"])
    observation = np.concatenate(parts + [inputs["morphology_estimate"]])
    mean = _torch_actor_mean(networks, observation)

    updated = system.EvalUniquePeriodicDiscreteUpdate(context)
    context.SetDiscreteState(updated)
    np.testing.assert_array_equal(system.GetOutputPort("actor_observation").Eval(context), observation)
    np.testing.assert_allclose(system.GetOutputPort("action").Eval(context), mean, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(system.GetOutputPort("joint_position_command").Eval(context),
                               NOMINAL_Q + 0.6 * mean, rtol=1e-5, atol=1e-6)
    # Deterministic mode ignores the seed.
    other = Policy(networks, name, NOMINAL_Q, stochastic=False, seed=99)
    other_context = other.CreateDefaultContext()
    _fix_random_inputs(other, other_context, seed=1)
    np.testing.assert_array_equal(other.EvalUniquePeriodicDiscreteUpdate(other_context).get_vector(1).value(),
                                  updated.get_vector(1).value())


def test_actor_observation_places_each_input_by_layout():
    system = Policy(make_networks("ppal", 0), "ppal", NOMINAL_Q)
    context = system.CreateDefaultContext()
    marks = {"velocity_estimate": 1.0, "observation": 2.0, "heightmap_noisy": 4.0, "morphology_estimate": 5.0}
    for name, value in marks.items():
        port = system.GetInputPort(name)
        port.FixValue(context, np.full(port.size(), value))
    observation = system.ActorObservation(context)
    for name, part in actor_observation_layout("ppal").items():
        expected = NOMINAL_Q if name == "nominal_q" else np.full(part.stop - part.start, marks[name])
        np.testing.assert_array_equal(observation[part], expected)


def _rollout_actions(system, context, steps=3):
    """Actions of `steps` control updates simulated from `context` (updates at t = 0, 0.01, ...)."""
    simulator = Simulator(system, context)
    actions = []
    for k in range(steps):
        simulator.AdvanceTo(0.01 * k + 0.005)
        actions.append(system.GetOutputPort("action").Eval(context).copy())
    return np.array(actions)


def test_stochastic_actions_are_reproducible_from_the_seed():
    networks = _trained_like("ppal", seed=2, action_std=0.5)
    system = Policy(networks, "ppal", NOMINAL_Q, stochastic=True, seed=5)
    first_context = system.CreateDefaultContext()
    inputs = _fix_random_inputs(system, first_context, seed=3)
    first = _rollout_actions(system, first_context)

    again = system.CreateDefaultContext()
    _fix_random_inputs(system, again, seed=3)
    np.testing.assert_array_equal(_rollout_actions(system, again), first)

    # Resetting the state of a used Context replays the same noise.
    system.SetDefaultContext(first_context)
    first_context.SetTime(0.0)
    np.testing.assert_array_equal(_rollout_actions(system, first_context), first)

    # Inputs are constant, so the mean is too: the noise changes every step and is std * N(0, I)
    # from numpy.random.default_rng([seed, counter]).
    observation = np.concatenate([inputs["velocity_estimate"], inputs["observation"], NOMINAL_Q,
                                  inputs["heightmap_noisy"], inputs["morphology_estimate"]])
    mean = _torch_actor_mean(networks, observation)
    for counter, action in enumerate(first):
        eps = np.random.default_rng([5, counter]).standard_normal(12)
        np.testing.assert_allclose(action, mean + 0.5 * eps, rtol=1e-5, atol=1e-5)
    assert not np.allclose(first[0], first[1])


def test_stochastic_actions_differ_across_seeds():
    networks = _trained_like("moral", seed=0)
    actions = {}
    for seed in (0, 1):
        system = Policy(networks, "moral", NOMINAL_Q, stochastic=True, seed=seed)
        context = system.CreateDefaultContext()
        _fix_random_inputs(system, context)
        actions[seed] = _rollout_actions(system, context, steps=2)
    assert not np.allclose(actions[0], actions[1])
    # set_seed switches a context to another seed's stream.
    system = Policy(networks, "moral", NOMINAL_Q, stochastic=True, seed=0)
    context = system.CreateDefaultContext()
    _fix_random_inputs(system, context)
    system.set_seed(context, 1)
    np.testing.assert_array_equal(_rollout_actions(system, context, steps=2), actions[1])


def test_correlated_noise_is_an_ar1_process_from_the_same_white_noise():
    white = np.random.default_rng(0).standard_normal((4, 12))
    previous = np.random.default_rng(1).standard_normal((4, 12))
    assert correlated_noise(white, previous, np.array([0, 1, 2, 3]), 0.0) is white  # rho 0: bit for bit
    eps = correlated_noise(white, previous, np.array([0, 1, 0, 5]), 0.8)
    np.testing.assert_array_equal(eps[[0, 2]], white[[0, 2]])  # an episode's first update: stationary draw
    np.testing.assert_allclose(eps[[1, 3]], 0.8 * previous[[1, 3]] + 0.6 * white[[1, 3]])
    np.testing.assert_allclose(correlated_noise(white[1], previous[1], 7, 0.8), eps[1])


def test_correlated_action_noise_keeps_its_std_and_correlates_consecutive_updates():
    networks = _trained_like("moral", seed=0, action_std=0.5)
    steps = 3000
    actions = {}
    for rho in (0.0, 0.9):
        system = Policy(networks, "moral", NOMINAL_Q, stochastic=True, seed=4, noise_correlation=rho)
        context = system.CreateDefaultContext()
        inputs = _fix_random_inputs(system, context, seed=1)
        actions[rho] = _rollout_actions(system, context, steps=steps)
    observation = np.concatenate([inputs["velocity_estimate"], inputs["observation"], NOMINAL_Q,
                                  inputs["morphology_estimate"]])
    mean = _torch_actor_mean(networks, observation)
    for rho, a in actions.items():
        eps = (a - mean) / 0.5  # constant inputs: the mean is constant, what is left is the noise
        lag1 = np.mean([np.corrcoef(eps[:-1, j], eps[1:, j])[0, 1] for j in range(12)])
        assert lag1 == pytest.approx(rho, abs=0.05), rho
        assert eps.std() == pytest.approx(1.0, abs=0.1 if rho else 0.03), rho  # 3000 updates, tau 10
    # The same white noise underneath: the first update is identical, the rest is the AR(1) filter of it.
    np.testing.assert_allclose(actions[0.9][0], actions[0.0][0], atol=1e-6)
    white = (actions[0.0] - mean) / 0.5
    filtered = [white[0]]
    for w in white[1:]:
        filtered.append(0.9 * filtered[-1] + np.sqrt(1 - 0.81) * w)
    np.testing.assert_allclose((actions[0.9] - mean) / 0.5, filtered, atol=1e-4)
    # A reset Context starts the process afresh (its first update ignores the last one's noise).
    system = Policy(networks, "moral", NOMINAL_Q, stochastic=True, seed=4, noise_correlation=0.9)
    context = system.CreateDefaultContext()
    _fix_random_inputs(system, context, seed=1)
    _rollout_actions(system, context, steps=5)
    system.set_seed(context, 4)
    context.SetTime(0.0)
    np.testing.assert_allclose(_rollout_actions(system, context, steps=5), actions[0.9][:5], atol=1e-12)


@pytest.mark.parametrize("rho", [-0.1, 1.0, 1.5, True, "0.5"])
def test_noise_correlation_outside_its_range_is_rejected(rho):
    with pytest.raises(ValueError, match=r"noise_correlation: must be a number in \[0, 1\)"):
        Policy(make_networks("moral", 0), "moral", NOMINAL_Q, stochastic=True, noise_correlation=rho)


def test_policy_is_a_zero_order_hold_at_the_control_period():
    system = Policy(make_networks("moral", 0), "moral", NOMINAL_Q, control_period=0.02, stochastic=True)
    context = system.CreateDefaultContext()
    _fix_random_inputs(system, context)
    simulator = Simulator(system, context)
    simulator.AdvanceTo(0.001)
    held = system.GetOutputPort("joint_position_command").Eval(context).copy()
    assert not np.allclose(held, NOMINAL_Q)  # the update at t = 0 already acted
    simulator.AdvanceTo(0.019)
    np.testing.assert_array_equal(system.GetOutputPort("joint_position_command").Eval(context), held)
    simulator.AdvanceTo(0.021)
    assert not np.allclose(system.GetOutputPort("joint_position_command").Eval(context), held)


def test_policy_refuses_networks_of_another_variant_and_bad_arguments():
    with pytest.raises(ValueError, match="networks are for variant 'moral_blind'.*actor input 77 vs 185"):
        Policy(make_networks("moral_blind", 0), "ppal", NOMINAL_Q)
    with pytest.raises(ValueError, match="nominal_q must have 12"):
        Policy(make_networks("ppal", 0), "ppal", NOMINAL_Q[:11])
    with pytest.raises(ValueError, match="seed"):
        Policy(make_networks("ppal", 0), "ppal", NOMINAL_Q, seed=-1)


def test_estimator_feeds_policy_in_a_diagram():
    from pydrake.systems.framework import DiagramBuilder

    networks = _trained_like("ppal", seed=6)
    builder = DiagramBuilder()
    estimator = builder.AddSystem(Estimator(networks))
    policy = builder.AddSystem(Policy(networks, "ppal", NOMINAL_Q))
    for name in ("velocity_estimate", "morphology_estimate"):
        builder.Connect(estimator.GetOutputPort(name), policy.GetInputPort(name))
    for system, name in ((estimator, "observation_history"), (policy, "observation"), (policy, "heightmap_noisy")):
        builder.ExportInput(system.GetInputPort(name), name)
    builder.ExportOutput(policy.GetOutputPort("joint_position_command"), "joint_position_command")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    rng = np.random.default_rng(7)
    history, observation, heightmap = rng.standard_normal(270), rng.standard_normal(45), rng.standard_normal(108)
    for name, value in (("observation_history", history), ("observation", observation), ("heightmap_noisy", heightmap)):
        diagram.GetInputPort(name).FixValue(context, value)
    Simulator(diagram, context).AdvanceTo(0.005)
    estimate = networks.estimate(torch.as_tensor(history, dtype=torch.float32)).numpy().astype(float)
    o_a = np.concatenate([estimate[:3], observation, NOMINAL_Q, heightmap, estimate[3:]])
    np.testing.assert_allclose(diagram.GetOutputPort("joint_position_command").Eval(context),
                               NOMINAL_Q + 0.6 * _torch_actor_mean(networks, o_a), rtol=1e-5, atol=1e-5)


def test_set_weights_in_context_matches_a_policy_built_with_them():
    """Weights are Context parameters: loading new ones equals building with them, and caches follow."""
    from diagrams.controller import make_controller, set_controller_weights

    old, new = make_networks("moral_blind", 0), make_networks("moral_blind", 1)
    history = np.linspace(-1, 1, 270)
    for system_type in (Estimator,):
        system = system_type(old)
        context = system.CreateDefaultContext()
        system.get_input_port().FixValue(context, history)
        before = system.GetOutputPort("velocity_estimate").Eval(context).copy()
        system.SetWeights(context, new)
        after = system.GetOutputPort("velocity_estimate").Eval(context)
        reference = system_type(new)
        ref_context = reference.CreateDefaultContext()
        reference.get_input_port().FixValue(ref_context, history)
        assert not np.allclose(before, after)
        assert np.array_equal(after, reference.GetOutputPort("velocity_estimate").Eval(ref_context))

    controller_old = make_controller(old, "moral_blind", NOMINAL_Q)
    controller_new = make_controller(new, "moral_blind", NOMINAL_Q)
    outputs = []
    for controller, load in ((controller_old, True), (controller_new, False)):
        simulator = Simulator(controller)
        context = simulator.get_mutable_context()
        if load:
            set_controller_weights(controller, context, new)
        proprioception = np.r_[1, 0, 0, 0, np.zeros(3), NOMINAL_Q, np.zeros(12)]
        controller.GetInputPort("proprioception").FixValue(context, proprioception)
        controller.GetInputPort("velocity_command").FixValue(context, [0.5, 0, 0])
        simulator.AdvanceTo(0.015)  # two policy updates (t = 0 and 0.01)
        outputs.append(controller.GetOutputPort("action").Eval(context).copy())
    assert np.any(outputs[0] != 0) and np.array_equal(outputs[0], outputs[1])
    with pytest.raises(ValueError, match="variant"):
        controller_old.GetSubsystemByName("policy").SetWeights(controller_old.CreateDefaultContext(),
                                                               make_networks("ppal", 0))
