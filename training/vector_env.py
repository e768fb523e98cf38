"""K training environments stepped together: the controller and the reward in numpy over all of them.

An :class:`training.env.EnvSlot` runs one robot in its own TrainingLoop Diagram, whose Python
LeafSystems (observation history, estimator, policy, heightmap sensor, privileged observation,
reward) each cross into Python several times per control step: of the 2.5-3 ms a sample cost there,
about a quarter was Drake's own stepping (benchmarks/README.md). A :class:`VectorEnv` puts its K
robots, each on its own terrain tile, a few to a discrete MultibodyPlant (training/vector_plant.py),
and computes what those systems compute for all K at once in numpy: one estimator and one actor
evaluation per control step, one reward evaluation over K rows. Collection is bound by the physics.

It reproduces the TrainingLoop Diagram step for step, including Drake's event
timing (tests/test_vector_env.py compares the two on the same robot):

- At a control tick t every periodic update reads the state *before* the
  tick: the policy acts on o^h(t) (command and previous target as held), the
  history stores o^h(t), the reward stores its past, the heightmap sensor
  captures/publishes, a command draw due at t happens, and the plant's step
  from t still uses the previous target (its input is the policy's held
  output). The physics sub-steps after the first use the new target.
- At t + dt, before that tick, the reward terms of the transition and the
  termination flag are evaluated, and so are the observations (o^v, o^H) the
  next action is taken from.
- Per-episode streams are the LeafSystems' own: action noise from
  ``default_rng([seed, counter])`` through ``correlated_noise``, commands ``draw_command(ranges, seed, k)``,
  scan noise ``default_rng([seed, 1, capture])`` and the sensor's per-episode
  latency and noise scale from ``default_rng([seed, 0])``.

What differs, by design: the ground is the TerrainWorld's per-tile slab (a box
top at z = 0 with the tile's friction) rather than a half space; robots on
different tiles never collide with each other (a collision filter); and all K
worlds are rebuilt together every ``max(rebuild_period_s, episode_length_s)``
simulated seconds, running episodes being cut as time-outs (bootstrapped)
there. Foot and termination contacts come from SceneGraph's point-pair
penetration query, which for the point contact model is the set of pairs the
plant's ContactResults reports (checked in the tests) and costs a third of
evaluating the contact results. Requires the plant PD (``joint_controller:
plant_pd``) and point contact.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from models.descriptor import descriptor
from models.heightmap_grid import scan_grid_for
from models.kinematics import nominal_standing_height
from models.morphology import LEG_NAMES
from systems.estimator import EstimatorWeights
from systems.heightmap_sensor import HeightmapSensorConfig
from systems.joint_pd_controller import pd_torques
from systems.policy import ActorWeights, check_noise_correlation, correlated_noise
from systems.reward import swing_apex_at_tick, swing_bookkeeping
from systems.reward_terms import REWARD_TERMS, RewardInputs, compute_rewards
from systems.variants import ACTION_SCALE, ACTION_SIZE, HISTORY_LENGTH, PROPRIO_OBS_SIZE
from systems.variants import variant as lookup_variant
from systems.velocity_command_source import draw_command, first_change_time
from training.env import posture_causes
from training.vector_heightmap import VectorHeightmapSensor
from training.vector_plant import RobotGroupPlant

NUM_JOINTS = 12
NUM_FEET = len(LEG_NAMES)
DEFAULT_ROBOTS_PER_PLANT = 2
"""Robots sharing one plant (training/vector_plant.py says why not all of them)."""
_TIME_EPS = 1e-9


def rotations(quat_wxyz: np.ndarray) -> np.ndarray:
    """R_WB (K, 3, 3) of K (not necessarily unit) quaternions wxyz (systems.proprioception, batched)."""
    q = quat_wxyz / np.linalg.norm(quat_wxyz, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=1)], axis=1)


def _to_base(R: np.ndarray, v: np.ndarray) -> np.ndarray:
    """R^T v for K rotations and K vectors."""
    return np.einsum("kji,kj->ki", R, v)


@dataclass
class VectorStep:
    """One control step of all K environments ((K, ...) arrays; see training.env.StepOutcome)."""
    actor_observation: np.ndarray
    action: np.ndarray
    reward_terms: np.ndarray
    terminated: np.ndarray
    timed_out: np.ndarray
    failed: np.ndarray
    command: np.ndarray
    base_lin_vel: np.ndarray
    base_yaw_rate: np.ndarray
    termination_cause: list


class VectorEnv:
    """K environments, one plant. ``build(worlds)``, ``reset(k, seed)``, ``refresh()``, ``step()``."""

    def __init__(self, env_config, reward_weights, networks, variant: str, num_envs: int,
                 sensor_config: HeightmapSensorConfig | None = None, robots_per_plant: int = DEFAULT_ROBOTS_PER_PLANT,
                 noise_correlation: float = 0.0):
        sim = env_config.simulation
        if env_config.joint_controller != "plant_pd":
            raise ValueError(f"env.joint_controller: the vectorised environment runs the plant PD only "
                             f"(plant_pd), got {env_config.joint_controller!r}")
        if sim.contact_model != "point":
            raise ValueError(f"env.simulation.contact_model: the vectorised environment needs point contact "
                             f"(its contact query), got {sim.contact_model!r}")
        if not (isinstance(num_envs, int) and num_envs >= 1):
            raise ValueError(f"num_envs: must be an integer >= 1, got {num_envs!r}")
        if not (isinstance(robots_per_plant, int) and robots_per_plant >= 1):
            raise ValueError(f"robots_per_plant: must be an integer >= 1, got {robots_per_plant!r}")
        self.robots_per_plant = robots_per_plant
        self.noise_correlation = check_noise_correlation(noise_correlation)
        self.config, self.weights, self.num_envs = env_config, reward_weights, num_envs
        self.variant = lookup_variant(variant)
        self.dt, self.substeps = sim.control_period, round(sim.control_period / sim.time_step)
        self.max_episode_steps = round(env_config.episode_length_s / self.dt)
        self.rebuild_period_s = max(env_config.rebuild_period_s, env_config.episode_length_s)
        self.sensor = env_config.heightmap_sensor() if sensor_config is None else sensor_config  # env.heightmap_noise
        self.worlds, self.seconds_since_build = [], math.inf
        self.builds = self.failures = 0
        self.set_weights(networks)

    # --- weights ---------------------------------------------------------------------------------
    def set_weights(self, networks) -> None:
        self._estimator = EstimatorWeights.from_networks(networks)
        self._actor = ActorWeights.from_networks(networks)

    # --- building ----------------------------------------------------------------------------------
    @property
    def needs_rebuild(self) -> bool:
        return self.seconds_since_build >= self.rebuild_period_s - _TIME_EPS

    def build(self, worlds: list) -> None:
        """Robot k of `worlds[k]` (training.env.World) on its own terrain tile, ``robots_per_plant``
        robots to a plant (training/vector_plant.py). Every environment must be reset (``reset``)
        before the next ``step``."""
        if len(worlds) != self.num_envs:
            raise ValueError(f"worlds: expected {self.num_envs}, got {len(worlds)}")
        K = self.num_envs
        # Split as evenly as the plant size allows: 48 in plants of 8 is 6 x 8, 10 in plants of 4 is 3 + 4 + 3.
        count = -(-K // self.robots_per_plant)
        bounds = list(itertools.pairwise(np.linspace(0, K, count + 1).round().astype(int)))
        self._groups = [RobotGroupPlant([w.morphology for w in worlds[a:b]], [w.terrain for w in worlds[a:b]],
                                        self.config.simulation, first_index=int(a)) for a, b in bounds]
        self._slices = [slice(a, b) for a, b in bounds]
        self._where = [(g, k - a) for g, (a, b) in enumerate(bounds) for k in range(a, b)]
        self._group_of = np.array([g for g, _ in self._where])
        self.worlds = list(worlds)
        self.morphologies = morphologies = [w.morphology for w in worlds]
        per_env = lambda f: np.array([f(m) for m in morphologies], float)
        self._q_nominal = per_env(lambda m: m.nominal_q)
        self._nominal_height = per_env(nominal_standing_height)
        self._descriptor = per_env(descriptor)
        self._k_pd = per_env(lambda m: np.concatenate([m.kp, m.kd]))
        self._kp, self._kd = per_env(lambda m: m.kp), per_env(lambda m: m.kd)
        self._tau_max = per_env(lambda m: m.torque_limit)
        self._foot_centers = per_env(lambda m: [m.foot_sphere_center(leg) for leg in LEG_NAMES])  # (K, 4, 3)
        self._foot_radius = per_env(lambda m: m.foot_radius)
        self._spawn = np.array([self._groups[g].spawn_positions(i) for g, i in self._where])

        z = lambda *shape: np.zeros((K, *shape))
        self._q_des, self._action, self._actor_obs = z(NUM_JOINTS), z(ACTION_SIZE), z(self.variant.actor_obs_size)
        self._noise = np.zeros((K, 2), dtype=np.int64)  # [seed, counter] of the action noise
        self._eps = z(ACTION_SIZE)  # the noise of the last update (the Policy's eps state)
        self._history, self._filled = z(HISTORY_LENGTH - 1, PROPRIO_OBS_SIZE), np.zeros(K, dtype=int)
        self._qd_prev, self._q_des_prev, self._q_des_prev2 = z(NUM_JOINTS), z(NUM_JOINTS), z(NUM_JOINTS)
        self._contact_prev, self._swing, self._apex = z(NUM_FEET), z(NUM_FEET), z(NUM_FEET)
        self._primed = np.zeros(K, dtype=bool)
        self._command, self._command_stream, self._next_draw = z(3), np.zeros((K, 2), dtype=np.int64), z()
        self._sensor = VectorHeightmapSensor(self.sensor, per_env(scan_grid_for), self._lookup)
        self.episode_steps = np.zeros(K, dtype=int)
        self.seconds_since_build = 0.0
        self.builds += 1
        self._obs = None

    # --- episodes ------------------------------------------------------------------------------------
    def reset(self, k: int, seed: int) -> None:
        """Start env k's episode: spawn at rest, every per-episode state back to its default, streams
        from `seed` (as TrainingLoop.set_initial_state + Simulator.Initialize). Call ``refresh()``
        after the resets of a step, before reading observations or stepping."""
        g, i = self._where[k]
        self._groups[g].place(i, self._spawn[k])
        self._q_des[k], self._action[k], self._actor_obs[k] = self._q_nominal[k], 0.0, 0.0
        self._noise[k] = (seed, 0)
        self._eps[k] = 0.0
        self._history[k], self._filled[k] = 0.0, 0
        self._qd_prev[k] = self._q_des_prev[k] = self._q_des_prev2[k] = 0.0
        self._contact_prev[k] = self._swing[k] = self._apex[k] = 0.0
        self._primed[k] = False
        # VelocityCommandSource: the initialisation draw (index 0), the first change, then every resample_period.
        self._command_stream[k] = (seed, 0)
        self._draw_command(k)
        self._next_draw[k] = first_change_time(self.config.commands, seed, self.dt)
        # HeightmapSensor: per-episode noise scale and latency, then the initial capture, published at once.
        self._sensor.reset(k, seed, self._groups[g].robot_states()[i])  # at the spawn, at rest
        self.episode_steps[k] = 0
        self._obs = None

    def _draw_command(self, k: int) -> None:
        seed, index = self._command_stream[k]
        self._command[k] = draw_command(self.config.commands, int(seed), int(index))
        self._command_stream[k, 1] = index + 1

    def _advance_commands(self, local_time: np.ndarray, inclusive: bool) -> None:
        """Draws whose event time has come: before `local_time` (strictly, events at a tick being
        processed at that tick) or up to and including it."""
        limit = local_time + (_TIME_EPS if inclusive else -_TIME_EPS)
        for k in np.flatnonzero(self._next_draw <= limit):
            while self._next_draw[k] <= limit[k]:
                self._draw_command(k)
                self._next_draw[k] += self.config.commands.resample_period

    # --- reading the plant ------------------------------------------------------------------------------
    def _lookup(self, what: str, xy: np.ndarray, envs: np.ndarray | None = None) -> np.ndarray:
        """Terrain `what` ("height" or "friction") at points xy (n, M, 2) of envs `envs` (default all),
        each env's points on its own plant's TerrainWorld: (n, M)."""
        envs = np.arange(self.num_envs) if envs is None else np.asarray(envs)
        out = np.empty(xy.shape[:2])
        group_of = self._group_of[envs]
        for g in np.unique(group_of):
            rows = group_of == g
            points = xy[rows].reshape(-1, 2)
            out[rows] = getattr(self._groups[g].terrain, what)(points).reshape(int(rows.sum()), -1)
        return out

    def _robot_state(self) -> np.ndarray:
        """(K, 37): each robot's plant state in the layout of its state output port."""
        return np.concatenate([group.robot_states() for group in self._groups])

    def _contacts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(foot contact (K, 4) bool, non-foot ground contacts (K,), self-collision pairs (K,))."""
        parts = [group.contacts() for group in self._groups]
        return tuple(np.concatenate([p[i] for p in parts]) for i in range(3))

    def _shank_kinematics(self, velocities: bool):
        poses = [group.shank_poses() for group in self._groups]
        R, p = np.concatenate([a for a, _ in poses]), np.concatenate([b for _, b in poses])
        if not velocities:
            return R, p, None, None
        twists = [group.shank_velocities() for group in self._groups]
        return R, p, np.concatenate([a for a, _ in twists]), np.concatenate([b for _, b in twists])

    def _observe(self, x: np.ndarray, feet_contact: np.ndarray, R_shank, p_shank) -> dict:
        """What the Diagram's outputs read now, before this instant's tick."""
        R = rotations(x[:, 0:4])
        v_B, w_B = _to_base(R, x[:, 22:25]), _to_base(R, x[:, 19:22])
        q, qd = x[:, 7:19], x[:, 25:37]
        o_h = np.concatenate([R[:, 2, :], w_B, q - self._q_nominal, qd, self._q_des, self._command], axis=1)
        rows = [o_h]
        for i in range(HISTORY_LENGTH - 1):
            rows.append(np.where((i < self._filled)[:, None], self._history[:, i], rows[-1]))
        history = np.concatenate(rows, axis=1)
        foot_offset = np.einsum("klij,klj->kli", R_shank, self._foot_centers)  # shank origin -> foot centre, world
        feet_W = p_shank + foot_offset
        feet_B_z = np.einsum("kji,klj->kli", R, feet_W - x[:, None, 4:7])[..., 2] - self._foot_radius[:, None]
        friction = self._lookup("friction", feet_W[..., :2])
        foot_height = feet_W[..., 2] - self._lookup("height", feet_W[..., :2]) - self._foot_radius[:, None]
        parts = [v_B, o_h, self._q_nominal, self._descriptor, feet_contact.astype(float),
                 friction, feet_B_z, self._k_pd]
        if self.variant.critic_heightmap:
            parts.append(self._sensor.scan)
        return {"x": x, "R": R, "v_B": v_B, "w_B": w_B, "foot_offset": foot_offset, "o_h": o_h, "history": history,
                "critic": np.concatenate(parts, axis=1), "contact": feet_contact, "foot_height": foot_height}

    def refresh(self) -> None:
        """Recompute the observations at the current state (after resets)."""
        feet, _, _ = self._contacts()
        R_shank, p_shank, _, _ = self._shank_kinematics(velocities=False)
        self._obs = self._observe(self._robot_state(), feet, R_shank, p_shank)

    def observe(self) -> tuple[np.ndarray, np.ndarray]:
        """(o^v (K, C), o^H (K, 270)) now: what the next policy tick sees."""
        if self._obs is None:
            self.refresh()
        return self._obs["critic"], self._obs["history"]

    # --- one control step -------------------------------------------------------------------------------
    def _act(self, obs: dict) -> tuple[np.ndarray, np.ndarray]:
        e, a = self._estimator, self._actor
        estimate = e.mlp(e.normalize(obs["history"])).astype(np.float64)
        parts = [estimate[:, :3], obs["o_h"], self._q_nominal]
        if self.variant.actor_heightmap:
            parts.append(self._sensor.scan_noisy)
        parts.append(estimate[:, 3:])
        actor_obs = np.concatenate(parts, axis=1)
        action = a.mlp(a.normalize(actor_obs)).astype(np.float64)
        white = np.array([np.random.default_rng([int(s), int(c)]).standard_normal(ACTION_SIZE) for s, c in self._noise])
        self._eps = correlated_noise(white, self._eps, self._noise[:, 1], self.noise_correlation)
        return actor_obs, action + a.std * self._eps

    def _tick(self, obs: dict, local_time: np.ndarray) -> None:
        """Every periodic update at tick t but the policy's, from the pre-tick values (Drake's
        simultaneous discrete updates)."""
        x, contact = obs["x"], obs["contact"]
        # ObservationHistory.DoShiftHistory
        if HISTORY_LENGTH > 1:
            self._history = np.concatenate([obs["o_h"][:, None], self._history[:, :-1]], axis=1)
            self._filled = np.minimum(self._filled + 1, HISTORY_LENGTH - 1)
        # RewardSystem.DoStorePast (an unprimed env stores the present)
        primed = self._primed[:, None]
        qd = x[:, 25:37]
        prev_q_des = np.where(primed, self._q_des_prev, self._q_des)
        swing = np.where(contact, 0.0, self._swing + self.dt) * primed
        self._apex = swing_apex_at_tick(contact, self._apex, obs["foot_height"]) * primed
        self._qd_prev = qd.copy()
        self._q_des_prev2 = prev_q_des
        self._q_des_prev = self._q_des.copy()
        self._contact_prev = contact.astype(float)
        self._swing = swing
        self._primed[:] = True
        self._sensor.tick(local_time, x)  # HeightmapSensor.DoTick
        # VelocityCommandSource: draws due at this tick
        self._advance_commands(local_time, inclusive=True)

    def _set_targets(self, q_des: np.ndarray) -> None:
        for group, rows in zip(self._groups, self._slices):
            group.set_targets(q_des[rows])

    def _advance(self, steps: int) -> None:
        for group in self._groups:
            group.advance(steps)

    def step(self) -> VectorStep:
        """Advance every environment one control period."""
        if self._obs is None:
            self.refresh()
        obs = self._obs
        local_time = self.episode_steps * self.dt
        actor_obs, action = self._act(obs)
        self._tick(obs, local_time)
        self._noise[:, 1] += 1
        q_des_new = self._q_nominal + ACTION_SCALE * action
        failed = False
        try:
            self._set_targets(self._q_des)  # the plant's step at the tick still sees the held target
            self._advance(1)
            self._set_targets(q_des_new)
            if self.substeps > 1:
                self._advance(self.substeps - 1)
            x = self._robot_state()
            failed = not np.all(np.isfinite(x))
        except RuntimeError:
            failed = True
        self._q_des, self._action, self._actor_obs = q_des_new, action, actor_obs
        self.episode_steps += 1
        self.seconds_since_build += self.dt
        K = self.num_envs
        if failed:
            # One plant: a failed step fails every env; the worlds are never reused.
            self.failures += 1
            self.seconds_since_build = math.inf
            self._obs = None
            return VectorStep(actor_obs, action, np.zeros((K, len(REWARD_TERMS))), np.ones(K, bool),
                              np.zeros(K, bool), np.ones(K, bool), self._command.copy(), np.zeros((K, 3)),
                              np.zeros(K), [""] * K)
        self._advance_commands(self.episode_steps * self.dt, inclusive=False)
        feet, non_foot, self_pairs = self._contacts()
        R_shank, p_shank, w_shank, v_shank = self._shank_kinematics(velocities=True)
        obs = self._observe(x, feet, R_shank, p_shank)
        terms, base_height = self._reward_terms(obs, w_shank, v_shank)
        terminated = (non_foot > 0) | (self_pairs > 0)
        causes = ["self_collision" if s else "non_foot_ground" if n else "" for s, n in zip(self_pairs, non_foot)]
        if self.config.terminate_on_posture:  # the evaluations' fall rule too (EnvConfig says why)
            posture = posture_causes(base_height, obs["R"][:, 2, 2], self._nominal_height, self.config.posture_min_height)
            causes = [c or str(p) for c, p in zip(causes, posture)]
            terminated |= posture != ""
        self._obs = obs
        return VectorStep(
            actor_observation=actor_obs, action=action, reward_terms=terms, terminated=terminated,
            timed_out=~terminated & (self.episode_steps >= self.max_episode_steps), failed=np.zeros(K, bool),
            command=self._command.copy(), base_lin_vel=obs["v_B"], base_yaw_rate=obs["w_B"][:, 2],
            termination_cause=causes)

    def _reward_terms(self, obs: dict, w_shank, v_shank) -> tuple[np.ndarray, np.ndarray]:
        """RewardSystem.CalcRewardTerms for all K (weighted, dt-scaled; REWARD_TERMS order), base heights."""
        x, R, contact = obs["x"], obs["R"], obs["contact"]
        q, qd = x[:, 7:19], x[:, 25:37]
        swing = swing_bookkeeping(contact, self._contact_prev > 0.5, self._swing, self.dt,
                                  self.weights.air_time_min_swing, self._apex)
        foot_v = (v_shank + np.cross(w_shank, obs["foot_offset"]))[..., :2]  # velocity of each foot centre
        base_height = x[:, 6] - self._lookup("height", x[:, None, 4:6])[:, 0]
        inputs = RewardInputs.trusted(
            command=self._command.copy(), base_lin_vel=obs["v_B"], base_ang_vel=obs["w_B"],
            gravity_base=R[:, 2, :], base_height=base_height, nominal_height=self._nominal_height,
            q=q, q_nominal=self._q_nominal, qd=qd, qd_prev=self._qd_prev,
            tau=pd_torques(self._q_des, q, qd, self._kp, self._kd, self._tau_max),
            q_des=self._q_des, q_des_prev=self._q_des_prev, q_des_prev2=self._q_des_prev2,
            foot_contact=contact, foot_velocity_xy=foot_v, foot_height=obs["foot_height"], swing_time=swing["swing_time"],
            last_swing_duration=swing["last_swing_duration"], first_contact=swing["first_contact"],
            last_swing_apex=swing["last_swing_apex"], dt=self.dt)
        terms = compute_rewards(inputs, self.weights)
        return np.stack([terms[name] for name in REWARD_TERMS], axis=1), base_height
