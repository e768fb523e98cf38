"""Registering anchored terrain geometry on the plant's world body.

Kept in one place so every family names, colours and frictions its geometry
the same way. Geometry goes on ``plant.world_body()`` (welded bodies are an
order of magnitude slower in contact, DESIGN.md). Anchored geometries cost
time quadratic in their number at registration and context creation
(measured: 400 boxes 0.2 s, 2,500 boxes 10 s), so families keep counts low.
"""

from __future__ import annotations

import numpy as np

TERRAIN_COLOR = [0.55, 0.55, 0.5, 1.0]
FEATURE_COLOR = [0.62, 0.52, 0.40, 1.0]


def _friction(mu: float):
    from pydrake.multibody.plant import CoulombFriction

    return CoulombFriction(mu, mu)


def add_box(plant, name: str, center, size, mu: float, color=FEATURE_COLOR) -> None:
    """An axis-aligned box with centre `center` (3) and full `size` (3) on the world body."""
    from pydrake.geometry import Box
    from pydrake.math import RigidTransform

    X = RigidTransform(np.asarray(center, float))
    shape = Box(*[float(v) for v in size])
    plant.RegisterCollisionGeometry(plant.world_body(), X, shape, f"{name}_collision", _friction(mu))
    plant.RegisterVisualGeometry(plant.world_body(), X, shape, f"{name}_visual", color)


def add_half_space(plant, name: str, z: float, mu: float) -> None:
    """An infinite ground plane at height `z`."""
    from pydrake.geometry import HalfSpace
    from pydrake.math import RigidTransform

    X = RigidTransform([0.0, 0.0, float(z)])
    plant.RegisterCollisionGeometry(plant.world_body(), X, HalfSpace(), f"{name}_collision", _friction(mu))
    plant.RegisterVisualGeometry(plant.world_body(), X, HalfSpace(), f"{name}_visual", TERRAIN_COLOR)


def obj_text(vertices: np.ndarray, faces: np.ndarray | None = None) -> str:
    """Wavefront OBJ text; without faces only vertices (enough for Drake's Convex hull)."""
    lines = [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in np.asarray(vertices, float)]
    if faces is not None:
        lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in np.asarray(faces, int)]
    return "\n".join(lines) + "\n"


def in_memory_mesh(text: str, name: str):
    from pydrake.common import MemoryFile
    from pydrake.geometry import InMemoryMesh

    return InMemoryMesh(mesh_file=MemoryFile(text, ".obj", name))


def add_convex(plant, name: str, vertices: np.ndarray, offset_xy, mu: float, color=FEATURE_COLOR) -> None:
    """The convex hull of `vertices` (N, 3), shifted by `offset_xy`, on the world body."""
    from pydrake.geometry import Convex
    from pydrake.math import RigidTransform

    X = RigidTransform([float(offset_xy[0]), float(offset_xy[1]), 0.0])
    shape = Convex(in_memory_mesh(obj_text(vertices), f"{name}.obj"))
    plant.RegisterCollisionGeometry(plant.world_body(), X, shape, f"{name}_collision", _friction(mu))
    plant.RegisterVisualGeometry(plant.world_body(), X, shape, f"{name}_visual", color)
