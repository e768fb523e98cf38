"""Advance a simulation while watching for falls and forbidden contacts."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from models.kinematics import nominal_standing_height
from systems.contacts import summarize_contacts


@dataclass(frozen=True)
class RunStats:
    """What happened during a monitored run. Heights are of the base above the ground under it."""

    failure: str  # "" when nothing failed, else the first failure
    failure_time: float  # s, nan when nothing failed
    simulated_seconds: float
    wall_seconds: float
    final_base_height: float
    nominal_height: float
    min_base_height: float
    max_tilt_deg: float

    @property
    def fell(self) -> bool:
        return bool(self.failure)

    @property
    def real_time_factor(self) -> float:
        return self.simulated_seconds / self.wall_seconds if self.wall_seconds > 0 else float("inf")


def tilt_deg(quat_wxyz: np.ndarray) -> float:
    """Angle between the base z axis and the world z axis, degrees."""
    _, x, y, _ = quat_wxyz / np.linalg.norm(quat_wxyz)
    return float(np.degrees(np.arccos(np.clip(1.0 - 2.0 * (x * x + y * y), -1.0, 1.0))))


FALL_HEIGHT_FRACTION = 0.5
"""A base below this fraction of its nominal standing height has fallen (training's
``env.terminate_on_posture`` shares the line by default)."""
MAX_TILT_DEG = 30.0
"""A base tilted further than this, degrees, has fallen."""


def check_posture(state: np.ndarray, ground: float, nominal: float, max_tilt: float = MAX_TILT_DEG) -> str:
    """The first posture failure of a robot state (37), or ""."""
    if not np.all(np.isfinite(state)):
        return "non-finite state"
    if state[6] - ground < FALL_HEIGHT_FRACTION * nominal:
        return "base dropped below half its nominal height"
    if tilt_deg(state[:4]) > max_tilt:
        return f"base tilted over {max_tilt:g} degrees"
    return ""


def _ground_under(terrain, state: np.ndarray) -> float:
    """Terrain height under the base (the spawn's while the state is not finite)."""
    if not np.all(np.isfinite(state[4:6])):
        return terrain.spawn_height()
    return float(terrain.height(np.asarray(state[4:6], dtype=float).reshape(1, 2))[0])


def run_monitored(sim, simulator, seconds: float, check_period: float = 0.05, stop_on_failure: bool = True,
                  on_check=None) -> RunStats:
    """Advance `simulator` (built on `sim.diagram`) by `seconds`, checking every `check_period`.

    Failures: non-finite state, non-foot ground contact, self-collision, base
    below half its nominal height above the ground under it, tilt over 30 degrees. `on_check(context)` is
    called at every check (e.g. to accumulate tracking errors).
    """
    context = simulator.get_context()
    sim_context = sim.diagram.GetMyContextFromRoot(context)  # sim.diagram may sit inside a closed loop
    state_port = sim.diagram.GetOutputPort("robot_state")
    contacts_port = sim.diagram.GetOutputPort("contact_results")
    terrain = sim.terrain
    nominal = nominal_standing_height(sim.morphology)
    t0 = context.get_time()
    failure, failure_time = "", float("nan")
    min_h, max_tilt = np.inf, 0.0
    start = time.perf_counter()
    t, k = t0, 0
    while t < t0 + seconds - 1e-9:
        # t0 + k * period, not t + period: a sum of periods drifts off the grid (4.9999999 instead
        # of 5), and a check meant for a command change would read the command before it.
        k += 1
        t = min(t0 + seconds, t0 + k * check_period)
        simulator.AdvanceTo(t)
        x = state_port.Eval(sim_context)
        if on_check is not None:
            on_check(context)
        # The ground under the base, not at the spawn: off a stair pyramid's top platform the ground is
        # lower by up to the pyramid's height, and measured from the spawn a robot standing at the
        # bottom of a 0.3 m pyramid is "below half its nominal height".
        ground = _ground_under(terrain, x)
        if np.all(np.isfinite(x)):
            min_h, max_tilt = min(min_h, float(x[6] - ground)), max(max_tilt, tilt_deg(x[:4]))
        problem = check_posture(x, ground, nominal)
        if not problem:
            summary = summarize_contacts(contacts_port.Eval(sim_context), sim.indices)
            problem = ("non-foot ground contact" if summary.non_foot_ground
                       else "self-collision" if summary.self_collision else "")
        if problem and not failure:
            failure, failure_time = problem, t - t0
            if stop_on_failure:
                break
    wall = time.perf_counter() - start
    x = state_port.Eval(sim_context)
    final_height = float(x[6] - _ground_under(terrain, x))
    return RunStats(failure, failure_time, context.get_time() - t0, wall, final_height, nominal, float(min_h), max_tilt)
