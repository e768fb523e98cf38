"""The policy mean in the training distribution: what evaluation and deployment will execute.

PPO's rollouts act with the exploration noise, so every ``tracking/`` metric of a run is measured
under it, and the noise can do the walking: i.i.d. joint noise of 0.24 rad shuffles the feet of a
policy whose mean stands still (MorAL_blind stage 2: 0.47 of the commanded planar speed at its
training std 0.4, 0.03 with the mean alone; docs/training.md, "What we learned"). rsl_rl and
legged_gym leave this to a ``play`` script after training; a probe every ``runner.mean_probe_every``
iterations puts it in the run's record as ``policy_mean/*`` rows of metrics.jsonl.

A probe rolls the current networks out with the action std set to zero on a fresh worker of
``runner.mean_probe_envs`` environments, drawn from the run's curricula as they stand, for
``runner.mean_probe_seconds``. Its seed is the run's and the same for every probe, so successive
probes differ by the networks and the curricula only. It runs in the trainer's process while the
pool's workers wait, so it costs wall time (about 1 s per 1 000 simulated steps on the 2-core
machine) and changes nothing of the training: its rollouts are not trained on, its random streams
are its own, and torch's thread count is restored after it.
"""

from __future__ import annotations

import logging
import time

import numpy as np
import torch

from training.best_checkpoint import probe_score
from training.config import TrainConfig, config_to_dict
from training.metrics import estimator_errors, robot_groups, speed_ratios
from training.worker import RolloutRequest, WorkerSpec

PROBE_SEED_OFFSET = 7_919
"""Added to runner.seed for the probe's worker: its streams differ from every training worker's."""


def probe_policy_mean(config: TrainConfig, networks, snapshot: dict, iteration: int,
                      penalty_scale: float = 1.0) -> dict:
    """``policy_mean/*`` metrics of `networks`' action mean over the environments `snapshot` draws:
    the planar-speed and yaw-rate ratios (overall and per reference robot, as ``tracking/``), the
    estimator RMSE, falls per environment, the score that ``runner.keep_best`` ranks probes by
    (training/best_checkpoint.py) and the probe's wall time."""
    from training.vector_worker import worker_class

    r = config.runner
    steps = max(1, round(r.mean_probe_seconds / config.env.simulation.control_period))
    weights = {k: v.detach().cpu().numpy() for k, v in networks.state_dict().items()}
    # A new array replaces the std entry (the others share the networks' memory, which nothing writes).
    weights["actor_critic.actor.std"] = np.zeros_like(weights["actor_critic.actor.std"])
    spec = WorkerSpec(config_to_dict(config), index=0, num_envs=r.mean_probe_envs, seed=r.seed + PROBE_SEED_OFFSET)
    threads, drake_filters = torch.get_num_threads(), list(logging.getLogger("drake").filters)
    start = time.perf_counter()
    try:
        result = worker_class(spec)(spec).collect(RolloutRequest(iteration, steps, weights, snapshot, penalty_scale))
    finally:  # a worker sets one torch thread and a log filter for its process; this is the trainer's
        torch.set_num_threads(threads)
        logging.getLogger("drake").filters[:] = drake_filters
    actor, critic = torch.from_numpy(result.actor).double(), torch.from_numpy(result.critic).double()
    variant = config.env.variant
    measured = speed_ratios(actor, critic, variant, robot_groups(torch.from_numpy(result.robot_ids), snapshot))
    measured.update(estimator_errors(actor, critic, variant))
    out = {"policy_mean/" + key.split("/", 1)[1]: value for key, value in measured.items()}
    out["policy_mean/falls_per_env"] = sum(e["terminated"] for e in result.episodes) / r.mean_probe_envs
    score = probe_score(out)
    if score is not None:
        out["policy_mean/score"] = score
    out["policy_mean/seconds"] = time.perf_counter() - start
    return out
