"""Training end to end: configs, the RewardSystem in a real plant, rollout workers, the smoke run with
resume, a worker killed mid-iteration, and the Ray backend."""

import dataclasses
import json
import os
import shutil
import signal
from pathlib import Path

import numpy as np
import pytest
import torch
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from diagrams.cli import main
from diagrams.closed_loop import connect_joint_torque_inputs
from diagrams.simulation import make_simulation_diagram
from diagrams.standing import standing_joint_targets
from models.reference_robots import reference_robot
from models.terrain.factory import FlatConfig
from systems.checkpoint import checkpoint_variant
from systems.joint_pd_controller import JointPdController
from systems.networks import make_networks
from systems.reward import RewardSystem
from systems.reward_terms import REWARD_TERMS, TRACKING_TERMS, RewardWeights
from training.checkpoint_files import checkpoint_iterations, latest_checkpoint
from training.config import (
    config_from_dict,
    config_to_dict,
    dump_config,
    load_config,
    named_config,
    validate,
)
from training.runner import Runner
from training.warm_start import can_widen, shares_actor, shares_networks
from training.weight_average import averaged_run_payload
from training.worker import RolloutRequest, RolloutWorker, WorkerSpec


# --- configs ----------------------------------------------------------------------------------------
def test_shipped_configs_load_with_the_papers_numbers():
    for name, variant in (("moral", "moral"), ("moral_blind", "moral_blind"), ("moral_plus", "moral_plus"),
                          ("ppal", "ppal")):
        c = named_config(name)
        assert c.env.variant == variant
        assert (c.ppo.gamma, c.ppo.lam, c.ppo.num_learning_epochs, c.ppo.num_mini_batches) == (0.997, 0.95, 4, 6)
        assert (c.ppo.value_loss_coef, c.ppo.entropy_coef, c.ppo.estimator_beta) == (0.5, 0.0, 0.04)
        assert (c.runner.num_envs, c.runner.steps_per_env) == (450, 120)
        assert c.rewards.termination == -0.2
        assert c.robot_curriculum.particle_filter.num_particles == 30
        assert c.terrain_curriculum.particle_filter.num_particles == 12
        assert c.terrain_curriculum.sampling_range.initial == 0.1
        assert c.env.simulation.time_step == 0.001  # fresh training at 1 ms (a departure: see the configs)
    assert named_config("moral").env.robots == ["a1"]
    assert named_config("ppal").env.robots == ["a1", "aliengo", "anymal_b", "anymal_c"]


ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("path", sorted((ROOT / "training" / "configs").glob("*.yaml")), ids=lambda p: p.stem)
def test_every_committed_stage_config_loads_and_starts_from_a_committed_checkpoint(path):
    """The stage configs are the training record docs/training.md reproduces: each must load, and a
    stage that starts from another's checkpoint must name one that is committed."""
    config = load_config(path)
    assert config.name == path.stem
    if config.runner.init_checkpoint:
        assert (ROOT / config.runner.init_checkpoint).is_file(), config.runner.init_checkpoint
        stored = checkpoint_variant(ROOT / config.runner.init_checkpoint)
        assert shares_networks(stored, config.env.variant) or (
            config.runner.init_widen_actor and can_widen(stored, config.env.variant)) or (
            config.runner.init_fresh_critic and shares_actor(stored, config.env.variant))


def test_config_yaml_round_trip_and_errors_name_the_field(tmp_path):
    c = named_config("smoke")
    path = tmp_path / "c.yaml"
    path.write_text(dump_config(c))
    assert load_config(path) == c
    assert config_from_dict(config_to_dict(c)) == c
    path.write_text("runner:\n  workers: 0\n")
    with pytest.raises(ValueError, match="runner.workers"):
        load_config(path)
    path.write_text("env:\n  variant: blind\n")
    with pytest.raises(ValueError, match="env.variant"):
        load_config(path)
    path.write_text("runner:\n  no_such_field: 1\n")
    with pytest.raises(ValueError, match="no_such_field"):
        load_config(path)
    with pytest.raises(ValueError, match="unknown config"):
        named_config("nope")
    with pytest.raises(ValueError, match="runner.backend"):
        validate(dataclasses.replace(c, runner=dataclasses.replace(c.runner, backend="slurm")))
    path.write_text("runner:\n  action_noise_correlation: 1.0\n")
    with pytest.raises(ValueError, match=r"runner.action_noise_correlation: must be a number in \[0, 1\)"):
        load_config(path)


# --- the RewardSystem on a real plant -------------------------------------------------------------
def _standing_reward_diagram(morphology, q_des, base_quat=None):
    sim = make_simulation_diagram(morphology)
    builder = DiagramBuilder()
    builder.AddSystem(sim.diagram)
    reward = builder.AddSystem(RewardSystem(morphology, sim.terrain, sim.indices, RewardWeights()))
    q_source = builder.AddSystem(ConstantVectorSource(q_des))
    command = builder.AddSystem(ConstantVectorSource(np.zeros(3)))
    builder.Connect(q_source.get_output_port(), sim.diagram.GetInputPort("joint_position_command"))
    builder.Connect(q_source.get_output_port(), reward.GetInputPort("joint_position_command"))
    builder.Connect(command.get_output_port(), reward.GetInputPort("velocity_command"))
    for name in ("robot_state", "body_poses", "body_spatial_velocities", "contact_results"):
        builder.Connect(sim.diagram.GetOutputPort(name), reward.GetInputPort(name))
    torque = builder.AddSystem(JointPdController(morphology))  # the plant PD's torque (see closed_loop.py)
    connect_joint_torque_inputs(builder, torque, sim.diagram.GetOutputPort("robot_state"), q_source.get_output_port())
    builder.Connect(torque.GetOutputPort("joint_torques"), reward.GetInputPort("joint_torques"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    positions = sim.spawn_positions()
    if base_quat is not None:
        positions[0:4] = base_quat
        positions[6] += 0.3
    sim.set_spawn_state(context, positions)
    simulator.Initialize()
    return diagram, simulator, reward


def test_reward_system_scores_a_standing_robot_under_a_zero_command():
    m = reference_robot("a1")
    diagram, simulator, reward = _standing_reward_diagram(m, standing_joint_targets(m))
    simulator.AdvanceTo(1.5)
    context = reward.GetMyContextFromRoot(simulator.get_context())
    terms = dict(zip(REWARD_TERMS, reward.GetOutputPort("reward_terms").Eval(context)))
    dt = 0.01
    # Standing still under a zero command: velocity rewards at their maximum (weights x dt) ...
    assert terms["lin_vel"] == pytest.approx(3.0 * dt, rel=1e-3)
    assert terms["ang_vel"] == pytest.approx(1.5 * dt, rel=1e-3)
    # ... constant q_des: both action-rate terms exactly zero; no foot in the air: no air-time penalty.
    assert terms["action_smoothness"] == 0.0 and terms["action_smoothness_2"] == 0.0
    assert terms["air_time"] == 0.0
    # Holding the standing targets costs torque (gravity), the penalty is tau^2 weighted.
    x = diagram.GetSystems()[0].GetOutputPort("robot_state").Eval(
        diagram.GetSystems()[0].GetMyContextFromRoot(simulator.get_context()))
    tau = np.clip(np.asarray(m.kp) * (standing_joint_targets(m) - x[7:19]) - np.asarray(m.kd) * x[25:37],
                  -np.asarray(m.torque_limit), np.asarray(m.torque_limit))
    assert terms["joint_torque"] == pytest.approx(-3.5e-5 * dt * float(tau @ tau), rel=1e-6)
    assert abs(terms["joint_acceleration"]) < 1e-6
    assert reward.GetOutputPort("termination").Eval(context)[0] == 0.0
    assert np.array_equal(reward.GetOutputPort("foot_contact").Eval(context), np.ones(4))


def test_reward_system_foot_heights_are_above_the_terrain_under_each_foot():
    # What foot_clearance reads: the bottom of each foot sphere above the ground. Standing, the feet
    # rest on it (to the contact's penetration); spawned 0.3 m higher, they hang 0.3 m above it.
    m = reference_robot("a1")
    _, simulator, reward = _standing_reward_diagram(m, standing_joint_targets(m))
    simulator.AdvanceTo(1.5)
    standing = reward._reward_inputs(reward.GetMyContextFromRoot(simulator.get_context())).foot_height[0]
    assert np.all(np.abs(standing) < 3e-3), standing
    _, simulator, reward = _standing_reward_diagram(m, standing_joint_targets(m), base_quat=[1.0, 0.0, 0.0, 0.0])
    lifted = reward._reward_inputs(reward.GetMyContextFromRoot(simulator.get_context())).foot_height[0]
    np.testing.assert_allclose(lifted, 0.3, atol=0.01)


def test_reward_system_terminates_a_robot_on_its_back():
    m = reference_robot("a1")
    _, simulator, reward = _standing_reward_diagram(m, np.array(m.nominal_q), base_quat=[0.0, 1.0, 0.0, 0.0])
    simulator.AdvanceTo(1.0)
    context = reward.GetMyContextFromRoot(simulator.get_context())
    assert reward.GetOutputPort("termination").Eval(context)[0] == 1.0


# --- a rollout worker in this process ---------------------------------------------------------------
def _tiny_config(**runner):
    c = named_config("smoke")
    env = dataclasses.replace(c.env, robots=["a1"], terrain_kinds=["flat"], episode_length_s=0.1)
    return dataclasses.replace(c, env=env, runner=dataclasses.replace(c.runner, **runner))


def _request(config, steps=25):
    networks = make_networks(config.env.variant, 0)
    weights = {k: v.numpy() for k, v in networks.state_dict().items()}
    curriculum = {"robots": {"a1": [(0, reference_robot("a1"))]}, "terrains": {"a1": {"flat": [(5, FlatConfig())]}}}
    return RolloutRequest(0, steps, weights, curriculum)


def test_worker_rollout_shapes_time_outs_and_reproducibility():
    config = _tiny_config()
    spec = WorkerSpec(config_to_dict(config), index=0, num_envs=2, seed=3)
    a, b = RolloutWorker(spec).collect(_request(config)), RolloutWorker(spec).collect(_request(config))
    T, K = 25, 2
    assert a.actor.shape == (T, K, 77) and a.critic.shape == (T, K, 221) and a.history.shape == (T, K, 270)
    assert a.actions.shape == (T, K, 12) and a.reward_terms.shape == (T, K, len(REWARD_TERMS))
    # 0.1 s episodes = 10 steps: episodes that survive end in time-outs, bootstrapped with their final o^v.
    assert a.timeouts.sum() == len(a.timeout_index) == len(a.timeout_critic)
    assert np.all(a.dones[a.timeouts])
    if len(a.timeout_index):
        t, k = a.timeout_index[0]
        assert a.timeouts[t, k]
    terminated = a.dones & ~a.timeouts
    # The reward is the weighted terms, clipped at 0 (only_positive_rewards), plus the termination penalty.
    assert np.allclose(a.rewards, np.maximum(a.reward_terms.sum(axis=2), 0) - 0.2 * terminated, atol=1e-6)
    assert np.all(a.robot_ids == 0) and np.all(a.terrain_ids == 5)
    assert a.slow_linear.shape == (T, K) and a.slow_linear.dtype == bool  # for skip_slow_commands
    # Same recipe, same streams: identical rollouts.
    for name in ("actor", "critic", "actions", "rewards", "dones"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    # The executed actions come from the stochastic Policy: not the deterministic mean.
    assert np.std(a.actions) > 0.1


# --- the smoke run, resumed ---------------------------------------------------------------------------
def _metrics(run_dir):
    return [json.loads(line) for line in (run_dir / "metrics.jsonl").read_text().splitlines()]


def test_smoke_training_checkpoints_and_resumes(tmp_path, capsys):
    run_dir = tmp_path / "run"
    assert main(["train", "--config", "smoke", "--run-dir", str(run_dir), "--json"]) == 0
    first = json.loads(capsys.readouterr().out)
    assert first["iterations"] == 2 and first["checkpoint"].endswith("model_000002.pt")
    assert latest_checkpoint(run_dir) == 2
    original = (run_dir / "config.yaml").read_text()
    saved_state = torch.load(run_dir / "checkpoints" / "state_000002.pt", weights_only=True)

    with Runner(load_config(run_dir / "config.yaml"), run_dir, resume=True, log=lambda m: None) as runner:
        # Everything the run had is back: iteration, optimiser, learning rate, curricula.
        assert runner.iteration == 2
        assert runner.ppo.learning_rate == saved_state["ppo"]["learning_rate"]
        assert json.loads(saved_state["curricula"])["robots"] == json.loads(
            json.dumps(runner.robot_curriculum.state_dict(), default=lambda x: x.tolist()))
        assert runner.config == load_config(run_dir / "config.yaml")

    # A new run can start from this run's networks (fresh optimiser and curricula); the action std is the
    # new config's (exploration is the new run's choice).
    init = dataclasses.replace(load_config(run_dir / "config.yaml"), runner=dataclasses.replace(
        load_config(run_dir / "config.yaml").runner, init_checkpoint=str(run_dir / "checkpoints" / "model_000002.pt"),
        action_std=0.3))
    with Runner(init, tmp_path / "second", log=lambda m: None) as runner:
        from systems.checkpoint import load_checkpoint
        stored, _, _ = load_checkpoint(run_dir / "checkpoints" / "model_000002.pt")
        assert torch.allclose(stored.actor.std, torch.full((12,), 0.5))
        for name, value in stored.state_dict().items():
            if name == "actor_critic.actor.std":
                assert torch.allclose(runner.networks.actor.std, torch.full((12,), 0.3))
                continue
            assert torch.equal(runner.networks.state_dict()[name], value), name
        assert runner.iteration == 0 and load_config(tmp_path / "second" / "config.yaml") == init

    # runner.init_curricula: the new run also continues the curricula where that run left them, under its
    # own curriculum settings; a checkpoint without its state file, or of other robots, is refused.
    carry = dataclasses.replace(init, runner=dataclasses.replace(init.runner, init_curricula=True))
    with Runner(carry, tmp_path / "third", log=lambda m: None) as runner:
        saved = json.loads(saved_state["curricula"])
        plain = lambda d: json.loads(json.dumps(d, default=lambda x: x.tolist()))
        assert plain(runner.robot_curriculum.state_dict()) == saved["robots"]
        assert plain(runner.terrain_curriculum.state_dict()) == saved["terrains"]
        assert plain(runner.robot_scores.state_dict()) == saved["robot_scores"]
        assert runner.seconds_since_curriculum_update == saved_state["seconds_since_curriculum_update"]
        assert runner.iteration == 0 and runner.curriculum_updates == 0
    lone = tmp_path / "lone" / "model_000002.pt"
    lone.parent.mkdir()
    shutil.copy(run_dir / "checkpoints" / "model_000002.pt", lone)
    with pytest.raises(ValueError, match="runner.init_curricula: needs a run checkpoint model_N.pt with its state"):
        Runner(dataclasses.replace(carry, runner=dataclasses.replace(carry.runner, init_checkpoint=str(lone))),
               tmp_path / "fourth", log=lambda m: None)
    other = dataclasses.replace(carry, env=dataclasses.replace(carry.env, robots=["a1"]))
    with pytest.raises(ValueError, match="runner.init_curricula: .* do not fit this run's robots"):
        Runner(other, tmp_path / "fifth", log=lambda m: None)
    with pytest.raises(ValueError, match="runner.init_curricula: needs runner.init_checkpoint"):
        dataclasses.replace(init.runner, init_checkpoint="", init_curricula=True)

    # A crash during iteration 2's checkpoint: its files never made it (an atomic write leaves at most a
    # temporary file), its metrics line did. The resume starts from iteration 1 and the record stays one run.
    (run_dir / "checkpoints" / "model_000002.pt").unlink()
    (run_dir / "checkpoints" / "state_000002.pt").rename(run_dir / "checkpoints" / ".state_000002.pt.x.tmp")
    assert latest_checkpoint(run_dir) == 1
    # The first iterations ran vectorised (the default); the resume runs the per-environment Diagrams: how
    # a run executes may change on resume, and the change is on record in events.jsonl.
    assert main(["train", "--resume", str(run_dir), "--iterations", "4", "--no-vectorized", "--json"]) == 0
    resumed = json.loads(capsys.readouterr().out)
    events = [json.loads(line)["message"] for line in (run_dir / "events.jsonl").read_text().splitlines()]
    assert any("resumed with" in e and "vectorized=False" in e for e in events)
    assert resumed["iterations"] == 4 and latest_checkpoint(run_dir) == 4
    assert (run_dir / "config.yaml").read_text() == original  # the resolved config is the run's record
    metrics = _metrics(run_dir)
    assert [m["iteration"] for m in metrics] == [1, 2, 3, 4]
    assert all(np.isfinite(m["loss/value"]) and m["perf/samples_per_s"] > 0 for m in metrics)
    # Falls per simulated minute on each terrain kind the smoke config draws (flat and stairs).
    rates = {k: v for k, v in metrics[-1].items() if k.startswith("episode/falls_per_minute/")}
    assert rates and set(rates) <= {"episode/falls_per_minute/flat", "episode/falls_per_minute/stairs"}
    assert all(np.isfinite(v) and v >= 0 for v in rates.values())
    assert all(f"reward/{t}" in metrics[-1] for t in REWARD_TERMS)
    assert all(np.isfinite(m["reward/alive_return"]) for m in metrics)
    assert {"tracking/planar_speed_ratio/a1", "tracking/planar_speed_ratio/anymal_c"} <= set(metrics[-1])
    # ... and per terrain kind, the smoke config drawing two.
    assert {"tracking/planar_speed_ratio/flat", "tracking/planar_speed_ratio/stairs"} & set(metrics[-1])
    assert sorted(p.name for p in (run_dir / "checkpoints").glob("model_*.pt")) == [
        "model_000002.pt", "model_000003.pt", "model_000004.pt"]  # keep_checkpoints: 3
    assert any((run_dir / "tensorboard").iterdir())
    # A resumed run keeps its config: changing what the run is made of is refused, naming the option.
    assert main(["train", "--resume", str(run_dir), "--envs", "4"]) == 2
    assert "--envs" in capsys.readouterr().err


def test_keep_models_every_spares_the_model_files_an_average_needs(tmp_path):
    config = _tiny_config(iterations=5, checkpoint_every=1, keep_checkpoints=2, keep_models_every=2)
    with Runner(config, tmp_path / "run", log=lambda m: None) as runner:
        runner.train()
    checkpoints = tmp_path / "run" / "checkpoints"
    assert checkpoint_iterations(checkpoints, "state") == [4, 5]  # keep_checkpoints: 2
    assert checkpoint_iterations(checkpoints, "model") == [2, 4, 5]  # 2 spared, 1 and 3 pruned
    payload, newest = averaged_run_payload(checkpoints, [2, 4])
    assert newest == 4 and payload["extra"]["weight_average"]["iterations"] == [2, 4]
    # Prunes only, so a resume may change it, on record; a spared model file stays spared.
    assert main(["train", "--resume", str(tmp_path / "run"), "--iterations", "6", "--keep-models-every", "0",
                 "--json"]) == 0
    assert checkpoint_iterations(checkpoints, "model") == [2, 5, 6]
    assert "keep_models_every=0" in (tmp_path / "run" / "events.jsonl").read_text()
    with pytest.raises(ValueError, match=r"runner.keep_models_every: must be 0 or a multiple of "
                                         r"runner.checkpoint_every \(2\), got 3"):
        _tiny_config(checkpoint_every=2, keep_models_every=3)
    with pytest.raises(ValueError, match="runner.keep_models_every: must be an integer >= 0"):
        _tiny_config(keep_models_every=-1)


def test_a_killed_worker_is_replaced_and_training_goes_on(tmp_path):
    config = named_config("smoke")
    killed = []

    def kill_first_worker(pool):
        if not killed:
            killed.append(pool.pids[0])
            os.kill(pool.pids[0], signal.SIGKILL)

    with Runner(config, tmp_path / "run", log=lambda m: None) as runner:
        summary = runner.train(after_dispatch=kill_first_worker)
        assert summary["iterations"] == 2 and runner.pool.restarts == 1
        assert runner.pool.pids[0] != killed[0]
    events = [json.loads(line) for line in (tmp_path / "run" / "events.jsonl").read_text().splitlines()]
    assert len(events) == 1 and "worker 0 replaced" in events[0]["message"]


def test_ray_backend_runs_the_smoke_config(tmp_path):
    pytest.importorskip("ray")
    config = named_config("smoke")
    config = dataclasses.replace(config, runner=dataclasses.replace(config.runner, backend="ray"))
    with Runner(config, tmp_path / "run", log=lambda m: None) as runner:
        summary = runner.train()
    assert summary["iterations"] == 2 and latest_checkpoint(tmp_path / "run") == 2
    assert all(np.isfinite(m["loss/surrogate"]) for m in _metrics(tmp_path / "run"))


def test_a_worker_that_raises_is_replaced_until_the_restart_budget_runs_out():
    from training.pool import ProcessPool, WorkerFailed

    config = _tiny_config()
    events = []
    request = _request(config)
    bad = RolloutRequest(0, 5, request.weights, {"robots": {}, "terrains": {}})  # nothing to draw from
    with ProcessPool([WorkerSpec(config_to_dict(config), 0, 1, seed=0)], max_restarts=1, log=events.append) as pool:
        with pytest.raises(WorkerFailed, match="max_worker_restarts"):
            pool.collect([bad])
        assert pool.restarts == 2 and len(events) == 2 and pool.specs[0].generation == 2


@pytest.mark.parametrize("variant, actor_size, critic_size", [("ppal", 185, 221), ("moral_blind", 77, 113)])
def test_worker_rollouts_of_the_other_variants(variant, actor_size, critic_size):
    config = _tiny_config()
    config = dataclasses.replace(config, env=dataclasses.replace(config.env, variant=variant))
    result = RolloutWorker(WorkerSpec(config_to_dict(config), 0, 1, seed=0)).collect(_request(config, steps=8))
    assert result.actor.shape == (8, 1, actor_size) and result.critic.shape == (8, 1, critic_size)
    if variant == "ppal":
        # The actor saw the noisy scan: heights of a flat floor below a standing base are near the base height.
        from systems.policy import actor_observation_layout
        scan = result.actor[-1, 0, actor_observation_layout("ppal")["heightmap_noisy"]]
        assert 0.1 < float(np.median(scan)) < 0.5


def test_ray_backend_joins_an_existing_cluster(tmp_path):
    """`--ray-address` joins a running Ray cluster (here a head started on this machine for the test).

    'auto' finds the local head and its session token; Ray 2.60 enables token authentication, so an
    explicit host:port also needs the cluster's token (RAY_AUTH_TOKEN_PATH) on the joining side."""
    pytest.importorskip("ray")
    import shutil
    import socket
    import subprocess

    ray_cli = shutil.which("ray")
    if ray_cli is None:
        pytest.skip("the ray command line is not installed")
    with socket.socket() as s:  # a free port for the head's GCS
        s.bind(("", 0))
        port = s.getsockname()[1]
    env = {**os.environ, "RAY_USAGE_STATS_ENABLED": "0"}
    started = subprocess.run([ray_cli, "start", "--head", "--num-cpus", "2", "--port", str(port),
                              "--include-dashboard=false", "--disable-usage-stats"],
                             capture_output=True, text=True, env=env, timeout=120, check=False)
    if started.returncode != 0:
        pytest.skip(f"could not start a Ray head here: {started.stderr.strip()[-300:]}")
    try:
        config = named_config("smoke")
        runner_config = dataclasses.replace(config.runner, backend="ray", ray_address="auto",
                                            iterations=1)
        with Runner(dataclasses.replace(config, runner=runner_config), tmp_path / "run", log=lambda m: None) as r:
            assert r.train()["iterations"] == 1
            import ray
            assert ray.get_runtime_context().gcs_address.endswith(f":{port}")  # the cluster we started
    finally:
        subprocess.run([ray_cli, "stop", "--force"], capture_output=True, env=env, timeout=120, check=False)


def test_stored_observations_are_what_the_controller_saw():
    """The learner recomputes v* and o_m* from the stored o^H: they must equal what the Policy executed.

    Regression test: with Drake's sampled plant output ports the plant steps in an unrestricted
    update that runs before the controller's discrete update at the same instant, so the controller
    saw x(t + time_step) while o^H read between steps held x(t) (SimulationConfig.use_sampled_output_ports).
    """
    from systems.policy import actor_observation_layout

    config = _tiny_config()
    config = dataclasses.replace(config, env=dataclasses.replace(config.env, episode_length_s=5.0))
    request = _request(config, steps=60)
    result = RolloutWorker(WorkerSpec(config_to_dict(config), 0, 2, seed=1)).collect(request)
    networks = make_networks(config.env.variant, 0)
    with torch.no_grad():
        estimate = networks.estimate(torch.from_numpy(result.history).flatten(0, 1)).numpy()
    layout = actor_observation_layout(config.env.variant)
    actor = result.actor.reshape(-1, result.actor.shape[-1])
    assert np.abs(actor[:, layout["velocity_estimate"]] - estimate[:, :3]).max() < 1e-4
    assert np.abs(actor[:, layout["morphology_estimate"]] - estimate[:, 3:]).max() < 1e-4


def test_estimator_errors_compare_the_estimate_the_actor_read_with_the_true_velocity():
    from systems.policy import actor_observation_layout
    from training.metrics import estimator_errors

    actor, critic = torch.zeros(2, 4, 77), torch.zeros(2, 4, 221)
    slot = actor_observation_layout("moral_plus")["velocity_estimate"]
    critic[..., 0:3] = torch.tensor([0.5, -0.2, 0.0])
    actor[..., slot] = torch.tensor([0.5, -0.2, 0.0])
    actor[0, :, slot.start] = 0.9  # half the steps 0.4 m/s off in x
    errors = estimator_errors(actor, critic, "moral_plus")
    assert errors["estimator/velocity_rmse_x"] == pytest.approx(0.4 / 2**0.5)
    assert errors["estimator/velocity_rmse_y"] == errors["estimator/velocity_rmse_z"] == 0.0


def test_speed_ratios_measure_achieved_fraction_of_the_command():
    from systems.policy import actor_observation_layout
    from training.metrics import speed_ratios

    o = actor_observation_layout("moral_plus")["observation"].start
    actor, critic = torch.zeros(3, 2, 77), torch.zeros(3, 2, 221)
    actor[..., o + 42:o + 45] = torch.tensor([0.5, 0.0, 1.0])  # every step: 0.5 m/s forward, 1 rad/s
    critic[..., 0:3] = torch.tensor([0.25, 0.1, 0.0])  # half the speed (the sideways drift is not credit)
    actor[..., o + 5] = 0.8  # omega_z
    actor[0, 0, o + 42:o + 45] = torch.tensor([0.05, 0.0, 0.05])  # too small to judge: left out
    ratios = speed_ratios(actor, critic, "moral_plus")
    assert ratios["tracking/planar_speed_ratio"] == pytest.approx(0.5)
    assert ratios["tracking/yaw_rate_ratio"] == pytest.approx(0.8)
    assert speed_ratios(torch.zeros(1, 1, 77), torch.zeros(1, 1, 221), "moral_plus") == {}
    # Per group (the runner: per reference robot): env 1 of each step is a robot that stands still.
    critic[:, 1, 0:3] = 0.0
    groups = {"walker": torch.tensor([[True, False]] * 3), "stander": torch.tensor([[False, True]] * 3)}
    ratios = speed_ratios(actor, critic, "moral_plus", groups)
    assert ratios["tracking/planar_speed_ratio/walker"] == pytest.approx(0.5)
    assert ratios["tracking/planar_speed_ratio/stander"] == 0.0
    assert ratios["tracking/planar_speed_ratio"] == pytest.approx(0.5 * 2 / 5)  # 2 of the 5 judged steps walk


def test_terrain_groups_split_the_steps_by_terrain_kind():
    from training.metrics import terrain_groups

    snapshot = {"terrains": {"a1": {"flat": [(10, None), (11, None)], "stairs": [(20, None)]},
                             "anymal_c": {"flat": [(30, None)], "stairs": [(40, None), (41, None)]}}}
    ids = torch.tensor([[10, 20], [30, 41], [11, 40]])
    groups = terrain_groups(ids, snapshot)
    assert set(groups) == {"flat", "stairs"}
    assert groups["flat"].tolist() == [[True, False], [True, False], [True, False]]
    assert groups["stairs"].tolist() == [[False, True], [False, True], [False, True]]
    assert terrain_groups(ids, {"terrains": {"a1": {"flat": [(10, None)]}}}) == {}  # one kind: no split


def test_worker_applies_the_penalty_scale_of_the_request():
    config = _tiny_config()
    request = dataclasses.replace(_request(config, steps=6), penalty_scale=0.4)
    result = RolloutWorker(WorkerSpec(config_to_dict(config), 0, 1, seed=2)).collect(request)
    tracking = [REWARD_TERMS.index(t) for t in TRACKING_TERMS]
    others = [i for i in range(len(REWARD_TERMS)) if i not in tracking]
    expected = result.reward_terms[..., tracking].sum(-1) + 0.4 * result.reward_terms[..., others].sum(-1)
    terminated = result.dones & ~result.timeouts
    assert np.allclose(result.rewards, np.maximum(expected, 0) - 0.2 * terminated, atol=1e-6)
    assert named_config("smoke").penalty_curriculum.scale(10) == 1.0  # off unless a config turns it on


def test_episodes_say_what_ended_them_early():
    """A robot whose front and hind thighs overlap at spawn (hips 2 cm apart) ends every episode in a
    self-collision, and the worker's episode records say so; a clean robot's do not."""
    from systems.contacts import ContactSummary
    from training.env import TERMINATION_CAUSES, termination_cause

    assert termination_cause(ContactSummary(frozenset(), 1, 0)) == "non_foot_ground"
    assert termination_cause(ContactSummary(frozenset(), 1, 2)) == "self_collision"
    assert termination_cause(ContactSummary(frozenset(), 0, 0)) == ""
    assert set(TERMINATION_CAUSES) == {"self_collision", "non_foot_ground", "base_low", "base_tilt"}

    a1 = reference_robot("a1")
    overlapping = dataclasses.replace(a1, hip_position=[0.01, a1.hip_position[1], 0.0])
    config = _tiny_config()
    request = _request(config, steps=6)
    request.curriculum["robots"]["a1"] = [(0, overlapping)]
    result = RolloutWorker(WorkerSpec(config_to_dict(config), 0, 1, seed=2)).collect(request)
    assert result.episodes and all(e["terminated"] and e["termination_cause"] == "self_collision"
                                   for e in result.episodes)
    # The falls are counted on the terrain kind they happened on, with the env-seconds spent there.
    kinds = {e["terrain"] for e in result.episodes}
    assert result.stats["terrain_falls"] == {k: sum(e["terrain"] == k for e in result.episodes) for k in kinds}
    assert sum(result.stats["terrain_seconds"].values()) == pytest.approx(6 * 0.01)
    # Each of those terminations forfeits the rest of its 0.1 s episode for the curricula's scores.
    terminated = result.dones & ~result.timeouts
    lengths = [e["length"] for e in result.episodes]
    np.testing.assert_allclose(result.forfeit_s[terminated], [(10 - n) * 0.01 for n in lengths])
    assert np.all(result.forfeit_s[~terminated] == 0)
    clean = RolloutWorker(WorkerSpec(config_to_dict(config), 0, 1, seed=2)).collect(_request(config, steps=25))
    assert clean.episodes and all(e["termination_cause"] == "" for e in clean.episodes)
    assert np.all(clean.forfeit_s == 0)


@pytest.mark.parametrize("vectorized", [True, False])
def test_posture_termination_ends_episodes_where_the_evaluations_fall(vectorized):
    """env.terminate_on_posture adds the monitor's fall rule to training: a limp A1 (gains 2 %)
    sinks, and its episodes end as "base_low" before its thighs reach the ground, in both
    environment implementations; without the option the same collapse ends at the non-foot contact,
    a few steps later (the paper's rule)."""
    from diagrams.monitor import check_posture
    from training.env import posture_causes
    from training.vector_worker import worker_class

    assert list(posture_causes([0.10, 0.20, 0.20], [1.0, np.cos(np.radians(31)), 1.0], 0.3)) == \
        ["base_low", "base_tilt", ""]
    # The same lines as the monitor's: half the nominal height, 30 degrees.
    state = np.zeros(37)
    state[0], state[6] = 1.0, 0.149
    assert check_posture(state, 0.0, 0.3) and posture_causes(0.149, 1.0, 0.3)[()] == "base_low"
    assert posture_causes(0.16, 1.0, 0.3)[()] == "" and posture_causes(0.16, 1.0, 0.3, min_height=0.55)[()] == "base_low"
    a1 = reference_robot("a1")
    limp = dataclasses.replace(a1, kp=np.asarray(a1.kp) * 0.02)
    lengths = {}
    for flag in (False, True):
        config = _tiny_config()
        config = dataclasses.replace(config, env=dataclasses.replace(
            config.env, episode_length_s=2.0, terminate_on_posture=flag, vectorized=vectorized))
        request = _request(config, steps=40)
        request.curriculum["robots"]["a1"] = [(0, limp)]
        spec = WorkerSpec(config_to_dict(config), 0, 1, seed=2)
        episodes = worker_class(spec)(spec).collect(request).episodes
        assert episodes and all(e["terminated"] for e in episodes)
        causes = {e["termination_cause"] for e in episodes}
        assert causes == ({"base_low"} if flag else {"non_foot_ground"}), causes
        lengths[flag] = episodes[0]["length"]
    assert lengths[True] < lengths[False]
    with pytest.raises(ValueError, match="env.terminate_on_posture"):
        dataclasses.replace(_tiny_config().env, terminate_on_posture="yes")
    with pytest.raises(ValueError, match=r"env.posture_min_height: must be in \(0, 1\)"):
        dataclasses.replace(_tiny_config().env, posture_min_height=1.2)


def test_alive_return_and_the_falling_pays_event(tmp_path):
    from training.metrics import alive_return

    assert alive_return(0.003, 0.99) == pytest.approx(0.3)
    assert alive_return(-0.004, 0.997) == pytest.approx(-4 / 3)
    config = _tiny_config()
    messages = []
    with Runner(config, tmp_path / "run", log=messages.append) as runner:
        runner._warn_if_falling_pays({"reward/alive_return": -0.1})  # above the -0.2 penalty
        runner._warn_if_falling_pays({"reward/alive_return": -1.5})
        runner._warn_if_falling_pays({"reward/alive_return": -1.4})  # still below: warned once
        runner._warn_if_falling_pays({"reward/alive_return": 0.5})
        runner._warn_if_falling_pays({"reward/alive_return": -0.3})  # below again: warned again
    events = [json.loads(line)["message"] for line in (tmp_path / "run" / "events.jsonl").read_text().splitlines()]
    assert len(events) == 2 and all("falling pays" in e for e in events)
    assert "-1.500" in events[0] and "-0.2" in events[0]


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_background_run_stops_after_its_iteration_with_a_checkpoint(tmp_path, signum):
    """`nohup ppal train ... &` starts with SIGINT ignored (as a shell starts a background job); SIGINT and
    SIGTERM must still stop it after the iteration under way, checkpoint that iteration, and leave no
    worker behind."""
    import subprocess
    import sys
    import time

    smoke = named_config("smoke")
    config = dataclasses.replace(smoke, runner=dataclasses.replace(smoke.runner, iterations=200,
                                                                   checkpoint_every=1000))
    (tmp_path / "c.yaml").write_text(dump_config(config))
    run_dir = tmp_path / "run"
    process = subprocess.Popen(
        [sys.executable, "-c", ("import signal, sys; signal.signal(signal.SIGINT, signal.SIG_IGN); "
                                "from diagrams.cli import main; sys.exit(main(sys.argv[1:]))"),  # as after `&`
         "train", "--config", str(tmp_path / "c.yaml"), "--run-dir", str(run_dir), "--json"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 300
        while not ((run_dir / "metrics.jsonl").exists() and _metrics(run_dir)):
            assert process.poll() is None and time.monotonic() < deadline, process.stderr.read()
            time.sleep(0.2)
        process.send_signal(signum)
        out, err = process.communicate(timeout=300)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode == 0, err
    result = json.loads(out)
    stopped_at = result["iterations"]
    assert result["interrupted"] is True and 1 <= stopped_at < 200
    assert f"{signal.Signals(signum).name}: stopping after the iteration under way" in err
    # The iteration under way was finished, recorded and checkpointed (checkpoint_every would not have).
    assert [m["iteration"] for m in _metrics(run_dir)] == list(range(1, stopped_at + 1))
    assert latest_checkpoint(run_dir) == stopped_at
    assert result["checkpoint"].endswith(f"model_{stopped_at:06d}.pt")
    # No worker outlived the trainer: its process group empties (the forkserver follows within seconds).
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        try:
            os.killpg(process.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.2)
    else:
        left = subprocess.run(["ps", "-o", "pid,args", "-g", str(process.pid)], capture_output=True, text=True,
                              check=False)
        pytest.fail(f"processes left behind:\n{left.stdout}")


# --- the policy-mean probe ----------------------------------------------------------------------------
def test_policy_mean_probes_land_in_the_metrics_every_n_iterations(tmp_path):
    config = _tiny_config(mean_probe_every=2, mean_probe_envs=2, mean_probe_seconds=0.2, iterations=4)
    threads = torch.get_num_threads()
    with Runner(config, tmp_path / "run", log=lambda m: None) as runner:
        runner.train()
    assert torch.get_num_threads() == threads  # the probe's worker does not change the trainer's torch
    metrics = _metrics(tmp_path / "run")
    probed = [m["iteration"] for m in metrics if "policy_mean/falls_per_env" in m]
    assert probed == [2, 4]
    for m in metrics:
        if m["iteration"] in probed:
            assert all(np.isfinite(m[f"policy_mean/velocity_rmse_{a}"]) for a in "xyz")
            assert 0 <= m["policy_mean/falls_per_env"] and m["policy_mean/seconds"] > 0
    # Observes only, so a resume may switch it (and the switch is on record).
    assert main(["train", "--resume", str(tmp_path / "run"), "--iterations", "5", "--mean-probe-every", "5",
                 "--json"]) == 0
    assert "policy_mean/falls_per_env" in _metrics(tmp_path / "run")[-1]
    events = (tmp_path / "run" / "events.jsonl").read_text()
    assert "mean_probe_every=5" in events
    with pytest.raises(ValueError, match="runner.mean_probe_seconds"):
        _tiny_config(mean_probe_seconds=0.0)


def test_the_probe_rolls_out_the_mean_whatever_the_action_std():
    """What a probe measures is the noise-free policy: the same networks at two action stds give the
    same numbers; the shipped MorAL+ walks in it and freshly initialised networks do not."""
    from systems.checkpoint import load_checkpoint
    from training.mean_probe import probe_policy_mean
    from training.worker import curriculum_snapshot, make_curricula

    base = named_config("moral_plus")
    config = dataclasses.replace(base, env=dataclasses.replace(base.env, terrain_kinds=["flat"]),
                                 runner=dataclasses.replace(base.runner, mean_probe_envs=8, mean_probe_seconds=2.0))
    snapshot = curriculum_snapshot(*make_curricula(config, 0), ["flat"])
    shipped, _, _ = load_checkpoint("checkpoints/moral_plus/policy.pt")
    results = []
    for std in (0.2, 1.0):
        with torch.no_grad():
            shipped.actor.std.fill_(std)
        results.append(probe_policy_mean(config, shipped, snapshot, 0))
    assert results[0].pop("policy_mean/seconds") > 0 and results[1].pop("policy_mean/seconds") > 0
    assert results[0] == results[1]
    fresh = probe_policy_mean(config, make_networks("moral_plus", 0), snapshot, 0)
    assert results[0]["policy_mean/planar_speed_ratio"] > 0.4
    assert fresh["policy_mean/planar_speed_ratio"] < 0.2


def test_terrain_weights_set_the_lottery_and_bad_weights_are_named(tmp_path):
    from models.terrain.factory import CONFIG_TYPES, TERRAIN_KINDS
    from training.worker import draw_world, terrain_lottery

    env = _tiny_config().env
    kinds, p = terrain_lottery(TERRAIN_KINDS)  # empty weights: the paper's lottery
    assert kinds == list(TERRAIN_KINDS) and p == pytest.approx([0.1, 0.3, 0.3, 0.3])
    weights = {"flat": 2.0, "slope": 1.0, "stairs": 1.0, "hilly": 0.0}
    env = dataclasses.replace(env, terrain_kinds=list(TERRAIN_KINDS), terrain_weights=weights)
    kinds, p = terrain_lottery(env.terrain_kinds, env.terrain_weights)
    assert p == pytest.approx([0.5, 0.25, 0.25, 0.0])
    # The worlds a worker draws follow it (one configuration per kind; the robot entry is not built).
    curriculum = {"robots": {"a1": [(0, None)]},
                  "terrains": {"a1": {k: [(10 + i, CONFIG_TYPES[k]())] for i, k in enumerate(TERRAIN_KINDS)}}}
    rng = np.random.default_rng(0)
    drawn = [draw_world(rng, curriculum, kinds, p).terrain_kind for _ in range(2000)]
    freq = {k: drawn.count(k) / len(drawn) for k in TERRAIN_KINDS}
    # Binomial std at p = 0.5, n = 2000 is 0.011: 0.05 is a loose bound.
    assert freq == pytest.approx({"flat": 0.5, "slope": 0.25, "stairs": 0.25, "hilly": 0.0}, abs=0.05)
    # Through YAML and a saved run config.
    config = dataclasses.replace(_tiny_config(), env=env)
    assert config_from_dict(config_to_dict(config)).env.terrain_weights == weights
    for bad, message in [({"flat": 1.0}, "one weight per kind of env.terrain_kinds"),
                         ({**weights, "hilly": -1.0}, "must be finite and >= 0"),
                         ({**weights, "flat": float("nan")}, "must be finite and >= 0"),
                         (dict.fromkeys(TERRAIN_KINDS, 0.0), "at least one weight must be > 0")]:
        with pytest.raises(ValueError, match=f"env.terrain_weights: .*{message}"):
            dataclasses.replace(env, terrain_weights=bad)
