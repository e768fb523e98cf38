"""Test helper: does a tiny probe sphere touch a terrain's Drake geometry at a point?"""

from __future__ import annotations

import numpy as np
from pydrake.geometry import Sphere
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, CoulombFriction
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.framework import DiagramBuilder

PROBE_RADIUS = 0.001


class TerrainProbe:
    """A plant with only `terrain` and a free 1 mm sphere; `depth(p)` = deepest penetration at centre p."""

    def __init__(self, terrain):
        builder = DiagramBuilder()
        self.plant, self.scene_graph = AddMultibodyPlantSceneGraph(builder, 0.005)
        terrain.add_to_plant(self.plant)
        body = self.plant.AddRigidBody("probe", SpatialInertia.SolidSphereWithMass(0.01, PROBE_RADIUS))
        self.plant.RegisterCollisionGeometry(body, RigidTransform(), Sphere(PROBE_RADIUS), "probe", CoulombFriction(1, 1))
        self.plant.Finalize()
        self.body = body
        self.diagram = builder.Build()
        self.context = self.diagram.CreateDefaultContext()
        self.plant_context = self.plant.GetMyMutableContextFromRoot(self.context)
        self.sg_context = self.scene_graph.GetMyContextFromRoot(self.context)

    def depth(self, center) -> float:
        self.plant.SetFreeBodyPose(self.plant_context, self.body, RigidTransform(np.asarray(center, float)))
        query = self.scene_graph.get_query_output_port().Eval(self.sg_context)
        pairs = query.ComputePointPairPenetration()
        return max((p.depth for p in pairs), default=0.0)


def check_geometry_matches_height(terrain, xy: np.ndarray, offset: float = 0.0005) -> list[str]:
    """Problems where a probe resting on terrain.height() does not touch (or floats over) the geometry.

    Points within 3 mm (horizontally) of a height discontinuity are skipped: there
    the probe touches a riser, which says nothing about the height function.
    """
    probe = TerrainProbe(terrain)
    h = terrain.height(xy)
    problems = []
    ring = 0.003 * np.array([[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [-1, -1], [1, -1], [-1, 1]])
    for p, z in zip(xy, h):
        around = terrain.height(p + ring)
        if np.max(np.abs(around - z)) > 0.002:  # a riser or a column edge (slopes change < 1 mm here)
            continue
        below = probe.depth([p[0], p[1], z + PROBE_RADIUS - offset])
        above = probe.depth([p[0], p[1], z + PROBE_RADIUS + offset])
        if not (0.5 * offset < below < 2.0 * offset):
            problems.append(f"at {p}, h={z:.4f}: depth {below:.5f} when {offset} under the surface")
        if above > 0.0:
            problems.append(f"at {p}, h={z:.4f}: touching {offset} above the surface (depth {above:.5f})")
    return problems
