"""Seeded randomisation of a reference morphology (the paper's robot configurations).

The paper defers the ranges to Rytz et al.; the ranges below are ours, each a
relative (multiplicative) half-width around the reference value unless noted,
and all configurable. With a sampling range SR in (0, 1] every half-width is
scaled by SR (the paper fixes SR = 1 for robots). Link offsets scale their
whole vector (the direction, hence the leg's layout, is kept); right/hind legs
follow by mirroring. Admission (the 2 s standing test) needs a simulator and
lives in `diagrams.admission`.
"""

import dataclasses
from dataclasses import dataclass

import numpy as np

from models.morphology import Morphology


@dataclass(kw_only=True)
class MorphologySamplingConfig:
    """Half-widths of the uniform randomisation around a reference robot."""

    hip_position: float = 0.15
    """HAA position in the base (and the base box x, y with it): x U(1 -+ 0.15)."""
    link_length: float = 0.20
    """HFE, KFE and foot offsets, each vector scaled by U(1 -+ 0.20)."""
    base_mass: float = 0.30
    """Base mass x U(1 -+ 0.30)."""
    link_mass: float = 0.30
    """Hip, thigh and shank masses, each x U(1 -+ 0.30)."""
    base_com: float = 0.03
    """Base COM shift, each axis + U(-0.03, 0.03) m (absolute)."""
    pd_gain: float = 0.20
    """K_p and K_d, one factor each for all joints, x U(1 -+ 0.20)."""
    torque_limit: float = 0.20
    """Torque limits, one factor for all joints, x U(1 -+ 0.20)."""
    foot_radius: float = 0.15
    """Foot sphere radius x U(1 -+ 0.15)."""

    def __post_init__(self):
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            hi = 0.2 if f.name == "base_com" else 0.9
            if not (isinstance(v, (int, float)) and np.isfinite(v) and 0 <= v <= hi):
                raise ValueError(f"{f.name}: half-width must be in [0, {hi}], got {v!r}")


# The factor vector, in draw order (the order is what makes a seed reproduce a robot).
SAMPLING_FACTOR_NAMES = (
    "hip_position",   # HAA position and base box x, y: multiplicative
    "kp",             # K_p of all joints: multiplicative
    "kd",             # K_d of all joints: multiplicative
    "torque_limit",   # tau_max of all joints: multiplicative
    "hfe_offset",     # HFE offset vector length: multiplicative
    "kfe_offset",     # KFE offset vector length: multiplicative
    "foot_offset",    # foot offset vector length: multiplicative
    "base_mass",      # multiplicative
    "hip_mass",       # multiplicative
    "thigh_mass",     # multiplicative
    "shank_mass",     # multiplicative
    "base_com_x",     # additive shift, m
    "base_com_y",     # additive shift, m
    "base_com_z",     # additive shift, m
    "foot_radius",    # multiplicative
)
NUM_SAMPLING_FACTORS = len(SAMPLING_FACTOR_NAMES)
_COM = slice(11, 14)


def _check_sr(sr: float) -> None:
    if not (np.isfinite(sr) and 0 < sr <= 1):
        raise ValueError(f"sr: must be in (0, 1], got {sr!r}")


def _half_widths(c: MorphologySamplingConfig) -> np.ndarray:
    """Half-width of every factor, in SAMPLING_FACTOR_NAMES order."""
    return np.array([c.hip_position, c.pd_gain, c.pd_gain, c.torque_limit, c.link_length, c.link_length,
                     c.link_length, c.base_mass, c.link_mass, c.link_mass, c.link_mass, c.base_com, c.base_com,
                     c.base_com, c.foot_radius])


def identity_factors() -> np.ndarray:
    """The factor vector that reproduces the reference robot (factors 1, COM shift 0)."""
    f = np.ones(NUM_SAMPLING_FACTORS)
    f[_COM] = 0.0
    return f


def sampling_factor_bounds(config: MorphologySamplingConfig | None = None, sr: float = 1.0
                           ) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) of every factor that `draw_sampling_factors` can return at sampling range `sr`."""
    _check_sr(sr)
    hw = sr * _half_widths(MorphologySamplingConfig() if config is None else config)
    center = identity_factors()
    return center - hw, center + hw


def draw_sampling_factors(rng: np.random.Generator, config: MorphologySamplingConfig | None = None,
                          sr: float = 1.0) -> np.ndarray:
    """One factor vector (SAMPLING_FACTOR_NAMES order), drawn in that order from `rng`."""
    _check_sr(sr)
    c = MorphologySamplingConfig() if config is None else config

    # Each call is exactly the draw the original sample_morphology made, in the same order, so a
    # seed gives the same robot as before the refactor (tests/test_sampling.py pins this).
    def factor(half_width: float) -> float:
        return float(rng.uniform(1 - sr * half_width, 1 + sr * half_width))

    head = [factor(c.hip_position), factor(c.pd_gain), factor(c.pd_gain), factor(c.torque_limit),
            factor(c.link_length), factor(c.link_length), factor(c.link_length), factor(c.base_mass),
            factor(c.link_mass), factor(c.link_mass), factor(c.link_mass)]
    com = rng.uniform(-sr * c.base_com, sr * c.base_com, 3)
    return np.array([*head, *com, factor(c.foot_radius)])


def morphology_from_factors(reference: Morphology, factors, name: str | None = None) -> Morphology:
    """`reference` with the factor vector applied (see SAMPLING_FACTOR_NAMES); validates the result."""
    f = np.asarray(factors, dtype=float)
    if f.shape != (NUM_SAMPLING_FACTORS,) or not np.all(np.isfinite(f)):
        raise ValueError(f"factors: expected {NUM_SAMPLING_FACTORS} finite numbers ({', '.join(SAMPLING_FACTOR_NAMES)}),"
                         f" got {factors!r}")
    (s_hip, kp_f, kd_f, tau_f, hfe_f, kfe_f, foot_f, base_m, hip_m, thigh_m, shank_m) = (float(v) for v in f[:11])
    vec = lambda v, s: (np.asarray(v) * s).tolist()
    base_size = np.asarray(reference.base_size) * np.array([s_hip, s_hip, 1.0])
    return dataclasses.replace(
        reference,
        name=name or reference.name,
        hip_position=vec(reference.hip_position, s_hip),
        base_size=base_size.tolist(),
        hfe_offset=vec(reference.hfe_offset, hfe_f),
        kfe_offset=vec(reference.kfe_offset, kfe_f),
        foot_offset=vec(reference.foot_offset, foot_f),
        base_mass=reference.base_mass * base_m,
        hip_mass=reference.hip_mass * hip_m,
        thigh_mass=reference.thigh_mass * thigh_m,
        shank_mass=reference.shank_mass * shank_m,
        base_com=(np.asarray(reference.base_com) + f[_COM]).tolist(),
        kp=vec(reference.kp, kp_f),
        kd=vec(reference.kd, kd_f),
        torque_limit=vec(reference.torque_limit, tau_f),
        foot_radius=reference.foot_radius * float(f[14]),
    )


def sample_morphology(
    reference: Morphology,
    rng: np.random.Generator,
    config: MorphologySamplingConfig | None = None,
    sr: float = 1.0,
    name: str | None = None,
) -> Morphology:
    """One randomised configuration of `reference` (the draw order is fixed for reproducibility)."""
    return morphology_from_factors(reference, draw_sampling_factors(rng, config, sr), name)
