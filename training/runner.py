"""The training loop: rollouts from the worker pool, PPO, curricula, logging and checkpoints.

One iteration:

1. send every worker the current weights and a snapshot of the curricula;
2. join their (T, K) rollouts into one (T, N) batch;
3. update the observation normalisers with the batch, then let PPO recompute the
   behaviour log-probabilities and values from the stored observations (so the
   ratio starts at exactly 1 and the KL that drives the learning rate is that of
   the update alone), bootstrap time-outs, compute GAE and update;
4. feed the tracking indicators to the curricula; every ``update_period_s``
   simulated seconds per environment (the paper's N_traj) update the robot
   particle filter and the terrain curricula;
5. log (metrics.jsonl, TensorBoard, progress bar) and, every
   ``checkpoint_every`` iterations, checkpoint.

Run directory::

    RUN_DIR/config.yaml                     the resolved config (written once, at the start)
    RUN_DIR/metrics.jsonl                   one JSON object per iteration
    RUN_DIR/events.jsonl                    worker replacements and other events
    RUN_DIR/tensorboard/                    TensorBoard scalars
    RUN_DIR/checkpoints/model_000050.pt     networks + normalisers + config (systems/checkpoint.py)
    RUN_DIR/checkpoints/state_000050.pt     optimiser, curricula, RNG states, iteration

Both checkpoint files are written atomically (model first, state second; resume
uses the newest iteration whose two files both exist), the newest
``keep_checkpoints`` pairs are kept, with ``keep_best`` the pair of the best policy-mean probe too
(RUN_DIR/checkpoints/best.json; training/best_checkpoint.py), and with ``keep_models_every`` the model
files of every so many iterations (the members of ``ppal export --average``).
"""

import json
import math
import time
from pathlib import Path

import numpy as np
import torch

from diagrams.commands.output import to_plain
from systems.checkpoint import atomic_torch_save, load_checkpoint, save_checkpoint
from systems.networks import NetworkConfig, make_networks
from systems.reward_terms import REWARD_TERMS
from systems.variants import HISTORY_OBS_SIZE
from training.best_checkpoint import BestProbe
from training.checkpoint_files import (
    checkpoint_file,
    checkpoint_iterations,
    latest_checkpoint,
    state_beside,
    truncate_metrics,
)
from training.config import TrainConfig, config_to_dict, save_config
from training.controller_policy import ControllerPolicy, stop_estimator_reading_command
from training.curriculum import TrackingScores, skip_slow_commands
from training.env import TERMINATION_CAUSES
from training.mean_probe import probe_policy_mean
from training.metrics import alive_return, estimator_errors, network_stats, robot_groups, speed_ratios, terrain_groups
from training.pool import make_pool
from training.ppo import PPO
from training.warm_start import initialise_from_checkpoint
from training.worker import RolloutRequest, WorkerSpec, curriculum_snapshot, make_curricula


def _split(total: int, parts: int) -> list[int]:
    return [total // parts + (1 if i < total % parts else 0) for i in range(parts)]


class Runner:
    def __init__(self, config: TrainConfig, run_dir, resume: bool = False, log=print):
        self.run_dir = Path(run_dir)
        self.log = log
        self._falling_pays = False  # warned (events.jsonl) when staying alive became worth less than a fall
        self.checkpoint_dir = self.run_dir / "checkpoints"
        self.checkpoint_dir.mkdir(parents=True, exist_ok=True)
        self.best = BestProbe(self.checkpoint_dir)
        self.config = config
        r = config.runner
        self.networks = make_networks(config.env.variant, r.seed,
                                      NetworkConfig(action_std=r.action_std, learn_action_std=r.learn_action_std))
        self.networks.train()
        self.policy = ControllerPolicy(self.networks, config.ppo.estimator_training)
        self.ppo = PPO(self.policy, config.ppo, seed=r.seed)
        self.num_envs, self.steps = r.num_envs, r.steps_per_env
        self.dt = config.env.simulation.control_period
        self.iteration = 0
        self.stop_requested = False  # set by request_stop(), e.g. from a signal handler
        self.rng = np.random.default_rng([r.seed, 1])
        self.robot_curriculum, self.terrain_curriculum = make_curricula(config, r.seed)
        self.robot_scores, self.terrain_scores = TrackingScores(), TrackingScores()
        self.seconds_since_curriculum_update = 0.0
        self.curriculum_updates = 0
        if resume:
            self._restore()
        else:
            if r.init_checkpoint:
                initialise_from_checkpoint(self.networks, r.init_checkpoint, r, self.log)
            if r.init_curricula:
                self._continue_curricula(Path(r.init_checkpoint))
            save_config(config, self.run_dir / "config.yaml")
        if not config.ppo.estimator_reads_command:  # after any load, before the first rollout
            stop_estimator_reading_command(self.networks)
        sizes = {"actor": self.networks.actor.mlp.input_size, "critic": self.networks.critic.mlp.input_size,
                 "history": HISTORY_OBS_SIZE}
        self.ppo.init_storage(self.steps, self.num_envs, sizes, 12)
        # Worker streams depend on where the run (re)starts, so a resumed run does not replay them.
        specs = [WorkerSpec(config_to_dict(config), i, k, seed=r.seed * 1_000_003 + self.iteration)
                 for i, k in enumerate(_split(self.num_envs, r.workers))]
        self.pool = make_pool(r.backend, specs, r.worker_timeout_s, r.max_worker_restarts, self._event,
                              r.ray_address)
        self._writer = None
        if r.tensorboard:
            from torch.utils.tensorboard import SummaryWriter
            self._writer = SummaryWriter(str(self.run_dir / "tensorboard"))

    # --- curricula ----------------------------------------------------------------------------
    def curriculum_snapshot(self) -> dict:
        """What the workers draw from: every live configuration with its id."""
        return curriculum_snapshot(self.robot_curriculum, self.terrain_curriculum, self.config.env.terrain_kinds)

    # --- one iteration ------------------------------------------------------------------------
    def _event(self, message: str) -> None:
        self.log(message)
        with open(self.run_dir / "events.jsonl", "a") as f:
            f.write(json.dumps({"time": time.time(), "iteration": self.iteration, "message": message}) + "\n")

    def iterate(self, after_dispatch=None) -> dict:
        t0 = time.perf_counter()
        weights = {k: v.detach().cpu().numpy() for k, v in self.networks.state_dict().items()}
        snapshot = self.curriculum_snapshot()
        penalty_scale = self.config.penalty_curriculum.scale(self.iteration)
        requests = [RolloutRequest(self.iteration, self.steps, weights, snapshot, penalty_scale)
                    for _ in self.pool.specs]
        results = self.pool.collect(requests, after_dispatch)
        t1 = time.perf_counter()

        cat = lambda name: torch.from_numpy(np.concatenate([getattr(r, name) for r in results], axis=1))
        observations = {"actor": cat("actor"), "critic": cat("critic"), "history": cat("history")}
        offsets = np.cumsum([0] + [r.actions.shape[1] for r in results])
        timeout_index = np.concatenate([r.timeout_index + [0, offsets[i]] for i, r in enumerate(results)])
        timeout_critic = np.concatenate([r.timeout_critic for r in results])
        last = {"critic": torch.from_numpy(np.concatenate([r.last_critic for r in results])),
                "history": torch.from_numpy(np.concatenate([r.last_history for r in results]))}
        self.policy.update_normalizers({k: v.flatten(0, 1) for k, v in observations.items()})
        # Bootstrap observations need only the critic; the estimator inputs are unused by value().
        self.ppo.add_rollout(observations, cat("actions"), cat("rewards"), cat("dones").float(),
                             {"critic": torch.from_numpy(timeout_critic)}, torch.from_numpy(timeout_index))
        self.ppo.compute_returns(last)
        critic_only = self.iteration < self.config.runner.critic_warmup_iterations
        stats = self.ppo.update(critic_only=critic_only)
        stats["policy/critic_only"] = float(critic_only)
        t2 = time.perf_counter()
        stats.update(network_stats(self.networks, self.config.env.variant))
        stats["curriculum/penalty_scale"] = penalty_scale

        stats.update(self._curricula(results))
        stats.update(self._rollout_stats(results, cat, snapshot))
        stats.update({"time/collection_s": t1 - t0, "time/update_s": t2 - t1, "time/iteration_s": t2 - t0,
                      "perf/samples_per_s": self.steps * self.num_envs / (t2 - t0),
                      "perf/collection_samples_per_s": self.steps * self.num_envs / (t1 - t0),
                      "workers/replacements": self.pool.restarts})
        self.iteration += 1
        stats["iteration"] = self.iteration
        return stats

    def _curricula(self, results) -> dict:
        robot_pf, terrain_pf = self.config.robot_curriculum.particle_filter, self.config.terrain_curriculum.particle_filter
        for r in results:
            for scores, ids, pf in ((self.robot_scores, r.robot_ids, robot_pf),
                                    (self.terrain_scores, r.terrain_ids, terrain_pf)):
                forfeit = r.forfeit_s.ravel() if pf.falls_forfeit_episode else None
                nu_lin = r.nu_lin.ravel()
                if pf.skip_slow_commands:
                    nu_lin = skip_slow_commands(nu_lin, r.slow_linear.ravel(), forfeit)
                scores.add(ids.ravel(), r.is_zero.ravel(), nu_lin, r.nu_zero.ravel(), self.dt, forfeit)
        self.seconds_since_curriculum_update += self.steps * self.dt
        out = {}
        period = self.config.robot_curriculum.particle_filter.update_period_s
        if self.seconds_since_curriculum_update >= period:
            robot_summary = self.robot_curriculum.update(self.robot_scores.scores())
            terrain_summary = self.terrain_curriculum.update(self.terrain_scores.scores())
            self.robot_scores.reset()
            self.terrain_scores.reset()
            self.seconds_since_curriculum_update = 0.0
            self.curriculum_updates += 1
            kinds = set(self.config.env.terrain_kinds)
            for robot, s in robot_summary.items():
                out[f"curriculum/{robot}/tr_lin_mean"] = s["mean_tr_lin"]
                out[f"curriculum/{robot}/lin_in_band_fraction"] = s["lin_in_band"]
                out[f"curriculum/{robot}/fresh"] = s["fresh"]
            for key, s in terrain_summary.items():
                if key.split("/")[1] in kinds:
                    out[f"curriculum/{key}/tr_lin_mean"] = s["tr_lin_mean"]
                    if terrain_pf.nearest_when_none_in_band:  # 1: every scored configuration missed the band
                        out[f"curriculum/{key}/nearest"] = s["nearest"]
        for key, s in self.terrain_curriculum.summary().items():
            if key.split("/")[1] in self.config.env.terrain_kinds:
                out[f"curriculum/{key}/sr"] = s["sr"]
        out["curriculum/updates"] = self.curriculum_updates
        return out

    def _rollout_stats(self, results, cat, snapshot: dict) -> dict:
        terms = cat("reward_terms").double().mean(dim=(0, 1))
        out = {f"reward/{name}": float(v) for name, v in zip(REWARD_TERMS, terms)}
        rewards = cat("rewards")
        out["reward/total_per_step"] = float(rewards.double().mean())
        # What staying alive is worth at this iteration's rewards: the per-step reward of the steps
        # that did not end an episode early, summed over the discount horizon. Below the one-off
        # termination penalty, an early fall pays (see alive_return).
        early = cat("dones") & ~cat("timeouts")
        alive = rewards[~early]
        out["reward/alive_return"] = alive_return(float(alive.double().mean()) if alive.numel() else 0.0,
                                                  self.config.ppo.gamma)
        actor, critic, variant = cat("actor").double(), cat("critic").double(), self.config.env.variant
        groups = {**robot_groups(cat("robot_ids"), snapshot), **terrain_groups(cat("terrain_ids"), snapshot)}
        out.update(speed_ratios(actor, critic, variant, groups))
        out.update(estimator_errors(actor, critic, variant))
        episodes = [e for r in results for e in r.episodes]
        out["episode/count"] = len(episodes)
        if episodes:
            out["episode/length_s"] = float(np.mean([e["length"] for e in episodes])) * self.dt
            out["episode/return"] = float(np.mean([e["return"] for e in episodes]))
            out["episode/terminated_fraction"] = float(np.mean([e["terminated"] for e in episodes]))
            out["episode/timed_out_fraction"] = float(np.mean([e["timed_out"] for e in episodes]))
            # Fractions of ended episodes by what ended them early: a model artefact (a sampled robot
            # touching itself at spawn) shows up here instead of hiding in the terminated fraction.
            for cause in TERMINATION_CAUSES:
                out[f"episode/terminated_by/{cause}"] = float(np.mean(
                    [e.get("termination_cause") == cause for e in episodes]))
        # Falls per simulated minute on each terrain kind (episode/* above mixes the kinds).
        seconds, falls = {}, {}
        for r in results:
            for kind, s in r.stats.get("terrain_seconds", {}).items():
                seconds[kind] = seconds.get(kind, 0.0) + s
            for kind, n in r.stats.get("terrain_falls", {}).items():
                falls[kind] = falls.get(kind, 0) + n
        for kind, s in seconds.items():
            out[f"episode/falls_per_minute/{kind}"] = 60.0 * falls.get(kind, 0) / s
        out["sim/failures"] = sum(r.stats["sim_failures"] for r in results)
        out["sim/builds"] = sum(r.stats["builds"] for r in results)
        worker_seconds = [r.stats["seconds"] for r in results]
        out["perf/worker_samples_per_s"] = float(np.mean([r.stats["steps"] / s for r, s in zip(results, worker_seconds)]))
        return out

    # --- the loop -----------------------------------------------------------------------------
    def _warn_if_falling_pays(self, stats: dict) -> None:
        termination = self.config.rewards.termination
        pays = stats["reward/alive_return"] < termination
        if pays and not self._falling_pays:
            self._event(f"staying alive is worth {stats['reward/alive_return']:.3f} (per-step reward "
                        f"{stats['reward/alive_return'] * (1 - self.config.ppo.gamma):.4f} / (1 - gamma)), less "
                        f"than the termination penalty {termination:g}: falling pays. Lower the penalty "
                        "curriculum's k_c or the action std, or clip the per-step reward "
                        "(rewards.only_positive_rewards)")
        self._falling_pays = pays

    def request_stop(self) -> None:
        """Stop `train` after the iteration under way, with a checkpoint of it (safe from a signal
        handler: it only sets a flag, so no update is cut in half)."""
        self.stop_requested = True

    def train(self, iterations: int | None = None, after_dispatch=None) -> dict:
        """Run up to `iterations` (default: runner.iterations) in total, or until `request_stop`;
        returns the final summary (``interrupted`` says which)."""
        target = self.config.runner.iterations if iterations is None else int(iterations)
        progress = None
        if self.config.runner.progress:
            from tqdm import tqdm
            progress = tqdm(total=target, initial=self.iteration, unit="it", dynamic_ncols=True, desc="ppal train")
        stats, start = {}, time.perf_counter()
        try:
            while self.iteration < target and not self.stop_requested:
                stats = self.iterate(after_dispatch)
                every = self.config.runner.mean_probe_every
                if every and self.iteration % every == 0:
                    stats.update(probe_policy_mean(self.config, self.networks, self.curriculum_snapshot(),
                                                   self.iteration, stats["curriculum/penalty_scale"]))
                best = self.config.runner.keep_best and self.best.beats(stats)
                if best:
                    self.best.take(self.iteration, stats)
                self._write_metrics(stats)
                self._warn_if_falling_pays(stats)
                if (self.iteration % self.config.runner.checkpoint_every == 0 or self.iteration == target
                        or self.stop_requested or best):
                    self.save()
                if best:
                    self.best.record(stats)
                if progress is not None:
                    progress.set_postfix(reward=f"{stats['reward/total_per_step']:.3f}",
                                         sps=f"{stats['perf/samples_per_s']:.0f}", refresh=False)
                    progress.update(1)
        finally:
            if progress is not None:
                progress.close()
        return {"iterations": self.iteration, "wall_s": time.perf_counter() - start, "run_dir": str(self.run_dir),
                "checkpoint": str(checkpoint_file(self.checkpoint_dir, self.iteration))
                if latest_checkpoint(self.run_dir) == self.iteration else None,
                "worker_replacements": self.pool.restarts, "last": stats, "interrupted": self.stop_requested}

    def _write_metrics(self, stats: dict) -> None:
        with open(self.run_dir / "metrics.jsonl", "a") as f:
            f.write(json.dumps(to_plain(stats)) + "\n")
        if self._writer is not None:
            for k, v in stats.items():
                if isinstance(v, (int, float)) and math.isfinite(v) and k != "iteration":
                    self._writer.add_scalar(k, v, self.iteration)
            self._writer.flush()

    # --- checkpoints --------------------------------------------------------------------------
    def save(self) -> Path:
        i = self.iteration
        model = save_checkpoint(checkpoint_file(self.checkpoint_dir, i), self.networks, config_to_dict(self.config),
                                extra={"iteration": i, "curriculum": self.terrain_curriculum.summary()})
        state = {
            "iteration": i, "ppo": self.ppo.state_dict(),
            "curricula": json.dumps({"robots": self.robot_curriculum.state_dict(),
                                     "terrains": self.terrain_curriculum.state_dict(),
                                     "robot_scores": self.robot_scores.state_dict(),
                                     "terrain_scores": self.terrain_scores.state_dict()}, default=_plain),
            "rng": json.dumps(self.rng.bit_generator.state, default=_plain),
            "seconds_since_curriculum_update": self.seconds_since_curriculum_update,
            "curriculum_updates": self.curriculum_updates,
        }
        atomic_torch_save(state, checkpoint_file(self.checkpoint_dir, i, "state"))
        self._prune()
        return model

    def _prune(self) -> None:
        r = self.config.runner
        for i in set(checkpoint_iterations(self.checkpoint_dir, "state")[:-r.keep_checkpoints]) - {self.best.iteration}:
            checkpoint_file(self.checkpoint_dir, i, "state").unlink(missing_ok=True)
            if not (r.keep_models_every and i % r.keep_models_every == 0):  # else a member for --average
                checkpoint_file(self.checkpoint_dir, i, "model").unlink(missing_ok=True)

    def _load_curricula(self, state: dict) -> None:
        """The curricula of a state checkpoint: particles, SRs, the tracking scores gathered since their
        last update and the time since it."""
        curricula = json.loads(state["curricula"])
        self.robot_curriculum.load_state_dict(curricula["robots"])
        self.terrain_curriculum.load_state_dict(curricula["terrains"])
        self.robot_scores.load_state_dict(curricula["robot_scores"])
        self.terrain_scores.load_state_dict(curricula["terrain_scores"])
        self.seconds_since_curriculum_update = float(state["seconds_since_curriculum_update"])

    def _continue_curricula(self, model_path: Path) -> None:
        """runner.init_curricula: the curricula as init_checkpoint's run left them (its state_N.pt beside
        model_N.pt), under this run's curriculum settings."""
        state_path = state_beside(model_path)
        if state_path is None:
            raise ValueError(f"runner.init_curricula: needs a run checkpoint model_N.pt with its state_N.pt "
                             f"beside it; {model_path} has none (a shipped policy.pt carries no curricula)")
        try:
            self._load_curricula(torch.load(state_path, weights_only=True))
        except (KeyError, ValueError) as e:
            raise ValueError(f"runner.init_curricula: {state_path}'s curricula do not fit this run's robots, "
                             f"terrain kinds and filter sizes: {e}") from e
        self.log(f"curricula continued from {state_path}")

    def _restore(self) -> None:
        i = latest_checkpoint(self.run_dir)
        if i is None:
            raise ValueError(f"--resume: no checkpoint pair (model_*.pt + state_*.pt) in {self.checkpoint_dir}")
        networks, _, _ = load_checkpoint(checkpoint_file(self.checkpoint_dir, i), self.config.env.variant)
        self.networks.load_state_dict(networks.state_dict())
        self.networks.train()
        state = torch.load(checkpoint_file(self.checkpoint_dir, i, "state"), weights_only=True)
        self.ppo.load_state_dict(state["ppo"])
        self._load_curricula(state)
        self.rng.bit_generator.state = json.loads(state["rng"])
        self.curriculum_updates = int(state["curriculum_updates"])
        self.iteration = int(state["iteration"])
        truncate_metrics(self.run_dir / "metrics.jsonl", self.iteration)
        self.best.restore(self.iteration)
        self.log(f"resumed {self.run_dir} at iteration {self.iteration}")
        # config.yaml keeps the run's start; what a resume may change (how it executes) goes on record here.
        r = self.config.runner
        self._event(f"resumed with workers={r.workers} backend={r.backend} vectorized={self.config.env.vectorized} "
                    f"iterations={r.iterations} mean_probe_every={r.mean_probe_every} keep_models_every={r.keep_models_every}")

    def close(self) -> None:
        self.pool.close()
        if self._writer is not None:
            self._writer.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _plain(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    raise TypeError(f"not JSON-able: {type(value).__name__}")
