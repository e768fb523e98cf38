"""The paper's evaluation protocols as lists of segment recipes, and their aggregation.

- ``success``: SR* over ``segments`` segments of ``segment_seconds`` with random
  commands resampled every 4 s over ``range_fraction`` of the training ranges.
- ``sweep``: SR* on flat ground over added base mass, push speed and friction,
  each swept alone with the others nominal (80 % command range, 10 cm scan noise).
- ``stairs``: SR* over a grid of max height x step size of a 5-step stair.
- ``tracking``: RMSE of v_x, v_y, v_yaw against the command and of the
  estimator's e_x, e_y, e_z, on flat and rough (hilly) terrain, with and without
  a 6 kg top-heavy payload; 15 segments of 20 s = the paper's 5 minutes.

Segment j of every condition uses the same seed (common random numbers): every
robot and every sweep value meets the same command streams, so differences
between conditions are not sampling noise of the commands.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from training.evaluation.criterion import SuccessCriterion
from training.evaluation.metrics import summarize
from training.evaluation.segment import SegmentRecipe, SegmentSettings

PROTOCOLS = ("success", "sweep", "stairs", "tracking")
SWEEP_PARAMETERS = ("mass", "push", "friction")
TRACKING_TERRAINS = ("flat", "rough")
DEFAULT_ROBOTS = {"success": ("a1", "laikago", "anymal_c"), "sweep": ("a1", "laikago", "anymal_c"),
                  "stairs": ("anymal_c",), "tracking": ("anymal_c",)}


def _positive(name, v):
    if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
        raise ValueError(f"{name}: must be a finite number > 0, got {v!r}")


def _values(name, values, lo, hi):
    values = list(values)
    if not values:
        raise ValueError(f"{name}: needs at least one value")
    for v in values:
        if not (isinstance(v, (int, float)) and math.isfinite(v) and lo <= v <= hi):
            raise ValueError(f"{name}: every value must be in [{lo}, {hi}], got {v!r}")


@dataclass(kw_only=True)
class ProtocolConfig(SegmentSettings):
    """What every protocol shares: segments and seeds, plus the SegmentSettings (commands, sensing,
    the success criterion, physics) every segment recipe inherits."""

    segments: int = 100
    """Segments per condition (robot x parameter value), >= 1."""
    segment_seconds: float = 20.0
    """Duration of one segment, s (> 0)."""
    seed: int = 0
    """Base seed: segment j uses a seed derived from (seed, j)."""

    def __post_init__(self):
        if not (isinstance(self.segments, int) and self.segments >= 1):
            raise ValueError(f"segments: must be an integer >= 1, got {self.segments!r}")
        for name in ("segment_seconds", "resample_period", "check_period"):
            _positive(name, getattr(self, name))
        if self.time_step is not None:
            _positive("time_step", self.time_step)
        if not (0 < self.range_fraction <= 1):
            raise ValueError(f"range_fraction: must be in (0, 1], got {self.range_fraction!r}")
        if not (0 <= self.zero_fraction <= 1):
            raise ValueError(f"zero_fraction: must be in [0, 1], got {self.zero_fraction!r}")
        lo, hi = self.heightmap_noise
        if not (0 <= lo <= hi <= 0.5):
            raise ValueError(f"heightmap_noise: must satisfy 0 <= lo <= hi <= 0.5 m, got {self.heightmap_noise!r}")
        if not (isinstance(self.seed, int) and 0 <= self.seed < 2**32):
            raise ValueError(f"seed: must be an integer in [0, 2**32), got {self.seed!r}")
        if isinstance(self.criterion, dict):
            self.criterion = SuccessCriterion(**self.criterion)


@dataclass(kw_only=True)
class SuccessConfig(ProtocolConfig):
    """SR* over the full training command range."""


@dataclass(kw_only=True)
class SweepConfig(ProtocolConfig):
    """Robustness sweeps on flat ground (the paper's robustness figure)."""

    range_fraction: float = 0.8
    """Fraction of the training command ranges (the paper's sweeps: 80 %)."""
    heightmap_noise: list = field(default_factory=lambda: [0.1, 0.1])
    """Scan noise scale range, m (the paper's figure: PPAL with 10 cm scan noise)."""
    parameters: list = field(default_factory=lambda: list(SWEEP_PARAMETERS))
    """Which sweeps to run: any of mass, push, friction."""
    added_mass_fractions: list = field(default_factory=lambda: [0.0, 0.25, 0.5, 0.75, 1.0])
    """Mass added to the base as a fraction of the robot's own base mass, each in [0, 3]."""
    push_speeds: list = field(default_factory=lambda: [0.0, 0.5, 1.0, 1.5, 2.0])
    """Velocity kick of the pushes, m/s, each in [0, 5]."""
    push_period: float = 4.0
    """Seconds between pushes (first at half a period)."""
    frictions: list = field(default_factory=lambda: [0.1, 0.25, 0.5, 0.7, 1.0, 1.5])
    """Ground friction coefficients, each in [0.05, 2]."""
    nominal_friction: float = 0.7
    """Friction of the mass and push sweeps (the terrain table's nominal)."""

    def __post_init__(self):
        super().__post_init__()
        for p in self.parameters:
            if p not in SWEEP_PARAMETERS:
                raise ValueError(f"parameters: each must be one of {SWEEP_PARAMETERS}, got {p!r}")
        _values("added_mass_fractions", self.added_mass_fractions, 0.0, 3.0)
        _values("push_speeds", self.push_speeds, 0.0, 5.0)
        _values("frictions", self.frictions, 0.05, 2.0)
        _positive("push_period", self.push_period)
        _values("nominal_friction", [self.nominal_friction], 0.05, 2.0)


@dataclass(kw_only=True)
class StairsGridConfig(ProtocolConfig):
    """SR* over a stair grid: the robot starts on the top platform of a 5-step pyramid."""

    max_heights: list = field(default_factory=lambda: [0.1, 0.2, 0.3, 0.4, 0.5])
    """Stair max heights (top platform above the ground), m, each in [0.01, 1.5]."""
    step_sizes: list = field(default_factory=lambda: [0.1, 0.2, 0.3, 0.4, 0.5])
    """Tread lengths, m, each in [0.01, 0.5]."""
    num_steps: int = 5
    """Steps of the stair, in [1, 20]."""
    friction: float = 0.7
    """Stair friction."""

    def __post_init__(self):
        super().__post_init__()
        _values("max_heights", self.max_heights, 0.01, 1.5)
        _values("step_sizes", self.step_sizes, 0.01, 0.5)
        if not (isinstance(self.num_steps, int) and 1 <= self.num_steps <= 20):
            raise ValueError(f"num_steps: must be an integer in [1, 20], got {self.num_steps!r}")
        _values("friction", [self.friction], 0.1, 1.5)


@dataclass(kw_only=True)
class TrackingConfig(ProtocolConfig):
    """Tracking and estimation RMSE (the paper's two hardware tables)."""

    segments: int = 15
    """Segments per condition: 15 x 20 s = the paper's 5-minute run (a fall ends a segment)."""
    terrains: list = field(default_factory=lambda: list(TRACKING_TERRAINS))
    """Terrains: flat and/or rough (hilly)."""
    rough_sr: float = 0.3
    """Sampling range of the rough (hilly) terrain, in (0, 1]; a new hill field per segment."""
    payloads: list = field(default_factory=lambda: [0.0, 6.0])
    """Payload masses, kg (the paper: none and a 6 kg top-heavy payload), each in [0, 50]."""
    payload_height: float = 0.15
    """Height of the payload above the base frame origin, m (top-heavy), in [0, 1]."""

    def __post_init__(self):
        super().__post_init__()
        for t in self.terrains:
            if t not in TRACKING_TERRAINS:
                raise ValueError(f"terrains: each must be one of {TRACKING_TERRAINS}, got {t!r}")
        if not self.terrains:
            raise ValueError("terrains: needs at least one terrain")
        if not (0 < self.rough_sr <= 1):
            raise ValueError(f"rough_sr: must be in (0, 1], got {self.rough_sr!r}")
        _values("payloads", self.payloads, 0.0, 50.0)
        _values("payload_height", [self.payload_height], 0.0, 1.0)


CONFIG_TYPES = {"success": SuccessConfig, "sweep": SweepConfig, "stairs": StairsGridConfig,
                "tracking": TrackingConfig}


def protocol_config(protocol: str, **overrides) -> ProtocolConfig:
    """The default config of `protocol` with `overrides` (field names) applied."""
    if protocol not in PROTOCOLS:
        raise ValueError(f"protocol: must be one of {PROTOCOLS}, got {protocol!r}")
    cls = CONFIG_TYPES[protocol]
    known = {f.name for f in dataclasses.fields(cls)}
    unknown = set(overrides) - known
    if unknown:
        raise ValueError(f"{protocol} config: unknown fields {sorted(unknown)}; known: {sorted(known)}")
    return cls(**overrides)


def segment_seed(base_seed: int, segment: int) -> int:
    """The seed of segment `segment` (shared by every condition: common random numbers)."""
    return int(np.random.SeedSequence([int(base_seed), 0xE7A1, int(segment)]).generate_state(1, np.uint32)[0])


def _check_robots(robots) -> list[str]:
    """Reference robot names (lowercased) and morphology YAML files (loaded once here, so a bad file
    is refused before any worker starts)."""
    from models.reference_robots import REFERENCE_ROBOTS, is_morphology_file, robot_morphology

    names = (r.strip() for r in robots)
    robots = [n if is_morphology_file(n) else n.lower() for n in names if n]
    if not robots:
        raise ValueError("robots: needs at least one robot")
    for r in robots:
        if is_morphology_file(r):
            robot_morphology(r)
        elif r not in REFERENCE_ROBOTS:
            raise ValueError(f"robots: unknown robot {r!r}; known robots: {', '.join(REFERENCE_ROBOTS)}, "
                             "or a morphology YAML file")
    return robots


def with_checkpoint_time_step(config: ProtocolConfig, checkpoint) -> ProtocolConfig:
    """`config` with its time_step resolved: as given, else the step `checkpoint` trained at, else
    SimulationConfig's default (a checkpoint saved outside a training run records none)."""
    if config.time_step is not None:
        return config
    from diagrams.default_controller import trained_time_step

    return dataclasses.replace(config, time_step=trained_time_step(checkpoint))


def build_recipes(protocol: str, config: ProtocolConfig, checkpoint: str, robots) -> list[SegmentRecipe]:
    """Every segment recipe of `protocol` for `robots`, in a fixed order (a time_step of None
    resolved by :func:`with_checkpoint_time_step`)."""
    if not isinstance(config, CONFIG_TYPES.get(protocol, type(None))):
        raise ValueError(f"config: {protocol} needs a {CONFIG_TYPES[protocol].__name__}, got {type(config).__name__}")
    config = with_checkpoint_time_step(config, checkpoint)
    robots = _check_robots(robots)
    common = dict(checkpoint=str(checkpoint), seconds=config.segment_seconds, **config.shared_settings())
    common["heightmap_noise"] = list(config.heightmap_noise)
    recipes = []

    def add(robot, labels, **kwargs):
        for j in range(config.segments):
            recipes.append(SegmentRecipe(robot=robot, seed=segment_seed(config.seed, j),
                                         labels={"robot": robot, **labels, "segment": j}, **common, **kwargs))

    for robot in robots:
        if protocol == "success":
            add(robot, {})
        elif protocol == "sweep":
            from models.reference_robots import robot_morphology

            base_mass = robot_morphology(robot).base_mass
            flat = {"friction": config.nominal_friction}
            for p in config.parameters:
                if p == "mass":
                    for f in config.added_mass_fractions:
                        add(robot, {"parameter": "mass", "value": float(f)}, terrain_params=flat,
                            added_base_mass=float(f) * base_mass)
                elif p == "push":
                    for v in config.push_speeds:
                        add(robot, {"parameter": "push", "value": float(v)}, terrain_params=flat,
                            push_speed=float(v), push_period=config.push_period,
                            push_offset=config.push_period / 2)
                else:
                    for mu in config.frictions:
                        add(robot, {"parameter": "friction", "value": float(mu)},
                            terrain_params={"friction": float(mu)})
        elif protocol == "stairs":
            for h in config.max_heights:
                for s in config.step_sizes:
                    add(robot, {"max_height": float(h), "step_size": float(s)}, terrain="stairs",
                        terrain_params={"max_height": float(h), "step_size": float(s),
                                        "num_steps": float(config.num_steps), "friction": config.friction})
        else:
            for terrain in config.terrains:
                for payload in config.payloads:
                    labels = {"terrain": terrain, "payload": float(payload)}
                    if terrain == "flat":
                        add(robot, labels, payload_mass=float(payload), payload_height=config.payload_height)
                        continue
                    for j in range(config.segments):  # a new hill field per segment, same for every payload
                        seed = segment_seed(config.seed, j)
                        hills = _hilly_params(config.rough_sr, seed)
                        recipes.append(SegmentRecipe(robot=robot, seed=seed, terrain="hilly", terrain_params=hills,
                                                     payload_mass=float(payload),
                                                     payload_height=config.payload_height,
                                                     labels={"robot": robot, **labels, "segment": j}, **common))
    return recipes


def _hilly_params(sr: float, seed: int) -> dict:
    from models.terrain.factory import sample_terrain_config

    return dataclasses.asdict(sample_terrain_config("hilly", sr, np.random.default_rng([seed, 11])))


GROUP_KEYS = {"success": ("robot",), "sweep": ("robot", "parameter", "value"),
              "stairs": ("robot", "max_height", "step_size"), "tracking": ("robot", "terrain", "payload")}


def aggregate(protocol: str, results) -> list[dict]:
    """One row per condition (robot x parameter value ...), in first-seen order."""
    keys = GROUP_KEYS[protocol]
    groups: dict[tuple, list] = {}
    for r in results:
        groups.setdefault(tuple(r.labels[k] for k in keys), []).append(r)
    return [{**dict(zip(keys, key)), **summarize(group)} for key, group in groups.items()]
