"""Closed-form forward kinematics of the mirrored-leg quadruped in numpy.

Used where a plant would be overkill: nominal foot positions (heightmap grid,
`ppal robots`), nominal standing height, spawn poses. Drake's own kinematics
of the generated SDFormat model must agree (tested).
"""

from __future__ import annotations

import numpy as np

from models.morphology import JOINT_TYPES, LEG_NAMES, Morphology


def _rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def foot_positions(morphology: Morphology, q: np.ndarray | None = None) -> np.ndarray:
    """Foot sphere centres (4, 3) in the base frame, legs in LEG_NAMES order.

    HAA turns about the base x axis, HFE and KFE about their y axes.
    `q` defaults to the nominal configuration.
    """
    q = np.asarray(morphology.nominal_q if q is None else q, float).reshape(4, len(JOINT_TYPES))
    out = np.zeros((4, 3))
    for i, leg in enumerate(LEG_NAMES):
        o = morphology.leg_offsets(leg)
        r_hip = _rot_x(q[i, 0])
        r_thigh = r_hip @ _rot_y(q[i, 1])
        r_shank = r_thigh @ _rot_y(q[i, 2])
        out[i] = o["hip"] + r_hip @ o["hfe"] + r_thigh @ o["kfe"] + r_shank @ morphology.foot_sphere_center(leg)
    return out


def nominal_standing_height(morphology: Morphology) -> float:
    """Base height over flat ground at the nominal pose, base level, mean over legs.

    Each leg's height is -z(foot sphere centre) + foot radius; robots whose
    front and hind legs differ (Aliengo) pitch a little, and the mean is what
    their base settles near.
    """
    feet = foot_positions(morphology)
    return float(np.mean(-feet[:, 2]) + morphology.foot_radius)
