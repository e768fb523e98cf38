"""Samples per second of training: one rollout worker, the whole loop with 1 and 2 workers, the PPO update.

All in one run, next to the bare MultibodyPlant (standing, ConstantVectorSource
targets) on the same morphology and terrain:

- ``bare_plant_steps_per_s``: the baseline;
- ``worker_collection``: one worker in this process, K environments, T steps,
  samples/s and the ratio to the bare plant, for both kinds: ``slots``, the
  RolloutWorker (one TrainingLoop Diagram per environment: the stochastic
  Policy LeafSystem, rewards, observations), and ``vectorized``, the
  VectorRolloutWorker (the same computation batched over the K robots, a few
  to a plant; training/vector_env.py), with the speed-up of the second;
- ``loop``: the Runner (process pool, collection + PPO update, vectorized
  workers as configured by default) with 1 and 2 workers, samples/s after a warm-up iteration, collection and update time per
  iteration, and the 2-vs-1 worker speed-up;
- ``ppo_update_s``: the PPO update alone at the paper's batch (450 x 120 by
  default) with random data.

A sample is one control step (0.01 s) of one environment.
"""

import dataclasses
import shutil
import tempfile
import time

import numpy as np
import torch

from benchmarks.common import machine, parser, report
from benchmarks.sim_rate import bare_plant, timed_control_rate
from diagrams.simulation import SimulationConfig, make_simulation_diagram
from models.reference_robots import reference_robot
from models.terrain.factory import FlatConfig
from systems.networks import NetworkConfig, make_networks
from training.config import config_to_dict, named_config
from training.controller_policy import ControllerPolicy
from training.ppo import PPO
from training.runner import Runner
from training.vector_worker import worker_class
from training.worker import RolloutRequest, WorkerSpec


def _config(args, workers: int, envs: int, vectorized: bool = True):
    c = named_config("smoke")
    env = dataclasses.replace(c.env, variant=args.variant, robots=[args.robot], terrain_kinds=["flat"],
                              episode_length_s=20.0, rebuild_period_s=1e9, vectorized=vectorized,
                              robots_per_plant=args.robots_per_plant)
    runner = dataclasses.replace(c.runner, num_envs=envs, steps_per_env=args.steps, workers=workers,
                                 checkpoint_every=10**6, tensorboard=False, action_std=args.action_std)
    return dataclasses.replace(c, env=env, runner=runner)


def worker_collection(args, vectorized: bool) -> float:
    config = _config(args, 1, args.envs_per_worker, vectorized)
    spec = WorkerSpec(config_to_dict(config), 0, args.envs_per_worker, seed=0)
    worker = worker_class(spec)(spec)
    networks = make_networks(args.variant, 0, NetworkConfig(action_std=args.action_std))
    weights = {k: v.numpy() for k, v in networks.state_dict().items()}
    curriculum = {"robots": {args.robot: [(0, reference_robot(args.robot))]},
                  "terrains": {args.robot: {"flat": [(1, FlatConfig())]}}}
    worker.collect(RolloutRequest(0, 10, weights, curriculum))  # builds and warms up
    start = time.perf_counter()
    result = worker.collect(RolloutRequest(1, args.steps, weights, curriculum))
    return result.stats["steps"] / (time.perf_counter() - start)


def loop_rate(args, workers: int) -> dict:
    envs = args.envs_per_worker * workers
    run_dir = tempfile.mkdtemp(prefix="ppal_bench_")
    try:
        with Runner(_config(args, workers, envs), run_dir, log=lambda m: None) as runner:
            runner.iterate()  # warm-up: worker start, builds
            stats = [runner.iterate() for _ in range(args.iterations)]
    finally:
        shutil.rmtree(run_dir, ignore_errors=True)
    seconds = sum(s["time/iteration_s"] for s in stats)
    return {"workers": workers, "envs": envs, "samples_per_s": envs * args.steps * len(stats) / seconds,
            "collection_s_per_iteration": float(np.mean([s["time/collection_s"] for s in stats])),
            "update_s_per_iteration": float(np.mean([s["time/update_s"] for s in stats]))}


def ppo_update_seconds(args) -> float:
    torch.manual_seed(0)
    networks = make_networks(args.variant, 0)
    ppo = PPO(ControllerPolicy(networks), named_config("ppal").ppo)
    sizes = {"actor": networks.actor.mlp.input_size, "critic": networks.critic.mlp.input_size, "history": 270}
    T, N = args.update_steps, args.update_envs
    ppo.init_storage(T, N, sizes, 12)
    obs = {k: torch.randn(T, N, s) for k, s in sizes.items()}
    ppo.add_rollout(obs, torch.randn(T, N, 12), torch.randn(T, N), (torch.rand(T, N) < 0.01).float())
    ppo.compute_returns({k: v[-1] for k, v in obs.items()})
    start = time.perf_counter()
    ppo.update()
    return time.perf_counter() - start


def main(argv=None) -> None:
    p = parser(__doc__.splitlines()[0])
    p.add_argument("--robot", default="a1")
    p.add_argument("--variant", default="moral_plus")
    p.add_argument("--envs-per-worker", type=int, default=8, help="environments per worker")
    p.add_argument("--robots-per-plant", type=int, default=2, help="robots sharing a plant (vectorized)")
    p.add_argument("--steps", type=int, default=120, help="control steps per environment per iteration")
    p.add_argument("--iterations", type=int, default=2, help="timed iterations of the whole loop")
    p.add_argument("--max-workers", type=int, default=2, help="largest worker count of the loop benchmark")
    p.add_argument("--action-std", type=float, default=0.1,
                   help="action noise: small, so the robot stays up like under a trained policy")
    p.add_argument("--update-envs", type=int, default=450)
    p.add_argument("--update-steps", type=int, default=120)
    args = p.parse_args(argv)

    m = reference_robot(args.robot)
    config = SimulationConfig()
    sim = make_simulation_diagram(m, config)
    diagram, plant, instance = bare_plant(m, config)
    q0 = sim.spawn_positions()
    bare = timed_control_rate(
        diagram, lambda c: plant.SetPositions(plant.GetMyMutableContextFromRoot(c), instance, q0), 4.0, args.repeats)
    slots, vectorized = worker_collection(args, False), worker_collection(args, True)
    loops = [loop_rate(args, w) for w in sorted({1, args.max_workers})]
    result = {
        "benchmark": "training", "robot": args.robot, "variant": args.variant, "terrain": "flat",
        "bare_plant_steps_per_s": bare,
        "worker_collection": {
            "slots": {"samples_per_s": slots, "ratio_to_bare_plant": slots / bare},
            "vectorized": {"samples_per_s": vectorized, "ratio_to_bare_plant": vectorized / bare,
                           "robots_per_plant": args.robots_per_plant},
            "vectorized_speedup": vectorized / slots, "envs": args.envs_per_worker, "steps": args.steps},
        "loop": loops,
        "ppo_update_s": ppo_update_seconds(args), "ppo_update_batch": args.update_envs * args.update_steps,
        "machine": machine(),
    }
    if len(loops) > 1:
        result["speedup_2_vs_1"] = loops[-1]["samples_per_s"] / loops[0]["samples_per_s"]
    report(result, args.json)


if __name__ == "__main__":
    main()
