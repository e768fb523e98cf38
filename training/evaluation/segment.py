"""One evaluation segment: a recipe (plain data + seed) in, a result (plain data) out.

Workers receive :class:`SegmentRecipe` objects, never Diagrams or Contexts: each
worker loads the checkpoint (once per process), builds the closed loop of the
recipe's robot and terrain, runs it, and returns a :class:`SegmentResult`.

Disturbances (documented in docs/evaluation.md):

- added base mass / payload: the morphology is rebuilt with ``dataclasses.replace``
  (a payload also moves the base COM and adds its point-mass inertia);
- push perturbation: a *velocity kick* in the Context — every ``push_period``
  (first at ``push_offset``) the base's world-frame horizontal velocity jumps by
  ``push_speed`` m/s in a seeded random direction (an impulse of mass x speed),
  as legged_gym's ``push_robots`` does;
- friction: the terrain's Coulomb friction.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from training.evaluation.criterion import SuccessCriterion, command_intervals, judge_tracking

TERRAINS = ("flat", "stairs", "hilly")
# Component names of the squared-error sums a segment returns (tracking protocol).
ERROR_NAMES = ("v_x", "v_y", "v_yaw", "e_x", "e_y", "e_z")
# The command-tracking components, also summed over the settled samples only (settled_errors).
TRACKING_NAMES = ERROR_NAMES[:3]


@dataclass(kw_only=True)
class SegmentSettings:
    """What every segment of a protocol shares: commands, sensing, the success criterion, physics."""

    range_fraction: float = 1.0
    """Fraction of the training command ranges, in (0, 1]."""
    zero_fraction: float = 0.1
    """Probability of a zero command, in [0, 1]."""
    resample_period: float = 4.0
    """Seconds between commands."""
    heightmap_noise: list = field(default_factory=lambda: [0.02, 0.1])
    """Range [lo, hi] of the per-segment scan noise scale, m."""
    criterion: SuccessCriterion = field(default_factory=SuccessCriterion)
    """The success criterion."""
    check_period: float = 0.02
    """Seconds between monitor checks (and tracking samples)."""
    time_step: float | None = None
    """Physics step, s; None: the step the checkpoint trained at (its config's
    env.simulation.time_step), else SimulationConfig's 5 ms. A gait can depend on the step (the 5 ms
    gaits of benchmarks/time_step_convergence.py do not walk at 1 ms), so a controller is judged in
    the physics it learned in unless a step is asked for."""

    def shared_settings(self) -> dict:
        """These fields, as keyword arguments for a SegmentRecipe."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(SegmentSettings)}


@dataclass(kw_only=True)
class SegmentRecipe(SegmentSettings):
    """Everything a worker needs to run one segment (plain, picklable data)."""

    checkpoint: str
    """Path of the controller checkpoint (its variant is read from it)."""
    robot: str
    """Reference robot name."""
    seed: int
    """Seed of the command stream, the scan noise and the push directions."""
    seconds: float = 20.0
    """Segment duration, s."""
    terrain: str = "flat"
    """Terrain kind: flat, stairs or hilly."""
    terrain_params: dict = field(default_factory=dict)
    """Fields of the terrain's config dataclass (FlatConfig / StairsConfig / HillyConfig)."""
    added_base_mass: float = 0.0
    """Mass added to the base (uniformly, the COM stays), kg."""
    payload_mass: float = 0.0
    """Point-mass payload on top of the base, kg (moves the base COM up)."""
    payload_height: float = 0.15
    """Height of the payload above the base frame origin, m."""
    push_speed: float = 0.0
    """Horizontal velocity kick of each push, m/s (0: no pushes)."""
    push_period: float = 4.0
    """Seconds between pushes."""
    push_offset: float = 2.0
    """Time of the first push, s (mid command interval by default)."""
    labels: dict = field(default_factory=dict)
    """Protocol labels (robot, condition, value, ...) copied to the result."""

    def __post_init__(self):
        if self.time_step is None:
            raise ValueError("time_step: a recipe needs the physics step itself, > 0 s (build_recipes resolves "
                             "a protocol's None to the checkpoint's step), got None")
        for name in ("seconds", "push_period", "resample_period", "check_period", "time_step"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"{name}: must be a finite number > 0, got {v!r}")
        for name in ("added_base_mass", "payload_mass", "push_speed", "push_offset"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ValueError(f"{name}: must be a finite number >= 0, got {v!r}")
        if self.terrain not in TERRAINS:
            raise ValueError(f"terrain: must be one of {TERRAINS}, got {self.terrain!r}")
        if not (isinstance(self.seed, (int, np.integer)) and 0 <= self.seed < 2**53):
            raise ValueError(f"seed: must be an integer in [0, 2**53), got {self.seed!r}")


@dataclass
class SegmentResult:
    """What one segment gave (plain data)."""

    index: int
    labels: dict
    seed: int
    success: bool
    failure: str
    """The monitor's failure ("" when none)."""
    failure_time: float
    tracking_failure: str
    """Why the tracking part failed ("" when it passed or was not judged)."""
    simulated_seconds: float
    samples: int
    squared_errors: dict
    """Sums of squared errors over the samples, keyed by ERROR_NAMES (RMSE = sqrt(sum / samples))."""
    settled_samples: int
    """Samples taken ``criterion.settle_time`` or more after their command interval began."""
    settled_squared_errors: dict
    """Sums of squared command-tracking errors over the settled samples, keyed by TRACKING_NAMES."""
    offset_squared_errors: dict
    """Per command interval, the settled samples' count times their mean error squared, summed over the
    intervals, keyed by TRACKING_NAMES: the part of ``settled_squared_errors`` that a constant offset per
    interval explains (the rest is ripple about that offset, e.g. the gait's sway)."""
    intervals: list
    commands: list


# --- building the world of a recipe ------------------------------------------------------------------
def recipe_morphology(recipe: SegmentRecipe):
    from models.reference_robots import robot_morphology

    m = robot_morphology(recipe.robot)
    if recipe.added_base_mass > 0:
        m = add_base_mass(m, recipe.added_base_mass)
    if recipe.payload_mass > 0:
        m = add_payload(m, recipe.payload_mass, recipe.payload_height)
    return m


def add_base_mass(m, mass: float):
    """`m` with `mass` kg spread over the base like its own mass (COM kept, inertia scaled)."""
    scale = (m.base_mass + mass) / m.base_mass
    inertia = None if m.base_inertia is None else [scale * float(i) for i in m.base_inertia]
    return dataclasses.replace(m, name=f"{m.name}_mass{mass:g}".replace(".", "p"), base_mass=m.base_mass + mass,
                               base_inertia=inertia)


def add_payload(m, mass: float, height: float):
    """`m` with a point-mass payload `height` m above the base frame origin: mass, COM and inertia change."""
    from models.sdf import box_inertia

    base_com = np.asarray(m.base_com, float)
    payload = np.array([0.0, 0.0, float(height)])
    total = m.base_mass + mass
    com = (m.base_mass * base_com + mass * payload) / total
    inertia = box_inertia(m.base_mass, m.base_size) if m.base_inertia is None else np.diag(m.base_inertia)
    # Parallel-axis shifts of both parts to the new COM; the moments are the diagonal of the sum.
    for part_mass, at in ((m.base_mass, base_com), (mass, payload)):
        d = at - com
        inertia = inertia + part_mass * (float(d @ d) * np.eye(3) - np.outer(d, d))
    return dataclasses.replace(m, name=f"{m.name}_payload{mass:g}".replace(".", "p"), base_mass=total,
                               base_com=com.tolist(), base_inertia=np.diag(inertia).tolist())


def recipe_terrain(recipe: SegmentRecipe):
    from models.terrain.base import FlatTerrain
    from models.terrain.hilly import HillyConfig, HillyTerrain
    from models.terrain.stairs import StairsConfig, StairsTerrain

    params = dict(recipe.terrain_params)
    if recipe.terrain == "flat":
        unknown = set(params) - {"friction"}
        if unknown:
            raise ValueError(f"terrain_params: flat terrain takes only friction, got {sorted(unknown)}")
        return FlatTerrain(0.0, params.get("friction", 0.7))
    if recipe.terrain == "stairs":
        return StairsTerrain(StairsConfig(**params))
    return HillyTerrain(HillyConfig(**params))


# --- running -------------------------------------------------------------------------------------------
_NETWORK_CACHE: dict = {}


def _load(checkpoint: str):
    from systems.checkpoint import load_checkpoint

    path = Path(checkpoint)
    key = (str(path.resolve()), path.stat().st_mtime_ns)
    if key not in _NETWORK_CACHE:
        _NETWORK_CACHE.clear()
        networks, _, _ = load_checkpoint(path)
        _NETWORK_CACHE[key] = networks
    return _NETWORK_CACHE[key]


def run_segment(recipe: SegmentRecipe, index: int = 0) -> SegmentResult:
    """Run one segment in this process."""
    from pydrake.systems.analysis import Simulator

    from diagrams.closed_loop import make_closed_loop
    from diagrams.monitor import run_monitored
    from diagrams.simulation import SimulationConfig
    from systems.heightmap_sensor import HeightmapSensorConfig
    from systems.proprioception import quaternion_to_rotation
    from systems.velocity_command_source import CommandRanges

    networks = _load(recipe.checkpoint)
    morphology = recipe_morphology(recipe)
    ranges = CommandRanges(range_fraction=recipe.range_fraction, zero_fraction=recipe.zero_fraction,
                           resample_period=recipe.resample_period)
    sensor = HeightmapSensorConfig(noise_scale_range=list(recipe.heightmap_noise), seed=int(recipe.seed))
    config = SimulationConfig(time_step=recipe.time_step, control_period=max(0.01, recipe.time_step))
    loop = make_closed_loop(morphology, networks, networks.variant_name, recipe_terrain(recipe), config,
                            command_ranges=ranges, sensor_config=sensor, seed=int(recipe.seed))
    diagram, plant, instance = loop.diagram, loop.sim.plant, loop.sim.model_instance
    context = diagram.CreateDefaultContext()
    loop.set_initial_state(context, seed=int(recipe.seed))
    plant_context = plant.GetMyMutableContextFromRoot(context)
    simulator = Simulator(diagram, context)
    simulator.Initialize()

    state_port = diagram.GetOutputPort("robot_state")
    command_port = diagram.GetOutputPort("velocity_command")
    estimate_port = diagram.GetOutputPort("velocity_estimate")
    push_rng = np.random.default_rng([int(recipe.seed), 7])
    push_times = (list(np.arange(recipe.push_offset, recipe.seconds - 1e-9, recipe.push_period))
                  if recipe.push_speed > 0 else [])
    times, commands, velocities, estimates = [], [], [], []
    t0 = context.get_time()

    def on_check(root_context):
        t = root_context.get_time() - t0
        x = state_port.Eval(root_context)
        R_WB = quaternion_to_rotation(x[0:4])
        v_B, w_B = R_WB.T @ x[22:25], R_WB.T @ x[19:22]
        times.append(t)
        commands.append(np.array(command_port.Eval(root_context)))
        velocities.append(np.array([v_B[0], v_B[1], w_B[2]]))
        estimates.append(np.array(estimate_port.Eval(root_context)) - v_B)
        while push_times and t >= push_times[0] - 1e-9:
            push_times.pop(0)
            angle = push_rng.uniform(0.0, 2.0 * np.pi)
            v = plant.GetVelocities(plant_context, instance).copy()
            v[3:5] += recipe.push_speed * np.array([np.cos(angle), np.sin(angle)])
            plant.SetVelocities(plant_context, instance, v)

    stats = run_monitored(loop.sim, simulator, recipe.seconds, check_period=recipe.check_period,
                          stop_on_failure=True, on_check=on_check)
    times_a = np.asarray(times)
    commands_a, velocities_a = np.asarray(commands).reshape(-1, 3), np.asarray(velocities).reshape(-1, 3)
    estimates_a = np.asarray(estimates).reshape(-1, 3)
    if stats.fell:  # samples up to the failure only
        keep = times_a <= stats.failure_time + 1e-9
        times_a, commands_a, velocities_a, estimates_a = (a[keep] for a in (times_a, commands_a, velocities_a,
                                                                             estimates_a))
    tracking_failure, intervals = "", []
    if recipe.criterion.require_tracking:
        tracking_failure, intervals = judge_tracking(times_a, commands_a, velocities_a, recipe.resample_period,
                                                     recipe.criterion)
    errors = np.column_stack([commands_a - velocities_a, estimates_a]) if len(times_a) else np.zeros((0, 6))
    squared = {name: float(np.sum(errors[:, i] ** 2)) for i, name in enumerate(ERROR_NAMES)}
    settled_samples, settled, offset = settled_error_sums(times_a, errors[:, :3], recipe.resample_period,
                                                          recipe.criterion.settle_time)
    distinct = []
    for c in commands_a.tolist():
        if not distinct or distinct[-1] != c:
            distinct.append(c)
    return SegmentResult(
        index=index, labels=dict(recipe.labels), seed=int(recipe.seed),
        success=not stats.fell and not tracking_failure, failure=stats.failure,
        failure_time=float(stats.failure_time), tracking_failure=tracking_failure,
        simulated_seconds=float(stats.simulated_seconds), samples=len(times_a), squared_errors=squared,
        settled_samples=settled_samples, settled_squared_errors=settled, offset_squared_errors=offset,
        intervals=intervals, commands=distinct)


def settled_error_sums(times: np.ndarray, errors: np.ndarray, period: float,
                       settle_time: float) -> tuple[int, dict, dict]:
    """(settled sample count, settled squared-error sums, per-interval offset sums) of tracking `errors`.

    `times` (N,) from the segment start, `errors` (N, 3) command minus base velocity. A sample is settled
    when it lies ``settle_time`` or more after the start of its command interval (intervals of `period`
    s, as the success criterion counts them), so these sums leave out the step response to each new
    command. Over the settled samples, sum e^2 = sum_k n_k mean_k^2 + sum_k sum_i (e_i - mean_k)^2: the
    first part is the offset a whole interval keeps, the second the ripple about it.
    """
    errors = np.asarray(errors, float).reshape(-1, 3)
    index, mask = command_intervals(times, period, settle_time)
    settled = {name: float(np.sum(errors[mask, i] ** 2)) for i, name in enumerate(TRACKING_NAMES)}
    offset = np.zeros(3)
    for k in np.unique(index[mask]):
        part = errors[mask & (index == k)]
        offset += len(part) * part.mean(axis=0) ** 2
    return int(mask.sum()), settled, {name: float(v) for name, v in zip(TRACKING_NAMES, offset)}


def _init_worker() -> None:
    # BLAS threads come from the inherited environment (training/processes.py); torch's can still be set.
    import torch

    torch.set_num_threads(1)
