"""The vectorised training environment against the TrainingLoop Diagram it stands in for.

Real plants and the real LeafSystem Diagram on both sides: the VectorEnv must reproduce, step for step,
the observations, actions, rewards and terminations of an EnvSlot on the same world and seed.
"""

import dataclasses

import numpy as np
import pytest

from diagrams.plant_setup import RobotIndices, nominal_positions
from models.reference_robots import reference_robot
from models.terrain.base import FlatTerrain
from models.terrain.factory import FlatConfig, make_terrain
from systems.contacts import summarize_contacts
from systems.networks import NetworkConfig, make_networks
from systems.reward_terms import REWARD_TERMS
from training.config import EnvConfig, config_from_dict, config_to_dict, named_config
from training.env import EnvSlot, World
from training.vector_env import VectorEnv
from training.vector_plant import RobotGroupPlant
from training.vector_worker import VectorRolloutWorker, worker_class
from training.worker import RolloutRequest, RolloutWorker, WorkerSpec


def _env_config(first_change_random=False, **changes):
    env = named_config("smoke").env
    # Commands every 0.1 s and the sensor's 0.2 s scans with latency: every event path runs within a second.
    # With first_change_random every 0.5 s, so that the seeded first change lands on one of 50 ticks.
    commands = dataclasses.replace(env.commands, resample_period=0.5 if first_change_random else 0.1,
                                   first_change_random=first_change_random)
    return dataclasses.replace(env, episode_length_s=3.0, commands=commands, **changes)


@pytest.mark.parametrize("robot, kind, variant, rho, first_change_random",
                         [("a1", "flat", "moral_plus", 0.0, False), ("aliengo", "stairs", "ppal", 0.9, False),
                          ("a1", "flat", "moral_plus", 0.0, True)])
def test_vector_env_reproduces_the_training_loop_diagram(robot, kind, variant, rho, first_change_random):
    env = _env_config(first_change_random)
    if first_change_random:  # the episode below (seed 77) changes its first command off the 0.5 s grid
        from systems.velocity_command_source import first_change_time

        assert first_change_time(env.commands, 77, env.simulation.control_period) % 0.5 > 1e-9
    # foot_clearance and swing_height are off by default; on here, so both sides must agree on the foot
    # heights and swing apexes too.
    weights = dataclasses.replace(named_config("smoke").rewards, foot_clearance=-5.0, swing_height=6.0)
    networks = make_networks(variant, 3, NetworkConfig(action_std=0.3))
    terrain = FlatTerrain(0.0, 0.9) if kind == "flat" else make_terrain(kind, 0.6, 4)
    world = World(robot, 0, reference_robot(robot), kind, 0, terrain)
    # rho: the action noise's correlation (runner.action_noise_correlation), white on the first case.
    slot = EnvSlot(env, weights, networks, variant, noise_correlation=rho)
    slot.build(world, seed=1)
    slot.reset(77)
    vector = VectorEnv(env, weights, networks, variant, 1, noise_correlation=rho)
    vector.build([world])
    vector.reset(0, 77)
    vector.refresh()
    commands, scans, steps, touchdowns = set(), set(), 0, 0
    swing_height = REWARD_TERMS.index("swing_height")
    for _ in range(300):
        critic, history = slot.observe()
        v_critic, v_history = vector.observe()
        a, b = slot.step(), vector.step()
        steps += 1
        np.testing.assert_allclose(v_critic[0], critic, atol=1e-9)
        np.testing.assert_allclose(v_history[0], history, atol=1e-9)
        np.testing.assert_allclose(b.actor_observation[0], a.actor_observation, atol=1e-9)
        np.testing.assert_allclose(b.action[0], a.action, atol=1e-9)
        np.testing.assert_allclose(b.reward_terms[0], a.reward_terms, atol=1e-12)
        np.testing.assert_array_equal(b.command[0], a.command)
        assert (bool(b.terminated[0]), bool(b.timed_out[0])) == (a.terminated, a.timed_out)
        assert b.termination_cause[0] == a.termination_cause
        commands.add(tuple(a.command))
        scans.add(float(critic[-1]))
        touchdowns += a.reward_terms[swing_height] > 0
        if a.terminated or a.timed_out:
            break
    # The comparison covered command draws, published scans and scored swings, not just the first tick.
    assert steps >= 30 and len(commands) >= 3 and len(scans) >= 2 and touchdowns >= 1


def test_robots_sharing_a_plant_move_as_they_would_alone():
    env = _env_config()
    weights = named_config("smoke").rewards
    networks = make_networks("moral_plus", 3, NetworkConfig(action_std=0.3))
    worlds = [World(r, 0, reference_robot(r), k, 0, make_terrain(k, 0.3, 2))
              for r, k in [("a1", "flat"), ("anymal_c", "stairs"), ("aliengo", "flat")]]
    shared = VectorEnv(env, weights, networks, "moral_plus", 3, robots_per_plant=2)
    shared.build(worlds)
    assert [len(g) for g in shared._groups] == [2, 1]
    alone = []
    for k, world in enumerate(worlds):
        shared.reset(k, 10 + k)
        single = VectorEnv(env, weights, networks, "moral_plus", 1)
        single.build([world])
        single.reset(0, 10 + k)
        single.refresh()
        alone.append(single)
    shared.refresh()
    for _ in range(5):
        step = shared.step()
        for k, single in enumerate(alone):
            own = single.step()
            # SAP iterates a plant until all of it converges: neighbours differ at the solver's tolerance.
            np.testing.assert_allclose(step.actor_observation[k], own.actor_observation[0], atol=1e-5)
            np.testing.assert_allclose(shared.observe()[0][k], single.observe()[0][0], atol=1e-5)


def test_penetration_query_classifies_contacts_as_the_contact_results_do():
    a1, anymal = reference_robot("a1"), reference_robot("anymal_c")
    config = _env_config().simulation
    group = RobotGroupPlant([a1, anymal, a1], [FlatTerrain(0.0, 0.8)] * 3, config)
    group.place(0, group.spawn_positions(0))  # standing
    on_its_back = group.terrain.tile_spawn_xy(1).tolist() + [0.5 * anymal.base_size[2]]
    upside_down = nominal_positions(anymal, on_its_back, [0.0, 1.0, 0.0, 0.0])
    group.place(1, upside_down)  # base and legs on the ground
    crossed = group.spawn_positions(2)
    crossed[7:19] = [-0.8, 0.8, -1.5, 0.8, 0.8, -1.5, 0.1, 1.0, -1.5, -0.1, 1.0, -1.5]  # front legs crossed
    group.place(2, crossed)
    group.set_targets(np.array([p[7:19] for p in (group.spawn_positions(0), upside_down, crossed)]))
    group.advance(40)
    feet, non_foot, self_pairs = group.contacts()
    results = group.plant.get_contact_results_output_port().Eval(group.context)
    for i, instance in enumerate(group.instances):
        indices = RobotIndices.of(group.plant, group._diagram.GetSubsystemByName("scene_graph"), instance)
        summary = summarize_contacts(results, indices)
        assert [g in summary.foot_ground for g in indices.foot_geometry_by_leg] == list(feet[i])
        assert (summary.non_foot_ground, summary.self_collision) == (non_foot[i], self_pairs[i])
    assert feet[0].all() and non_foot[1] > 0 and self_pairs[2] > 0  # each case happened


def _tiny_config():
    c = named_config("smoke")
    env = dataclasses.replace(c.env, robots=["a1"], terrain_kinds=["flat"], episode_length_s=0.1, vectorized=True)
    return dataclasses.replace(c, env=env)


def _request(config, steps):
    networks = make_networks(config.env.variant, 0)
    weights = {k: v.numpy() for k, v in networks.state_dict().items()}
    curriculum = {"robots": {"a1": [(0, reference_robot("a1"))]}, "terrains": {"a1": {"flat": [(5, FlatConfig())]}}}
    return RolloutRequest(0, steps, weights, curriculum)


def test_vector_worker_returns_what_the_slot_worker_returns():
    config = _tiny_config()
    spec = WorkerSpec(config_to_dict(config), index=0, num_envs=3, seed=3)
    assert worker_class(spec) is VectorRolloutWorker
    slot_spec = WorkerSpec(config_to_dict(dataclasses.replace(config, env=dataclasses.replace(
        config.env, vectorized=False))), index=0, num_envs=3, seed=3)
    assert worker_class(slot_spec) is RolloutWorker
    T = 60
    worker = VectorRolloutWorker(spec)
    a, b = worker.collect(_request(config, T)), VectorRolloutWorker(spec).collect(_request(config, T))
    reference = RolloutWorker(slot_spec).collect(_request(config, T))
    for name in ("actor", "critic", "history", "actions", "rewards", "reward_terms", "dones", "timeouts",
                 "robot_ids", "terrain_ids", "is_zero", "nu_lin", "nu_zero", "forfeit_s", "last_critic",
                 "last_history"):
        assert getattr(a, name).shape == getattr(reference, name).shape, name
        assert getattr(a, name).dtype == getattr(reference, name).dtype, name
    # Time-outs are bootstrapped with the o^v the episode was cut in; every done starts a new episode.
    assert a.timeouts.sum() == len(a.timeout_index) == len(a.timeout_critic) > 0
    for (t, k), critic in zip(a.timeout_index, a.timeout_critic):
        assert a.timeouts[t, k] and a.dones[t, k]
    terminated = a.dones & ~a.timeouts
    assert np.allclose(a.rewards, np.maximum(a.reward_terms.sum(axis=2), 0) - 0.2 * terminated, atol=1e-6)
    assert len(a.episodes) == int(a.dones.sum())
    assert np.all(a.robot_ids == 0) and np.all(a.terrain_ids == 5)
    # Per-terrain time and falls, as the slot worker counts them: every env-step, every early termination.
    for result in (a, reference):
        assert sum(result.stats["terrain_seconds"].values()) == pytest.approx(T * 3 * 0.01)
        falls = sum(e["terminated"] for e in result.episodes)
        assert sum(result.stats["terrain_falls"].values()) == falls
        assert set(result.stats["terrain_falls"]) <= set(result.stats["terrain_seconds"])
    # The worlds are redrawn together every max(rebuild_period_s, episode_length_s) = 0.5 s = 50 steps.
    assert a.stats["builds"] == 2 and np.all(a.dones[49])
    # Same recipe, same streams: identical rollouts; the actions are sampled, not the mean.
    for name in ("actor", "critic", "actions", "rewards", "dones"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert np.std(a.actions) > 0.1


def test_both_workers_take_the_noise_correlation_from_the_runner_config():
    config = _tiny_config()
    config = dataclasses.replace(config, runner=dataclasses.replace(config.runner, action_noise_correlation=0.75))
    vector = VectorRolloutWorker(WorkerSpec(config_to_dict(config), index=0, num_envs=1, seed=3))
    assert vector.env.noise_correlation == 0.75
    slots = RolloutWorker(WorkerSpec(config_to_dict(dataclasses.replace(config, env=dataclasses.replace(
        config.env, vectorized=False))), index=0, num_envs=1, seed=3))
    assert slots.slots[0].noise_correlation == 0.75
    slots.slots[0].build(World("a1", 0, reference_robot("a1"), "flat", 0, FlatTerrain(0.0, 0.9)), seed=1)
    policy = slots.slots[0].loop.closed_loop.controller.GetSubsystemByName("policy")
    assert policy.noise_correlation == 0.75


def test_vectorized_needs_the_plant_pd_and_point_contact():
    with pytest.raises(ValueError, match="env.joint_controller"):
        EnvConfig(vectorized=True, joint_controller="actuator_net")
    simulation = dataclasses.replace(EnvConfig().simulation, contact_model="hydroelastic")
    with pytest.raises(ValueError, match="env.simulation.contact_model"):
        EnvConfig(vectorized=True, simulation=simulation)
    with pytest.raises(ValueError, match="robots_per_plant"):
        VectorEnv(EnvConfig(), named_config("smoke").rewards, make_networks("moral_plus", 0), "moral_plus", 4,
                  robots_per_plant=0)


@pytest.mark.parametrize("noise, vectorized", [([0.0, 0.0], True), ([0.03, 0.03], True), ([0.03, 0.03], False)])
def test_env_heightmap_noise_sets_the_actors_scan_noise(noise, vectorized):
    """env.heightmap_noise reaches both workers' sensors: Hn - H (actor scan minus the critic's) stays within
    the drawn scale and reaches it; [0, 0] gives the actor the exact scan."""
    from systems.policy import actor_observation_layout
    from systems.variants import HEIGHTMAP_SIZE

    config = _tiny_config()
    config = dataclasses.replace(config, env=dataclasses.replace(config.env, variant="ppal", heightmap_noise=noise,
                                                                       vectorized=vectorized))
    spec = WorkerSpec(config_to_dict(config), index=0, num_envs=2, seed=3)
    networks = make_networks("ppal", 0)
    weights = {k: v.numpy() for k, v in networks.state_dict().items()}
    curriculum = {"robots": {"a1": [(0, reference_robot("a1"))]}, "terrains": {"a1": {"flat": [(5, FlatConfig())]}}}
    result = worker_class(spec)(spec).collect(RolloutRequest(0, 30, weights, curriculum))
    diff = result.actor[..., actor_observation_layout("ppal")["heightmap_noisy"]] - result.critic[..., -HEIGHTMAP_SIZE:]
    assert np.abs(diff).max() <= noise[1] + 1e-6
    assert np.abs(diff).max() >= 0.9 * noise[1]


def test_env_heightmap_noise_is_checked():
    for bad in ([0.1, 0.02], [-0.01, 0.02], [0.0, 0.6], [0.02], [0.0, float("nan")]):
        with pytest.raises(ValueError, match=r"env.heightmap_noise: must be \[lo, hi\] with 0 <= lo <= hi <= 0.5 m"):
            EnvConfig(heightmap_noise=bad)
    assert EnvConfig().heightmap_noise == [0.02, 0.1]  # the paper's U(0.02, 0.1)
    config = dataclasses.replace(_tiny_config(), env=dataclasses.replace(_tiny_config().env, heightmap_noise=[0.0, 0.02]))
    assert config_from_dict(config_to_dict(config)).env.heightmap_noise == [0.0, 0.02]
