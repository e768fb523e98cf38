"""One training environment: a TrainingLoop Diagram (plant + controller + reward) and its Simulator.

A slot owns one built *world* — a sampled morphology on a sampled terrain —
and runs episodes on it. Building a world costs 0.01-0.2 s (3 s for hills),
an episode reset 0.2 ms, so a slot keeps its world for ``rebuild_period_s`` of
simulated time (the paper's N_traj: configurations are resampled "after
N_traj seconds of simulator rollouts") and only then, at the next episode
boundary, builds the next configuration the curricula drew. Episode resets in
between respawn the robot with fresh command, scan-noise and action-noise
streams.

Per control step the slot reports what PPO and the curricula need: the
observations the action was taken from (o^a, o^v, o^H), the action, the
reward terms of the transition, and whether the episode ended by failure
(early termination) or time-out. A Drake failure inside ``AdvanceTo`` (a solver
that does not converge, a NaN state) ends the episode as a failure without
penalty, is counted, and forces a rebuild.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import Simulator

from diagrams.controller import set_controller_weights
from diagrams.monitor import FALL_HEIGHT_FRACTION, MAX_TILT_DEG
from diagrams.training_loop import make_training_loop
from models.kinematics import nominal_standing_height
from systems.contacts import ContactSummary, summarize_contacts
from systems.proprioception import quaternion_to_rotation
from systems.reward_terms import REWARD_TERMS


@dataclass
class World:
    """What a slot was built from (the curricula's ids travel with it for the tracking scores)."""

    robot: str
    robot_config_id: int
    morphology: object
    terrain_kind: str
    terrain_config_id: int
    terrain: object


@dataclass
class StepOutcome:
    actor_observation: np.ndarray
    action: np.ndarray
    reward_terms: np.ndarray
    terminated: bool
    timed_out: bool
    failed: bool  # a simulation failure (counted separately; no penalty)
    command: np.ndarray
    base_lin_vel: np.ndarray  # base frame
    base_yaw_rate: float
    termination_cause: str = ""  # on early termination: TERMINATION_CAUSES[...], else ""


TERMINATION_CAUSES = ("self_collision", "non_foot_ground", "base_low", "base_tilt")
"""Why an episode terminated early, as logged per episode (``episode/terminated_by/<cause>``). The
last two end episodes only with ``env.terminate_on_posture`` (posture_causes)."""

def posture_causes(base_height, cos_tilt, nominal_height, min_height: float = FALL_HEIGHT_FRACTION) -> np.ndarray:
    """The posture-termination cause of each robot ("base_low", "base_tilt" or ""), by the
    evaluations' fall rule (diagrams/monitor.check_posture): the base below `min_height` (the
    evaluations: half) of its nominal standing height or tilted over MAX_TILT_DEG. `base_height` is
    the base above the terrain under it (the reward's, and the monitor's); `cos_tilt` is the cosine
    of the angle between the base and world z axes."""
    base_height, cos_tilt, nominal_height = np.broadcast_arrays(
        *(np.asarray(a, float) for a in (base_height, cos_tilt, nominal_height)))
    low = base_height < min_height * nominal_height
    tilted = cos_tilt < np.cos(np.radians(MAX_TILT_DEG))
    return np.where(low, "base_low", np.where(tilted, "base_tilt", ""))


def termination_cause(summary: ContactSummary) -> str:
    """The logged cause of an early termination; a self-collision wins when both happen at once
    (it is the one that points at the model rather than the policy)."""
    if summary.self_collision:
        return "self_collision"
    return "non_foot_ground" if summary.non_foot_ground else ""


class EnvSlot:
    def __init__(self, env_config, reward_weights, networks, variant: str, noise_correlation: float = 0.0):
        self.config = env_config
        self.noise_correlation = noise_correlation
        self.reward_weights = reward_weights
        self.networks = networks
        self.variant = variant
        self.dt = env_config.simulation.control_period
        self.max_episode_steps = round(env_config.episode_length_s / self.dt)
        self.world: World | None = None
        self.loop = None
        self.simulator = None
        self.seconds_since_build = 0.0
        self.episode_steps = 0  # control steps since the reset; the Simulator advances on the exact grid k * dt
        self.builds = 0
        self.failures = 0
        self._ports = {}
        self._num_terms = len(REWARD_TERMS)

    @property
    def needs_rebuild(self) -> bool:
        return self.loop is None or self.seconds_since_build >= self.config.rebuild_period_s

    def build(self, world: World, seed: int) -> None:
        """Build the Diagram of `world` with the current networks (its Policy in stochastic mode)."""
        self.world = world
        self.loop = make_training_loop(world.morphology, self.networks, self.variant, world.terrain,
                                       self.config.simulation, self.config.commands,
                                       sensor_config=self.config.heightmap_sensor(), reward_weights=self.reward_weights,
                                       seed=seed, joint_controller=self.config.joint_controller,
                                       noise_correlation=self.noise_correlation)
        self.simulator = Simulator(self.loop.diagram)
        d = self.loop.diagram
        self._ports = {name: d.GetOutputPort(name) for name in (
            "critic_observation", "observation_history", "actor_observation", "action", "reward_terms",
            "termination", "robot_state", "velocity_command")}
        self._nominal_height = nominal_standing_height(world.morphology)
        self.seconds_since_build = 0.0
        self.builds += 1

    def set_weights(self, networks) -> None:
        """Load new weights into this slot's Context (no rebuild)."""
        self.networks = networks
        if self.loop is not None:
            set_controller_weights(self.loop.closed_loop.controller, self.simulator.get_mutable_context(), networks)

    def reset(self, seed: int) -> None:
        """Start an episode: default state, spawn, new streams from `seed`, time 0."""
        context = self.simulator.get_mutable_context()
        context.SetTime(0.0)
        self.loop.set_initial_state(context, seed)
        self.simulator.Initialize()
        self.episode_steps = 0

    def observe(self) -> tuple[np.ndarray, np.ndarray]:
        """(o^v, o^H) now: what the next policy tick sees."""
        context = self.simulator.get_context()
        return (self._ports["critic_observation"].Eval(context).copy(),
                self._ports["observation_history"].Eval(context).copy())

    def step(self) -> StepOutcome:
        """Advance one control period: the Policy ticks at its start and acts over it."""
        context = self.simulator.get_mutable_context()
        failed = False
        try:
            # k * dt, not time + dt: accumulated rounding would move the boundary off the controller's
            # event grid, and a step would then process zero or two controller ticks.
            self.simulator.AdvanceTo((self.episode_steps + 1) * self.dt)
            x = self._ports["robot_state"].Eval(context)
            failed = not np.all(np.isfinite(x))
        except RuntimeError:
            failed = True
        self.episode_steps += 1
        self.seconds_since_build += self.dt
        # The Policy's outputs are its discrete state, written at the tick that opened this step:
        # valid even when the physics of the step failed.
        actor_observation = self._ports["actor_observation"].Eval(context).copy()
        action = self._ports["action"].Eval(context).copy()
        command = self._ports["velocity_command"].Eval(context).copy()
        if failed:
            self.failures += 1
            self.seconds_since_build = np.inf  # never reuse a world whose simulation broke
            return StepOutcome(actor_observation, action, np.zeros(self._num_terms), True, False, True, command,
                               np.zeros(3), 0.0)
        R_WB = quaternion_to_rotation(x[0:4])
        terminated = bool(self._ports["termination"].Eval(context)[0] > 0.5)
        cause = self._termination_cause(context) if terminated else ""
        if not terminated and self.config.terminate_on_posture:
            cause = str(posture_causes(x[6] - float(self.world.terrain.height(x[4:6].reshape(1, 2))[0]),
                                       R_WB[2, 2], self._nominal_height, self.config.posture_min_height)[()])
            terminated = bool(cause)
        return StepOutcome(
            actor_observation=actor_observation, action=action,
            reward_terms=self._ports["reward_terms"].Eval(context).copy(),
            terminated=terminated,
            timed_out=(not terminated) and self.episode_steps >= self.max_episode_steps,
            failed=False, command=command,
            base_lin_vel=R_WB.T @ x[22:25],
            base_yaw_rate=float((R_WB.T @ x[19:22])[2]),
            termination_cause=cause)

    def _termination_cause(self, context) -> str:
        # Only on the terminating step: the contact results are cached (the reward read them).
        sim = self.loop.closed_loop.sim
        plant_context = sim.plant.GetMyContextFromRoot(context)
        return termination_cause(summarize_contacts(
            sim.plant.get_contact_results_output_port().Eval(plant_context), sim.indices))
