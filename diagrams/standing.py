"""Static standing: joint targets that hold a morphology at its nominal pose.

A PD holding q^n sags under gravity by tau_g / K_p (several cm for A1 at
K_p = 20). `standing_joint_targets` solves the quasi-static problem once —
base wrench balanced by the least-norm set of foot forces, joint torques from
the remaining rows — and offsets the PD targets by tau / K_p, so the steady
state of the plant's PD is the nominal pose. It is the "hold the pose"
controller until a learned one replaces it, and the admission test's joint
controller.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable

from diagrams.plant_setup import add_morphology, nominal_positions
from models.kinematics import nominal_standing_height
from models.morphology import LEG_NAMES, Morphology


def static_joint_torques(morphology: Morphology) -> np.ndarray:
    """Joint torques (12) that hold the nominal pose on flat ground, feet at rest."""
    plant = MultibodyPlant(0.0)
    instance = add_morphology(plant, morphology)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, instance, nominal_positions(morphology, [0, 0, nominal_standing_height(morphology)]))
    tau_g = plant.CalcGravityGeneralizedForces(context)
    world = plant.world_frame()
    jacobians = []
    for leg in LEG_NAMES:
        frame = plant.GetFrameByName(f"{leg}_shank", instance)
        contact_point = morphology.foot_sphere_center(leg) - np.array([0.0, 0.0, morphology.foot_radius])
        jacobians.append(plant.CalcJacobianTranslationalVelocity(
            context, JacobianWrtVariable.kV, frame, contact_point, world, world))
    J = np.vstack(jacobians)  # (12, 18): stacked foot point velocities
    # Equilibrium: tau_g + B u + J^T f = 0. Rows 0..5 (floating base) have no actuation.
    f = np.linalg.lstsq(J[:, :6].T, -tau_g[:6], rcond=None)[0]
    u = -(tau_g[6:] + J[:, 6:].T @ f)
    return np.clip(u, -np.asarray(morphology.torque_limit), np.asarray(morphology.torque_limit))


def standing_joint_targets(morphology: Morphology) -> np.ndarray:
    """PD targets (12) whose steady state under gravity is the nominal pose."""
    return np.asarray(morphology.nominal_q) + static_joint_torques(morphology) / np.asarray(morphology.kp)
