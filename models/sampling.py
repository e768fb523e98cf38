"""Seeded randomisation of a reference morphology (the paper's robot configurations).

The paper defers the ranges to Rytz et al.; the ranges below are ours, each a
relative (multiplicative) half-width around the reference value unless noted,
and all configurable. With a sampling range SR in (0, 1] every half-width is
scaled by SR (the paper fixes SR = 1 for robots). Link offsets scale their
whole vector (the direction, hence the leg's layout, is kept); right/hind legs
follow by mirroring. Admission (the 2 s standing test) needs a simulator and
lives in `diagrams.admission`.
"""

from __future__ import annotations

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


def sample_morphology(
    reference: Morphology,
    rng: np.random.Generator,
    config: MorphologySamplingConfig | None = None,
    sr: float = 1.0,
    name: str | None = None,
) -> Morphology:
    """One randomised configuration of `reference` (the draw order is fixed for reproducibility)."""
    if not (np.isfinite(sr) and 0 < sr <= 1):
        raise ValueError(f"sr: must be in (0, 1], got {sr!r}")
    c = MorphologySamplingConfig() if config is None else config

    def factor(half_width: float) -> float:
        return float(rng.uniform(1 - sr * half_width, 1 + sr * half_width))

    s_hip = factor(c.hip_position)
    vec = lambda v, s: (np.asarray(v) * s).tolist()
    base_size = np.asarray(reference.base_size) * np.array([s_hip, s_hip, 1.0])
    kp_f, kd_f, tau_f = factor(c.pd_gain), factor(c.pd_gain), factor(c.torque_limit)
    return dataclasses.replace(
        reference,
        name=name or reference.name,
        hip_position=vec(reference.hip_position, s_hip),
        base_size=base_size.tolist(),
        hfe_offset=vec(reference.hfe_offset, factor(c.link_length)),
        kfe_offset=vec(reference.kfe_offset, factor(c.link_length)),
        foot_offset=vec(reference.foot_offset, factor(c.link_length)),
        base_mass=reference.base_mass * factor(c.base_mass),
        hip_mass=reference.hip_mass * factor(c.link_mass),
        thigh_mass=reference.thigh_mass * factor(c.link_mass),
        shank_mass=reference.shank_mass * factor(c.link_mass),
        base_com=(np.asarray(reference.base_com) + rng.uniform(-sr * c.base_com, sr * c.base_com, 3)).tolist(),
        base_inertia=None if reference.base_inertia is None else reference.base_inertia,
        kp=vec(reference.kp, kp_f),
        kd=vec(reference.kd, kd_f),
        torque_limit=vec(reference.torque_limit, tau_f),
        foot_radius=reference.foot_radius * factor(c.foot_radius),
    )
