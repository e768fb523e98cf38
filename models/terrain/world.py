"""A TerrainWorld: several terrain tiles in one plant, so an episode reset is a move.

Rebuilding a plant per episode costs far more than an episode's physics
(benchmarks/terrain.py), so a worker builds one world holding many terrain
tiles side by side and resets by putting the robot on another tile's spawn
point (set the base pose in the context; nothing is rebuilt).

Layout: tile i sits at the centre of square cell i of side ``pitch`` on a
grid of ``columns`` cells per row. Each cell has its own flat ground slab
(top at z = 0, the tile's friction) so friction is exact per tile; around the
grid the world drops to ``OUTSIDE_Z`` (a slab reaching GROUND_RUNOUT further) (a robot that walks out falls, which
episode termination catches). ``height()``/``friction()`` dispatch each point
to the tile whose cell holds it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from models.terrain.base import FlatTerrain, Terrain
from models.terrain.geometry import GROUND_RUNOUT, TERRAIN_COLOR, add_box, add_ground_slab

OUTSIDE_Z = -0.5
SLAB_THICKNESS = 0.5
RUNOUT = 1.0  # flat ground around each tile's features inside its cell, m


class TerrainWorld(Terrain):
    name = "world"

    def __init__(self, tiles: Sequence[Terrain], pitch: float | None = None, columns: int | None = None):
        if not tiles:
            raise ValueError("terrain world tiles: need at least one tile")
        for t in tiles:
            if isinstance(t, TerrainWorld):
                raise ValueError("terrain world tiles: a tile cannot itself be a TerrainWorld")
            if isinstance(t, FlatTerrain) and t.z != 0.0:
                raise ValueError(f"terrain world tiles: flat tiles must have z = 0 (ground slabs are at 0), got {t.z}")
        self.tiles = list(tiles)
        need = 2 * (max(t.footprint_half_extent() for t in self.tiles) + RUNOUT)
        self.pitch = float(need if pitch is None else pitch)
        if not (np.isfinite(self.pitch) and self.pitch >= need):
            raise ValueError(f"terrain world pitch: must be >= {need:.3f} m (largest tile plus run-out), got {pitch!r}")
        self.columns = math.ceil(math.sqrt(len(self.tiles))) if columns is None else int(columns)
        if self.columns < 1:
            raise ValueError(f"terrain world columns: must be >= 1, got {columns!r}")
        self.rows = math.ceil(len(self.tiles) / self.columns)

    def tile_center(self, index: int) -> np.ndarray:
        if not 0 <= index < len(self.tiles):
            raise IndexError(f"terrain world tile index: must be in [0, {len(self.tiles)}), got {index}")
        return np.array([index % self.columns, index // self.columns], float) * self.pitch

    def tile_spawn_xy(self, index: int) -> np.ndarray:
        return self.tile_center(index) + self.tiles[index].spawn_xy()

    def tile_spawn_height(self, index: int) -> float:
        return self.tiles[index].spawn_height()

    def spawn_xy(self) -> np.ndarray:
        return self.tile_spawn_xy(0)

    def _tile_of(self, xy: np.ndarray) -> np.ndarray:
        """Tile index of each point, -1 outside every cell."""
        cell = np.floor(xy / self.pitch + 0.5).astype(np.int64)
        index = cell[:, 1] * self.columns + cell[:, 0]
        inside = (cell[:, 0] >= 0) & (cell[:, 0] < self.columns) & (cell[:, 1] >= 0) & (index < len(self.tiles))
        return np.where(inside, index, -1)

    def _dispatch(self, xy: np.ndarray, fn_name: str, outside: float) -> np.ndarray:
        xy = np.asarray(xy, float).reshape(-1, 2)
        index = self._tile_of(xy)
        out = np.full(xy.shape[0], outside)
        for k in np.unique(index[index >= 0]):
            mask = index == k
            out[mask] = getattr(self.tiles[k], fn_name)(xy[mask] - self.tile_center(int(k)))
        return out

    def height(self, xy: np.ndarray) -> np.ndarray:
        return self._dispatch(xy, "height", OUTSIDE_Z)

    def friction(self, xy: np.ndarray) -> np.ndarray:
        return self._dispatch(xy, "friction", FlatTerrain().mu)

    def footprint_half_extent(self) -> float:
        """Half side of the square that holds every tile (what a render should show)."""
        return float(max(self.columns, self.rows) * self.pitch)

    def add_features_to_plant(self, plant, offset_xy, prefix: str) -> None:
        raise TypeError("a TerrainWorld cannot be placed inside another TerrainWorld")

    def add_to_plant(self, plant) -> None:
        grid_half = max(self.columns, self.rows) * self.pitch
        add_ground_slab(plant, "world_outside", grid_half + GROUND_RUNOUT, FlatTerrain().mu, OUTSIDE_Z,
                        self.tile_center(0) + grid_half / 2)
        for k, tile in enumerate(self.tiles):
            c = self.tile_center(k)
            mu = float(tile.friction(np.zeros((1, 2)))[0])
            add_box(plant, f"world_cell{k}_ground", [c[0], c[1], -SLAB_THICKNESS / 2],
                    [self.pitch, self.pitch, SLAB_THICKNESS], mu, TERRAIN_COLOR)
            tile.add_features_to_plant(plant, c, f"world_cell{k}_{tile.name}")
