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


GROUND_RUNOUT = 500.0  # ground slabs reach this far beyond a terrain's features, m
GROUND_THICKNESS = 1.0


def add_ground_slab(plant, name: str, half_extent: float, mu: float, z_top: float = 0.0, center_xy=(0.0, 0.0)) -> None:
    """Flat ground as a box of half side `half_extent` with its top at `z_top`.

    Used instead of a HalfSpace under feature boxes: Drake 1.51 segfaults while
    registering many overlapping anchored boxes together with a HalfSpace
    (reproduced with a HalfSpace and 60 concentric boxes; a big box is fine).
    """
    center = [center_xy[0], center_xy[1], z_top - GROUND_THICKNESS / 2]
    add_box(plant, name, center, [2 * half_extent, 2 * half_extent, GROUND_THICKNESS], mu, TERRAIN_COLOR)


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
