"""Vendor joint orders, in one table.

Every message and every port of this project carries joints in the policy's order,
``models.morphology.JOINT_NAMES`` (LF, RF, LH, RH x HAA, HFE, KFE). A vendor SDK
that reports another order (Unitree: FR, FL, RR, RL x hip, thigh, calf) is remapped
by its driver bridge with :func:`to_policy_order` / :func:`from_policy_order`, and
nowhere else, so the mapping lives in :data:`VENDOR_JOINT_ORDERS` only.
"""

from __future__ import annotations

import numpy as np

from models.morphology import JOINT_NAMES, NUM_JOINTS

# Each vendor's joint order, written with the policy's joint names (Unitree's "FR_hip" is
# the right-front HAA, i.e. RF_HAA; its "RL" leg is our left-hind LH).
VENDOR_JOINT_ORDERS: dict[str, tuple[str, ...]] = {
    "policy": JOINT_NAMES,
    "unitree": tuple(f"{leg}_{j}" for leg in ("RF", "LF", "RH", "LH") for j in ("HAA", "HFE", "KFE")),
}


def vendor_permutation(vendor: str) -> np.ndarray:
    """Index array p with policy_vector = vendor_vector[p]."""
    if vendor not in VENDOR_JOINT_ORDERS:
        raise ValueError(f"joint_order: must be one of {sorted(VENDOR_JOINT_ORDERS)}, got {vendor!r}")
    order = VENDOR_JOINT_ORDERS[vendor]
    return np.array([order.index(name) for name in JOINT_NAMES])


def to_policy_order(values, vendor: str) -> np.ndarray:
    """A 12-vector in `vendor`'s joint order -> the policy's order."""
    values = np.asarray(values, dtype=float)
    if values.shape != (NUM_JOINTS,):
        raise ValueError(f"joint vector: expected {NUM_JOINTS} values, got shape {values.shape}")
    return values[vendor_permutation(vendor)]


def from_policy_order(values, vendor: str) -> np.ndarray:
    """A 12-vector in the policy's joint order -> `vendor`'s order."""
    values = np.asarray(values, dtype=float)
    if values.shape != (NUM_JOINTS,):
        raise ValueError(f"joint vector: expected {NUM_JOINTS} values, got shape {values.shape}")
    out = np.empty(NUM_JOINTS)
    out[vendor_permutation(vendor)] = values
    return out
