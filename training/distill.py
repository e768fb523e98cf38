"""Policy distillation (DAgger, Ross et al. 2011): a student controller learns to act like a teacher.

Why: the MorAL+ stages 1-10 trained the estimator together with the policy, and the actor
learned to walk on what that estimator made of v* (mostly a copy of the command,
docs/training.md). Retraining the estimator to estimate the velocity took the actor's
input away and it stood still (stage 11). Distillation keeps the gait: the student's
estimator is fitted to the true v and o_m by regression, and the student's actor, reading
the student's estimates, is fitted to the teacher's mean action on the states the student
itself visits, so its mistakes are corrected where it makes them.

Each round:

1. roll out (the teacher in round 1, the student after) with the action noise of the
   teacher's checkpoint, in the vectorised environment of the training config (the
   robots of a fresh robot curriculum, its terrains and commands);
2. label every visited state with the teacher's mean action, the teacher reading *its*
   estimates of that state's o^H;
3. fit the student's estimator to (o^H -> v, o_m) and then its actor to the labels, over
   all rounds so far (DAgger aggregates), ``epochs`` passes each.

The student starts as a copy of the teacher (its critic too, so PPO can go on from it),
and the normalisers stay the teacher's. Written like a training run, so ``ppal export``'s
lineage follows it: ``config.yaml`` (the environment the rollouts used, named ``<config>_distill``,
with ``runner.init_checkpoint`` naming the teacher), ``distill.yaml`` (these settings),
``metrics.jsonl`` (one row per round) and ``checkpoints/model_<round>.pt``.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

import torch
import yaml

from systems.checkpoint import load_checkpoint, save_checkpoint
from training.checkpoint_files import checkpoint_file
from training.config import TrainConfig, config_to_dict, save_config
from training.controller_policy import (
    CRITIC_DESCRIPTOR,
    CRITIC_VELOCITY,
    stop_estimator_reading_command,
    with_estimates,
)
from training.metrics import estimator_errors, speed_ratios


@dataclass(kw_only=True)
class DistillConfig:
    """DAgger settings; the environment is the training config's."""

    rounds: int = 4
    """Rounds of rollout + fit; round 1 rolls out the teacher, later rounds the student, >= 1."""
    num_envs: int = 64
    """Environments rolled out per round, >= 1."""
    steps_per_env: int = 250
    """Control steps per environment and round (250 = 5 s at 50 Hz), >= 1."""
    epochs: int = 8
    """Passes over the aggregated data per round, for the estimator and then the actor, >= 1."""
    mini_batch_size: int = 2048
    """Samples per gradient step, >= 1."""
    learning_rate: float = 1e-3
    """Adam learning rate of both fits, in (0, 1)."""
    seed: int = 0
    """Seed of the rollouts, the robot curriculum and the mini-batch order, >= 0."""

    def __post_init__(self):
        for name in ("rounds", "num_envs", "steps_per_env", "epochs", "mini_batch_size"):
            v = getattr(self, name)
            if not (isinstance(v, int) and v >= 1):
                raise ValueError(f"distill.{name}: must be an integer >= 1, got {v!r}")
        if not (isinstance(self.learning_rate, (int, float)) and 0 < self.learning_rate < 1):
            raise ValueError(f"distill.learning_rate: must be in (0, 1), got {self.learning_rate!r}")
        if not (isinstance(self.seed, int) and self.seed >= 0):
            raise ValueError(f"distill.seed: must be an integer >= 0, got {self.seed!r}")


def _fit(module, inputs, targets, config: DistillConfig, generator: torch.Generator) -> float:
    """`epochs` passes of MSE regression of module(inputs) on targets; the last pass's mean loss."""
    optimizer = torch.optim.Adam(module.parameters(), lr=config.learning_rate)
    n = len(inputs)
    for _ in range(config.epochs):
        order, loss_sum, batches = torch.randperm(n, generator=generator), 0.0, 0
        for start in range(0, n, config.mini_batch_size):
            rows = order[start:start + config.mini_batch_size]
            loss = torch.nn.functional.mse_loss(module(inputs[rows]), targets[rows])
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
            loss_sum, batches = loss_sum + loss.item(), batches + 1
    return loss_sum / batches


def _snapshot(config: TrainConfig, seed: int) -> dict:
    """What the rollouts draw from: the configurations of a fresh run's robot and terrain curricula."""
    from training.worker import curriculum_snapshot, make_curricula

    return curriculum_snapshot(*make_curricula(config, seed), config.env.terrain_kinds)


def distill(teacher_checkpoint, train_config: TrainConfig, run_dir, config: DistillConfig | None = None,
            log=print) -> dict:
    """Run DAgger from `teacher_checkpoint` in `train_config`'s environment; see the module docstring.

    Returns the last round's metrics row. Checkpoints are the student after each round."""
    from training.vector_worker import VectorRolloutWorker
    from training.worker import RolloutRequest, WorkerSpec

    config = DistillConfig() if config is None else config
    run_dir = Path(run_dir)
    if (run_dir / "metrics.jsonl").exists():
        raise ValueError(f"run_dir: {run_dir} already holds a run (metrics.jsonl); choose a new directory")
    if not train_config.env.vectorized:
        raise ValueError("env.vectorized: distillation rolls out the vectorised environment; set it true")
    teacher, _, _ = load_checkpoint(teacher_checkpoint)
    variant = teacher.variant_name
    if train_config.env.variant != variant:
        raise ValueError(f"env.variant: the teacher is a {variant!r} controller, the config says "
                         f"{train_config.env.variant!r}")
    teacher.eval()
    student = copy.deepcopy(teacher)
    if not train_config.ppo.estimator_reads_command:  # the student's estimator learns without the command
        stop_estimator_reading_command(student)
    (run_dir / "checkpoints").mkdir(parents=True, exist_ok=True)
    env_config = dataclasses.replace(train_config, name=f"{train_config.name}_distill", runner=dataclasses.replace(
        train_config.runner, num_envs=config.num_envs, steps_per_env=config.steps_per_env, workers=1,
        init_checkpoint=str(teacher_checkpoint), iterations=config.rounds))  # one process rolls out
    save_config(env_config, run_dir / "config.yaml")
    (run_dir / "distill.yaml").write_text(yaml.safe_dump(dataclasses.asdict(config), sort_keys=False))
    worker = VectorRolloutWorker(WorkerSpec(config_to_dict(env_config), 0, config.num_envs, seed=config.seed))
    snapshot = _snapshot(env_config, config.seed)
    generator = torch.Generator().manual_seed(config.seed)
    data = {"history": [], "actor": [], "critic": [], "label": []}
    row: dict = {}
    for round_ in range(1, config.rounds + 1):
        start = time.perf_counter()
        behaviour = teacher if round_ == 1 else student
        weights = {k: v.detach().numpy() for k, v in behaviour.state_dict().items()}
        result = worker.collect(RolloutRequest(iteration=round_, steps=config.steps_per_env, weights=weights,
                                               curriculum=snapshot, penalty_scale=1.0))
        actor = torch.from_numpy(result.actor).flatten(0, 1).float()
        critic = torch.from_numpy(result.critic).flatten(0, 1).float()
        history = torch.from_numpy(result.history).flatten(0, 1).float()
        with torch.no_grad():
            label = teacher.actor_mean(with_estimates(actor, teacher.estimate(history), variant))
            # How far the student is from the teacher where the student walks, before it learns from it.
            student_actor = with_estimates(actor, student.estimate(history), variant)
            action_rmse = float((student.actor_mean(student_actor) - label).pow(2).mean().sqrt())
        row = {"iteration": round_, "distill/behaviour": "teacher" if round_ == 1 else "student",
               "distill/action_rmse": action_rmse,
               "episode/fell": int(sum(e["terminated"] for e in result.episodes))}
        row.update(speed_ratios(actor.double(), critic.double(), variant))
        row.update(estimator_errors(actor, critic, variant))
        for key, value in (("history", history), ("actor", actor), ("critic", critic), ("label", label)):
            data[key].append(value)
        H, A, C, Y = (torch.cat(data[k]) for k in ("history", "actor", "critic", "label"))
        targets = torch.cat([C[:, CRITIC_VELOCITY], C[:, CRITIC_DESCRIPTOR]], dim=1)
        row["distill/estimator_loss"] = _fit(student.estimator, student.estimator_normalizer(H), targets, config,
                                             generator)
        with torch.no_grad():  # the estimates the student's actor will read, from its new estimator
            inputs = student.actor_normalizer(with_estimates(A, student.estimate(H), variant))
        row["distill/action_loss"] = _fit(student.actor.mlp, inputs, Y, config, generator)
        row["distill/samples"] = len(H)
        row["time/iteration_s"] = time.perf_counter() - start
        save_checkpoint(checkpoint_file(run_dir / "checkpoints", round_), student, config_to_dict(env_config),
                        {"iteration": round_, "distilled_from": str(teacher_checkpoint)})
        with open(run_dir / "metrics.jsonl", "a") as f:
            f.write(json.dumps(row) + "\n")
        log(f"distill round {round_}/{config.rounds}: rolled out the {row['distill/behaviour']}, planar speed ratio "
            f"{row.get('tracking/planar_speed_ratio', math.nan):.2f}, student-teacher action RMSE {action_rmse:.3f}, "
            f"v* RMSE x {row['estimator/velocity_rmse_x']:.3f}; {row['time/iteration_s']:.0f} s")
    return row
