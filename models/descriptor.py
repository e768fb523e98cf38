"""The morphology descriptor o_m (17 values) the estimator regresses and the critic reads.

Order, as in the paper (Methodology, Estimator Network):

====  =====================================  ======================
index  meaning                                source field
====  =====================================  ======================
0-2   base COM x, y, z (base frame, m)        ``base_com``
3     base mass (kg)                          ``base_mass``
4     hip mass (kg)                           ``hip_mass``
5     thigh mass (kg)                         ``thigh_mass``
6     shank mass, foot included (kg)          ``shank_mass``
7-9   q1 offset: LF HAA in base frame (m)     ``hip_position``
10-12 q2 offset: LF HFE from HAA (m)          ``hfe_offset``
13-15 q3 offset: LF KFE from HFE (m)          ``kfe_offset``
16    foot z offset: LF foot from KFE (m)     ``foot_offset[2]``
====  =====================================  ======================

Offsets are those of the left-front leg; the others mirror it.
"""

from __future__ import annotations

import numpy as np

from models.morphology import Morphology

DESCRIPTOR_SIZE = 17
DESCRIPTOR_NAMES = (
    "base_com_x", "base_com_y", "base_com_z",
    "mass_base", "mass_hip", "mass_thigh", "mass_shank",
    "q1_x", "q1_y", "q1_z", "q2_x", "q2_y", "q2_z", "q3_x", "q3_y", "q3_z",
    "foot_z",
)


def descriptor(m: Morphology) -> np.ndarray:
    """o_m of a morphology, shape (17,)."""
    out = np.concatenate([
        m.base_com,
        [m.base_mass, m.hip_mass, m.thigh_mass, m.shank_mass],
        m.hip_position, m.hfe_offset, m.kfe_offset,
        [m.foot_offset[2]],
    ]).astype(float)
    assert out.shape == (DESCRIPTOR_SIZE,)
    return out
