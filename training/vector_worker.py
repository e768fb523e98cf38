"""A rollout worker over one :class:`training.vector_env.VectorEnv`: K environments in one plant.

Same recipe (:class:`training.worker.WorkerSpec`), request and result as
:class:`training.worker.RolloutWorker`, so the pool, the runner and PPO do not
know which one ran; ``env.vectorized`` picks it (:func:`worker_class`).

Differences in what it returns, both from the shared plant: every
``max(rebuild_period_s, episode_length_s)`` simulated seconds all K worlds are
redrawn together, and the episodes still running then end as time-outs
(bootstrapped, like any time limit); a simulation failure fails the step of
all K environments (each is counted as a failed step, none is penalised) and
forces that redraw.
"""

from __future__ import annotations

import logging
import os
import time

import numpy as np
import torch

from systems.networks import NetworkConfig, make_networks
from systems.reward_terms import REWARD_TERMS, total_reward
from training.config import config_from_dict
from training.vector_env import VectorEnv
from training.worker import (
    RolloutRequest,
    RolloutResult,
    RolloutWorker,
    WorkerSpec,
    _DropHalfSpaceNotice,
    add_tracking_indicators,
    count_terrain_time,
    draw_world,
    empty_rollout,
    empty_tracking,
    terrain_lottery,
)


def worker_class(spec: WorkerSpec):
    """The worker a recipe asks for: VectorRolloutWorker when its config sets env.vectorized."""
    return VectorRolloutWorker if spec.config["env"]["vectorized"] else RolloutWorker


class VectorRolloutWorker:
    def __init__(self, spec: WorkerSpec):
        logging.getLogger("drake").addFilter(_DropHalfSpaceNotice())
        torch.set_num_threads(1)
        self.spec = spec
        self.config = config_from_dict(spec.config)
        self.rng = np.random.default_rng([spec.seed, spec.index, spec.generation])
        runner = self.config.runner
        self.networks = make_networks(self.config.env.variant, 0, NetworkConfig(
            action_std=runner.action_std, learn_action_std=runner.learn_action_std))
        self.env = VectorEnv(self.config.env, self.config.rewards, self.networks, self.config.env.variant,
                             spec.num_envs, robots_per_plant=self.config.env.robots_per_plant,
                             noise_correlation=runner.action_noise_correlation)
        self._kinds, self._kind_p = terrain_lottery(self.config.env.terrain_kinds, self.config.env.terrain_weights)
        self._episodes = [self._new_episode() for _ in range(spec.num_envs)]

    @staticmethod
    def _new_episode() -> dict:
        return {"length": 0, "return": 0.0, "terms": np.zeros(len(REWARD_TERMS))}

    def _rebuild(self, curriculum: dict) -> None:
        """Draw K new worlds, build them into one plant, start an episode in each."""
        worlds = [draw_world(self.rng, curriculum, self._kinds, self._kind_p) for _ in range(self.env.num_envs)]
        self.env.build(worlds)
        for k in range(self.env.num_envs):
            self._start_episode(k)
        self.env.refresh()

    def _start_episode(self, k: int) -> None:
        self.env.reset(k, int(self.rng.integers(2**31)))
        self._episodes[k] = self._new_episode()

    def set_weights(self, weights: dict) -> None:
        self.networks.load_state_dict({k: torch.as_tensor(v) for k, v in weights.items()})
        self.env.set_weights(self.networks)

    def collect(self, request: RolloutRequest) -> RolloutResult:
        start = time.perf_counter()
        env = self.env
        self.set_weights(request.weights)
        builds_before, failures_before = env.builds, env.failures
        if env.needs_rebuild:
            self._rebuild(request.curriculum)
        T, K = request.steps, env.num_envs
        critic_size = env.observe()[0].shape[1]
        out = empty_rollout(T, K, self.networks.actor.mlp.input_size, critic_size)
        timeout_index, timeout_critic, episodes = [], [], []
        tracking = empty_tracking(T, K)
        weights = self.config.rewards
        max_lin = (self.config.env.commands.v_x_max, self.config.env.commands.v_y_max)
        terrain_seconds, terrain_falls = {}, {}
        for t in range(T):
            critic, history = env.observe()
            worlds = env.worlds
            out["critic"][t], out["history"][t] = critic, history
            out["robot_ids"][t] = [w.robot_config_id for w in worlds]
            out["terrain_ids"][t] = [w.terrain_config_id for w in worlds]
            step = env.step()
            terminated = step.terminated & ~step.failed
            if not step.failed.all():  # a failed step (all K fail together) says nothing about the terrain
                count_terrain_time(terrain_seconds, terrain_falls, [w.terrain_kind for w in worlds], terminated, env.dt)
            # The paper's total: the 13 weighted terms (penalties times k_c) plus the one-off penalty
            # on early termination; nothing for a step whose simulation failed.
            reward = total_reward(dict(zip(REWARD_TERMS, step.reward_terms.T)), terminated, weights,
                                  request.penalty_scale)
            reward[step.failed] = 0.0
            timed_out = step.timed_out.copy()
            rebuild = env.needs_rebuild
            if rebuild:  # the worlds are redrawn now: every episode still running ends as a time-out
                timed_out |= ~(step.terminated | step.failed)
            done = step.terminated | timed_out
            out["actor"][t], out["actions"][t] = step.actor_observation, step.action
            out["rewards"][t], out["reward_terms"][t] = reward, step.reward_terms
            out["dones"][t], out["timeouts"][t] = done, timed_out
            tracking["command"][t], tracking["base_velocity"][t] = step.command, step.base_lin_vel
            tracking["yaw_rate"][t], tracking["failed"][t] = step.base_yaw_rate, step.failed
            forfeit = np.maximum(env.max_episode_steps - env.episode_steps, 0) * env.dt
            out["forfeit_s"][t] = np.where(terminated, forfeit, 0.0)
            if timed_out.any():
                next_critic = env.observe()[0]
            for k in range(K):
                episode = self._episodes[k]
                episode["length"] += 1
                episode["return"] += float(reward[k])
                episode["terms"] += step.reward_terms[k]
                if not done[k]:
                    continue
                if timed_out[k]:
                    timeout_index.append((t, k))
                    timeout_critic.append(next_critic[k])
                episodes.append({"robot": worlds[k].robot, "terrain": worlds[k].terrain_kind,
                                 "length": episode["length"], "return": episode["return"],
                                 "terms": dict(zip(REWARD_TERMS, episode["terms"].tolist())),
                                 "terminated": bool(terminated[k]), "failed": bool(step.failed[k]),
                                 "termination_cause": step.termination_cause[k] if terminated[k] else "",
                                 "timed_out": bool(timed_out[k])})
                if not rebuild:
                    self._start_episode(k)
            if rebuild:
                self._rebuild(request.curriculum)
            elif done.any():
                env.refresh()
        add_tracking_indicators(out, tracking, max_lin)
        last_critic, last_history = env.observe()
        return RolloutResult(
            **out,
            timeout_index=np.array(timeout_index, np.int64).reshape(-1, 2),
            timeout_critic=np.array(timeout_critic, np.float32).reshape(-1, critic_size),
            last_critic=np.asarray(last_critic, np.float32), last_history=np.asarray(last_history, np.float32),
            episodes=episodes,
            stats={"seconds": time.perf_counter() - start, "steps": T * K, "builds": env.builds - builds_before,
                   "sim_failures": env.failures - failures_before, "pid": os.getpid(),
                   "worker": self.spec.index, "generation": self.spec.generation,
                   "terrain_seconds": terrain_seconds, "terrain_falls": terrain_falls})
