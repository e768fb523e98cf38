"""Reading the plant's contact results, and where the feet are, as a locomotion researcher needs them.

Contacts are classified by collision geometry, not body: the foot sphere and
the shank capsule share the shank body, and only the sphere may touch the
ground. Handles point contact and hydroelastic contact surfaces.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ContactSummary:
    foot_ground: frozenset  # foot geometry ids touching something that is not the robot
    non_foot_ground: int  # robot geometries other than feet touching the world
    self_collision: int  # robot-robot geometry pairs in contact

    @property
    def collision_free(self) -> bool:
        return self.non_foot_ground == 0 and self.self_collision == 0


def _geometry_pairs(contact_results):
    for i in range(contact_results.num_point_pair_contacts()):
        pair = contact_results.point_pair_contact_info(i).point_pair()
        yield pair.id_A, pair.id_B
    for i in range(contact_results.num_hydroelastic_contacts()):
        surface = contact_results.hydroelastic_contact_info(i).contact_surface()
        yield surface.id_M(), surface.id_N()


def summarize_contacts(contact_results, indices) -> ContactSummary:
    """Classify contacts; `indices` is a diagrams.plant_setup.RobotIndices (geometry id sets)."""
    feet, non_foot, self_pairs = set(), 0, 0
    robot = indices.robot_geometry_ids
    for a, b in _geometry_pairs(contact_results):
        a_robot, b_robot = a in robot, b in robot
        if a_robot and b_robot:
            self_pairs += 1
            continue
        mine = a if a_robot else b if b_robot else None
        if mine is None:
            continue
        if mine in indices.foot_geometry_ids:
            feet.add(mine)
        else:
            non_foot += 1
    return ContactSummary(frozenset(feet), non_foot, self_pairs)


def foot_contacts(summary: ContactSummary, indices) -> np.ndarray:
    """(4,) bool: each foot (LEG_NAMES order, `indices.foot_geometry_by_leg`) touching the ground."""
    return np.array([g in summary.foot_ground for g in indices.foot_geometry_by_leg])


def foot_centers_world(body_poses, indices, foot_centers: np.ndarray) -> np.ndarray:
    """(4, 3) foot sphere centres in the world frame, from the plant's body poses and each foot's
    centre in its shank frame (LEG_NAMES order)."""
    return np.array([body_poses[int(b)].multiply(c) for b, c in zip(indices.shank_body_indices, foot_centers)])
