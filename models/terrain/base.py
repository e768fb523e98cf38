"""The terrain contract every family implements.

A terrain is two things that must agree: an exact, vectorised height function
(what the heightmap sensor reads, so scans are exact and cheap) and the Drake
collision/visual geometry registered on the plant's world body (what the
feet touch). Geometry is always registered on ``plant.world_body()``: welded
bodies cost an order of magnitude in contact speed (DESIGN.md).
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np


class Terrain(ABC):
    """Height field z = h(x, y) in the world frame with a friction coefficient."""

    name: str = "terrain"

    @abstractmethod
    def height(self, xy: np.ndarray) -> np.ndarray:
        """Ground height (N,) at world points `xy` (N, 2)."""

    @abstractmethod
    def friction(self, xy: np.ndarray) -> np.ndarray:
        """Coulomb friction coefficient (N,) at world points `xy` (N, 2)."""

    @abstractmethod
    def add_to_plant(self, plant) -> None:
        """Register collision and visual geometry on `plant.world_body()` (before Finalize)."""

    def spawn_xy(self) -> np.ndarray:
        """World (x, y) where a robot spawns: the centre of a flat area (default: the origin)."""
        return np.zeros(2)

    def spawn_height(self) -> float:
        """Ground height at the spawn point."""
        return float(self.height(self.spawn_xy().reshape(1, 2))[0])

    # --- tiling: how a TerrainWorld places this terrain as one tile among others ---------
    def footprint_half_extent(self) -> float:
        """Half side (m) of the square, centred on the origin, outside which this terrain is
        flat ground at z = 0. 0 for terrains that are flat everywhere."""
        return 0.0

    def add_features_to_plant(self, plant, offset_xy, prefix: str) -> None:
        """Register the geometry above z = 0 (not the ground itself) shifted by `offset_xy`,
        with geometry names starting with `prefix`. Flat terrains have none."""


class FlatTerrain(Terrain):
    """An infinite flat ground plane (Drake HalfSpace) at height `z`."""

    name = "flat"

    def __init__(self, z: float = 0.0, mu: float = 0.7):
        if not np.isfinite(z):
            raise ValueError(f"flat terrain z: must be finite, got {z!r}")
        if not (np.isfinite(mu) and mu > 0):
            raise ValueError(f"flat terrain friction mu: must be a finite number > 0, got {mu!r}")
        self.z = float(z)
        self.mu = float(mu)

    def height(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, float).reshape(-1, 2)
        return np.full(xy.shape[0], self.z)

    def friction(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, float).reshape(-1, 2)
        return np.full(xy.shape[0], self.mu)

    def add_to_plant(self, plant) -> None:
        from pydrake.geometry import HalfSpace
        from pydrake.math import RigidTransform
        from pydrake.multibody.plant import CoulombFriction

        X_WG = RigidTransform([0.0, 0.0, self.z])
        friction = CoulombFriction(self.mu, self.mu)
        plant.RegisterCollisionGeometry(plant.world_body(), X_WG, HalfSpace(), "ground_collision", friction)
        plant.RegisterVisualGeometry(plant.world_body(), X_WG, HalfSpace(), "ground_visual", [0.55, 0.55, 0.5, 1.0])
