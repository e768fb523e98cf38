"""Seeded randomisation of a reference morphology (the paper's robot configurations).

The paper defers the ranges to Rytz et al.; the ranges below are ours, each a
relative (multiplicative) half-width around the reference value unless noted,
and all configurable. With a sampling range SR in (0, 1] every half-width is
scaled by SR (the paper fixes SR = 1 for robots). Link offsets scale their
whole vector (the direction, hence the leg's layout, is kept); right/hind legs
follow by mirroring. Admission (the 2 s standing test) needs a simulator and
lives in `diagrams.admission`.

The stand pose q^n (ours, off by default): the actor reads q^n and every action
is an offset from it, and with the paper's ranges training sees only the four
references' poses, so a robot that stands otherwise (Laikago's hind thighs at
0.67 rad against 1.0-1.2) is outside what the policy knows (docs/training.md,
"Why the unseen Laikago falls"). ``nominal_hfe`` / ``nominal_kfe`` shift the
stand pose's thigh and knee angles, front and hind pairs independently. While
both are 0 the factor vector keeps its 15 entries and every seed draws what it
drew before they existed; above 0 the four shifts follow the 15 (19 entries).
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
    nominal_hfe: float = 0.0
    """Stand-pose thigh (HFE) angles + U(-x, x) rad, one shift for the front pair and one for the hind
    pair (absolute; ours, not the paper's: 0 = the reference's pose)."""
    nominal_kfe: float = 0.0
    """Stand-pose knee (KFE) angles + U(-x, x) rad, front and hind pairs as nominal_hfe."""

    def __post_init__(self):
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            hi = 0.2 if f.name == "base_com" else 0.5 if f.name.startswith("nominal_") else 0.9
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
# Additive stand-pose shifts, rad, after the 15 when MorphologySamplingConfig randomises the pose.
POSE_FACTOR_NAMES = ("nominal_hfe_front", "nominal_hfe_hind", "nominal_kfe_front", "nominal_kfe_hind")


def samples_pose(config: MorphologySamplingConfig | None) -> bool:
    """Whether `config` randomises the stand pose (its factor vectors then carry POSE_FACTOR_NAMES)."""
    return config is not None and (config.nominal_hfe > 0 or config.nominal_kfe > 0)


def sampling_factor_names(config: MorphologySamplingConfig | None = None) -> tuple[str, ...]:
    """The names of `config`'s factor vector entries, in draw order."""
    return SAMPLING_FACTOR_NAMES + (POSE_FACTOR_NAMES if samples_pose(config) else ())


def _check_sr(sr: float) -> None:
    if not (np.isfinite(sr) and 0 < sr <= 1):
        raise ValueError(f"sr: must be in (0, 1], got {sr!r}")


def _half_widths(c: MorphologySamplingConfig) -> np.ndarray:
    """Half-width of every factor, in sampling_factor_names(c) order."""
    pose = [c.nominal_hfe, c.nominal_hfe, c.nominal_kfe, c.nominal_kfe] if samples_pose(c) else []
    return np.array([c.hip_position, c.pd_gain, c.pd_gain, c.torque_limit, c.link_length, c.link_length,
                     c.link_length, c.base_mass, c.link_mass, c.link_mass, c.link_mass, c.base_com, c.base_com,
                     c.base_com, c.foot_radius, *pose])


def identity_factors(config: MorphologySamplingConfig | None = None) -> np.ndarray:
    """The factor vector (of `config`'s length) that reproduces the reference robot (factors 1, COM
    and pose shifts 0)."""
    f = np.ones(len(sampling_factor_names(config)))
    f[_COM] = 0.0
    f[NUM_SAMPLING_FACTORS:] = 0.0
    return f


def sampling_factor_bounds(config: MorphologySamplingConfig | None = None, sr: float = 1.0
                           ) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) of every factor that `draw_sampling_factors` can return at sampling range `sr`."""
    _check_sr(sr)
    hw = sr * _half_widths(MorphologySamplingConfig() if config is None else config)
    center = identity_factors(config)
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
    foot = factor(c.foot_radius)
    pose = []
    if samples_pose(c):  # drawn only then, after the 15: a pose-free config's seeds draw as before
        pose = [float(rng.uniform(-sr * w, sr * w)) for w in (c.nominal_hfe, c.nominal_hfe, c.nominal_kfe,
                                                                c.nominal_kfe)]
    return np.array([*head, *com, foot, *pose])


def morphology_from_factors(reference: Morphology, factors, name: str | None = None) -> Morphology:
    """`reference` with the factor vector applied (SAMPLING_FACTOR_NAMES, then optionally
    POSE_FACTOR_NAMES); validates the result."""
    f = np.asarray(factors, dtype=float)
    sizes = (NUM_SAMPLING_FACTORS, NUM_SAMPLING_FACTORS + len(POSE_FACTOR_NAMES))
    if f.ndim != 1 or f.shape[0] not in sizes or not np.all(np.isfinite(f)):
        raise ValueError(f"factors: expected {sizes[0]} finite numbers ({', '.join(SAMPLING_FACTOR_NAMES)}), or "
                         f"{sizes[1]} with {', '.join(POSE_FACTOR_NAMES)}, got {factors!r}")
    nominal_q = np.asarray(reference.nominal_q, dtype=float).copy()
    if f.shape[0] == sizes[1]:
        hfe_front, hfe_hind, kfe_front, kfe_hind = f[NUM_SAMPLING_FACTORS:]
        nominal_q[1::3] += [hfe_front, hfe_front, hfe_hind, hfe_hind]  # legs LF, RF, LH, RH
        nominal_q[2::3] += [kfe_front, kfe_front, kfe_hind, kfe_hind]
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
        nominal_q=nominal_q.tolist(),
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
