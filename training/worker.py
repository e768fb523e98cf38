"""A rollout worker: K environment slots in one process, stepped with the stochastic Policy LeafSystem.

A worker is built from a *recipe* (:class:`WorkerSpec`: the resolved config as
plain data, its index, how many slots, a seed): never from pickled Diagrams or
Contexts. Each iteration it receives a :class:`RolloutRequest` — the current
weights as numpy arrays and a snapshot of the curricula (the morphologies and
terrain configurations in play, with their ids) — loads the weights into
every slot's Context, steps all slots ``steps`` control periods and returns a
:class:`RolloutResult` of numpy arrays. Episodes run across iterations; a
slot that reaches its rebuild period draws a new (robot, terrain) pair from
the snapshot at its next episode boundary.

Every draw (which configuration, the episode seeds) comes from the worker's
generator ``default_rng([seed, index, generation])``; ``generation`` counts
replacements, so a replaced worker does not replay its predecessor's streams.
"""

import logging
import os
import time
from dataclasses import dataclass, field

import numpy as np
import torch

from diagrams.admission import stand_test
from models.terrain.factory import KIND_PROBABILITIES, terrain_from_config
from systems.networks import NetworkConfig, make_networks
from systems.reward_terms import REWARD_TERMS, total_reward
from systems.variants import HISTORY_OBS_SIZE
from training.config import config_from_dict
from training.curriculum import RobotCurriculum, TerrainCurriculum, slow_linear_commands, tracking_indicators
from training.env import EnvSlot, World


@dataclass
class WorkerSpec:
    config: dict
    index: int
    num_envs: int
    seed: int
    generation: int = 0


@dataclass
class RolloutRequest:
    iteration: int
    steps: int
    weights: dict  # networks.state_dict() as numpy arrays
    curriculum: dict  # {"robots": {robot: [(id, Morphology)]}, "terrains": {robot: {kind: [(id, config)]}}}
    penalty_scale: float = 1.0  # k_c of the penalty curriculum (training/curriculum/penalties.py)


@dataclass
class RolloutResult:
    """(T, K, ...) arrays of one worker's slots, in step order."""

    actor: np.ndarray
    critic: np.ndarray
    history: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    reward_terms: np.ndarray
    dones: np.ndarray
    timeouts: np.ndarray
    timeout_index: np.ndarray  # (M, 2): (t, k) of time-outs
    timeout_critic: np.ndarray  # (M, C): o^v of the state each of those episodes was cut in
    last_critic: np.ndarray  # (K, C)
    last_history: np.ndarray  # (K, HISTORY_OBS_SIZE = 270)
    robot_ids: np.ndarray  # (T, K) robot configuration id of each step
    terrain_ids: np.ndarray  # (T, K)
    is_zero: np.ndarray
    nu_lin: np.ndarray
    nu_zero: np.ndarray
    forfeit_s: np.ndarray  # (T, K) episode seconds an early termination at that step cut off, else 0
    slow_linear: np.ndarray  # (T, K) under a linear command no faster than nu_lin's threshold
    episodes: list = field(default_factory=list)  # finished episodes: dicts
    stats: dict = field(default_factory=dict)


def draw_world(rng: np.random.Generator, curriculum: dict, kinds: list, kind_p: np.ndarray) -> World:
    """A (robot, terrain) pair from a curriculum snapshot: the reference robot uniformly, one of its
    configurations uniformly, the terrain family by the lottery `kind_p` over `kinds`, one of that
    family's configurations uniformly."""
    robots = sorted(curriculum["robots"])
    robot = robots[int(rng.integers(len(robots)))]
    configs = curriculum["robots"][robot]
    robot_id, morphology = configs[int(rng.integers(len(configs)))]
    kind = kinds[int(rng.choice(len(kinds), p=kind_p))]
    terrains = curriculum["terrains"][robot][kind]
    terrain_id, terrain_config = terrains[int(rng.integers(len(terrains)))]
    return World(robot, int(robot_id), morphology, kind, int(terrain_id), terrain_from_config(kind, terrain_config))


def make_curricula(config, seed: int) -> tuple:
    """A run's fresh (RobotCurriculum, TerrainCurriculum); robots are admitted by the stand test when
    env.admission."""
    admit = (lambda m: not stand_test(m).fell) if config.env.admission else None
    robots = list(config.env.robots)
    return (RobotCurriculum(robots, config.robot_curriculum, np.random.default_rng([seed, 2]), admit=admit),
            TerrainCurriculum(robots, config.terrain_curriculum, np.random.default_rng([seed, 3])))


def curriculum_snapshot(robot_curriculum, terrain_curriculum, kinds) -> dict:
    """Every live configuration of the curricula with its id, as RolloutRequest.curriculum holds them."""
    robots, terrains = {}, {}
    for robot, pf in robot_curriculum.filters.items():
        robots[robot] = [(int(pf.particle_id(s)), robot_curriculum.morphology(robot, s))
                         for s in range(pf.num_particles)]
        terrains[robot] = {}
        for kind in kinds:
            tf = terrain_curriculum.filters[(robot, kind)]
            terrains[robot][kind] = [(int(tf.particle_id(s)), terrain_curriculum.config_for(robot, kind, s))
                                     for s in range(tf.num_particles)]
    return {"robots": robots, "terrains": terrains}


def empty_rollout(T: int, K: int, actor_size: int, critic_size: int) -> dict:
    """The (T, K, ...) arrays of a RolloutResult a worker fills step by step, zeroed."""
    return {
        "actor": np.zeros((T, K, actor_size), np.float32), "critic": np.zeros((T, K, critic_size), np.float32),
        "history": np.zeros((T, K, HISTORY_OBS_SIZE), np.float32), "actions": np.zeros((T, K, 12), np.float32),
        "rewards": np.zeros((T, K), np.float32), "reward_terms": np.zeros((T, K, len(REWARD_TERMS)), np.float32),
        "dones": np.zeros((T, K), bool), "timeouts": np.zeros((T, K), bool),
        "robot_ids": np.zeros((T, K), np.int64), "terrain_ids": np.zeros((T, K), np.int64),
        "is_zero": np.zeros((T, K), bool), "nu_lin": np.zeros((T, K)), "nu_zero": np.zeros((T, K)),
        "forfeit_s": np.zeros((T, K)), "slow_linear": np.zeros((T, K), bool),
    }


def empty_tracking(T: int, K: int) -> dict:
    """What each step records for the curricula's tracking indicators (add_tracking_indicators), zeroed:
    ``command`` and ``base_velocity`` (T, K, 3), ``yaw_rate`` (T, K), ``failed`` (T, K)."""
    return {"command": np.zeros((T, K, 3)), "base_velocity": np.zeros((T, K, 3)), "yaw_rate": np.zeros((T, K)),
            "failed": np.zeros((T, K), bool)}


def add_tracking_indicators(out: dict, tracking: dict, max_lin) -> None:
    """The curricula's tracking indicators of every step at once, from an empty_tracking record; none for
    a step whose simulation failed (a broken simulation says nothing about tracking)."""
    failed = tracking["failed"]
    T, K = failed.shape
    is_zero, nu_lin, nu_zero = tracking_indicators(tracking["command"].reshape(-1, 3),
                                                   tracking["base_velocity"].reshape(-1, 3),
                                                   tracking["yaw_rate"].reshape(-1), max_lin)
    out["is_zero"], out["nu_lin"], out["nu_zero"] = (a.reshape(T, K) for a in (is_zero, nu_lin, nu_zero))
    out["slow_linear"] = slow_linear_commands(tracking["command"].reshape(-1, 3), max_lin).reshape(T, K)
    out["nu_lin"][failed] = out["nu_zero"][failed] = np.nan


def count_terrain_time(seconds: dict, falls: dict, kinds, terminated, dt: float) -> None:
    """Add one step of every environment to per-terrain-kind env-seconds and falls (early terminations).

    Falls per simulated minute on each kind is what a terrain curriculum is fighting: the episode
    statistics alone mix the kinds and count an episode where it ends, not where time was spent.
    """
    for kind, fell in zip(kinds, terminated):
        seconds[kind] = seconds.get(kind, 0.0) + dt
        if fell:
            falls[kind] = falls.get(kind, 0) + 1


def terrain_lottery(kinds, weights: dict | None = None) -> tuple[list, np.ndarray]:
    """The terrain family probabilities over `kinds`: `weights` (env.terrain_weights) or, when empty, the
    paper's, renormalised over `kinds`."""
    kinds = list(kinds)
    weights = weights or KIND_PROBABILITIES
    p = np.array([float(weights[k]) for k in kinds])
    return kinds, p / p.sum()


class _DropHalfSpaceNotice(logging.Filter):
    """Drake warns at every plant build that half spaces do not take part in *deformable* contact; we have
    no deformables, and a worker builds hundreds of plants: keep every other warning, drop this one."""

    def filter(self, record: logging.LogRecord) -> bool:
        return "half spaces are not currently supported for deformable contact" not in record.getMessage()


class RolloutWorker:
    def __init__(self, spec: WorkerSpec):
        logging.getLogger("drake").addFilter(_DropHalfSpaceNotice())
        torch.set_num_threads(1)  # BLAS threads: set in the environment the worker starts in (training/processes.py)
        self.spec = spec
        self.config = config_from_dict(spec.config)
        self.rng = np.random.default_rng([spec.seed, spec.index, spec.generation])
        runner = self.config.runner
        self.variant = self.config.env.variant
        self.networks = make_networks(self.variant, 0, NetworkConfig(action_std=runner.action_std,
                                                                     learn_action_std=runner.learn_action_std))
        self.slots = [EnvSlot(self.config.env, self.config.rewards, self.networks, self.variant,
                              runner.action_noise_correlation)
                      for _ in range(spec.num_envs)]
        self._kinds, self._kind_p = terrain_lottery(self.config.env.terrain_kinds, self.config.env.terrain_weights)
        self._next_obs: list = [None] * spec.num_envs
        self._episodes = [self._new_episode() for _ in range(spec.num_envs)]

    # --- episodes -------------------------------------------------------------------------------
    @staticmethod
    def _new_episode() -> dict:
        return {"length": 0, "return": 0.0, "terms": np.zeros(len(REWARD_TERMS))}

    def _draw_world(self, curriculum: dict) -> World:
        return draw_world(self.rng, curriculum, self._kinds, self._kind_p)

    def _start_episode(self, k: int, curriculum: dict) -> None:
        slot = self.slots[k]
        if slot.needs_rebuild:
            slot.build(self._draw_world(curriculum), seed=int(self.rng.integers(2**31)))
        slot.reset(int(self.rng.integers(2**31)))
        self._next_obs[k] = slot.observe()
        self._episodes[k] = self._new_episode()

    # --- one iteration --------------------------------------------------------------------------
    def set_weights(self, weights: dict) -> None:
        self.networks.load_state_dict({k: torch.as_tensor(v) for k, v in weights.items()})
        for slot in self.slots:
            slot.set_weights(self.networks)

    def collect(self, request: RolloutRequest) -> RolloutResult:
        start = time.perf_counter()
        self.set_weights(request.weights)
        builds_before = sum(s.builds for s in self.slots)
        failures_before = sum(s.failures for s in self.slots)
        for k in range(len(self.slots)):
            if self._next_obs[k] is None:
                self._start_episode(k, request.curriculum)
        T, K = request.steps, len(self.slots)
        critic_size = len(self._next_obs[0][0])
        actor_size = self.networks.actor.mlp.input_size
        out = empty_rollout(T, K, actor_size, critic_size)
        timeout_index, timeout_critic, episodes = [], [], []
        tracking = empty_tracking(T, K)
        weights = self.config.rewards
        max_lin = (self.config.env.commands.v_x_max, self.config.env.commands.v_y_max)
        terrain_seconds, terrain_falls = {}, {}
        for t in range(T):
            for k, slot in enumerate(self.slots):
                critic, history = self._next_obs[k]
                world = slot.world
                step = slot.step()
                terminated = step.terminated and not step.failed
                if not step.failed:
                    count_terrain_time(terrain_seconds, terrain_falls, [world.terrain_kind], [terminated], slot.dt)
                # The paper's total: the 13 weighted terms (penalties times k_c) plus the one-off penalty
                # on early termination.
                reward = 0.0 if step.failed else float(total_reward(
                    dict(zip(REWARD_TERMS, step.reward_terms[:, None])), np.array([terminated]), weights,
                    request.penalty_scale)[0])
                out["actor"][t, k], out["critic"][t, k], out["history"][t, k] = step.actor_observation, critic, history
                out["actions"][t, k], out["rewards"][t, k], out["reward_terms"][t, k] = \
                    step.action, reward, step.reward_terms
                out["robot_ids"][t, k], out["terrain_ids"][t, k] = world.robot_config_id, world.terrain_config_id
                tracking["command"][t, k], tracking["base_velocity"][t, k] = step.command, step.base_lin_vel
                tracking["yaw_rate"][t, k], tracking["failed"][t, k] = step.base_yaw_rate, step.failed
                episode = self._episodes[k]
                episode["length"] += 1
                episode["return"] += reward
                episode["terms"] += step.reward_terms
                done = step.terminated or step.timed_out
                out["dones"][t, k], out["timeouts"][t, k] = done, step.timed_out
                if terminated:  # the rest of the episode the robot did not get to track (TrackingScores.add)
                    out["forfeit_s"][t, k] = max(slot.max_episode_steps - slot.episode_steps, 0) * slot.dt
                if done:
                    if step.timed_out:
                        timeout_index.append((t, k))
                        timeout_critic.append(slot.observe()[0])
                    episodes.append({"robot": world.robot, "terrain": world.terrain_kind,
                                     "length": episode["length"], "return": episode["return"],
                                     "terms": dict(zip(REWARD_TERMS, episode["terms"].tolist())),
                                     "terminated": bool(terminated), "failed": bool(step.failed),
                                     "termination_cause": step.termination_cause if terminated else "",
                                     "timed_out": bool(step.timed_out)})
                    self._start_episode(k, request.curriculum)
                else:
                    self._next_obs[k] = slot.observe()
        add_tracking_indicators(out, tracking, max_lin)
        elapsed = time.perf_counter() - start
        return RolloutResult(
            **out,
            timeout_index=np.array(timeout_index, np.int64).reshape(-1, 2),
            timeout_critic=np.array(timeout_critic, np.float32).reshape(-1, critic_size),
            last_critic=np.array([o[0] for o in self._next_obs], np.float32),
            last_history=np.array([o[1] for o in self._next_obs], np.float32),
            episodes=episodes,
            stats={"seconds": elapsed, "steps": T * K, "builds": sum(s.builds for s in self.slots) - builds_before,
                   "sim_failures": sum(s.failures for s in self.slots) - failures_before, "pid": os.getpid(),
                   "worker": self.spec.index, "generation": self.spec.generation,
                   "terrain_seconds": terrain_seconds, "terrain_falls": terrain_falls})
