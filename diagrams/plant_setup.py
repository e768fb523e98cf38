"""Adding a Morphology to a MultibodyPlant, and the indices later code needs."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.geometry import SceneGraph
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex

from models.morphology import LEG_NAMES, Morphology
from models.sdf import morphology_to_sdf


def add_morphology(plant: MultibodyPlant, morphology: Morphology, pd_in_plant: bool = True) -> ModelInstanceIndex:
    """Parse the morphology's SDFormat into `plant` (before Finalize); see models.sdf for `pd_in_plant`."""
    (instance,) = Parser(plant).AddModelsFromString(morphology_to_sdf(morphology, pd_in_plant), "sdf")
    return instance


@dataclass(frozen=True)
class RobotIndices:
    """Where the robot lives inside a finalized plant (bodies, frames, collision geometries)."""

    model_instance: ModelInstanceIndex
    base_body_index: object
    foot_geometry_ids: frozenset
    robot_geometry_ids: frozenset
    shank_frames: tuple  # per leg, LEG_NAMES order
    shank_body_indices: tuple  # per leg, LEG_NAMES order
    foot_geometry_by_leg: tuple  # foot collision GeometryId per leg, LEG_NAMES order

    @classmethod
    def of(cls, plant: MultibodyPlant, scene_graph: SceneGraph, instance: ModelInstanceIndex) -> RobotIndices:
        inspector = scene_graph.model_inspector()
        feet, robot, by_name = set(), set(), {}
        for b in plant.GetBodyIndices(instance):
            for gid in plant.GetCollisionGeometriesForBody(plant.get_body(b)):
                robot.add(gid)
                name = inspector.GetName(gid).split("::")[-1]
                by_name[name] = gid
                if name.endswith("_foot_collision"):
                    feet.add(gid)
        return cls(
            model_instance=instance,
            base_body_index=plant.GetBodyByName("base", instance).index(),
            foot_geometry_ids=frozenset(feet),
            robot_geometry_ids=frozenset(robot),
            shank_frames=tuple(plant.GetFrameByName(f"{leg}_shank", instance) for leg in LEG_NAMES),
            shank_body_indices=tuple(plant.GetBodyByName(f"{leg}_shank", instance).index() for leg in LEG_NAMES),
            foot_geometry_by_leg=tuple(by_name[f"{leg}_foot_collision"] for leg in LEG_NAMES),
        )


def nominal_positions(morphology: Morphology, base_xyz, base_quat_wxyz=(1.0, 0.0, 0.0, 0.0)) -> np.ndarray:
    """Generalized positions (19) of the robot: base quaternion wxyz, base xyz, nominal joints."""
    return np.concatenate([base_quat_wxyz, base_xyz, morphology.nominal_q]).astype(float)
