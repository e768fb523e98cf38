"""Shared machinery of the tiled families (slope, stairs): a square tile profile
replicated 3 x 3 with flat gaps, on flat ground at z = 0.

A tile's height depends only on the Chebyshev distance r = max(|dx|, |dy|)
from its centre (a square pyramid), so a robot meets the feature whichever way
it walks. The centre tile's top is the flat spawn area: the robot spawns at
the origin on it.
"""

from __future__ import annotations

from abc import abstractmethod

import numpy as np

from models.terrain.base import Terrain
from models.terrain.geometry import GROUND_RUNOUT, add_box, add_ground_slab

TILE_REPEATS = 3  # the paper's 3 x 3 replication


def stepped_pyramid_height(r: np.ndarray, top_half_width: float, tread: float, steps: int, rise: float) -> np.ndarray:
    """Height at Chebyshev distance `r` of `steps` concentric boxes: box k (1..steps, outside in)
    has half width ``top_half_width + (steps - k) * tread`` and top ``k * rise``."""
    # Box k strictly contains the point when top_half_width + (steps - k) * tread > r.
    count = np.clip(np.ceil(steps - (r - top_half_width) / tread) - 1, 0, steps)
    return count * rise


def add_stepped_pyramid(plant, prefix: str, center_xy, top_half_width: float, tread: float, steps: int,
                        rise: float, mu: float, depth_below_ground: float = 0.05) -> None:
    """The boxes of `stepped_pyramid_height`, reaching `depth_below_ground` into the ground (no cracks)."""
    for k in range(1, steps + 1):
        half = top_half_width + (steps - k) * tread
        top = k * rise
        center = [center_xy[0], center_xy[1], (top - depth_below_ground) / 2]
        add_box(plant, f"{prefix}_step{k}", center, [2 * half, 2 * half, top + depth_below_ground], mu)


class PyramidTileTerrain(Terrain):
    """3 x 3 copies of a square pyramid tile of half width `tile_half_width`, `gap` apart."""

    def __init__(self, mu: float, tile_half_width: float, gap: float):
        self.mu = float(mu)
        self.tile_half_width = float(tile_half_width)
        self.gap = float(gap)
        self.pitch = 2.0 * self.tile_half_width + self.gap

    @abstractmethod
    def profile(self, r: np.ndarray) -> np.ndarray:
        """Tile height at Chebyshev distance `r` (>= 0) from the tile centre; 0 outside the tile."""

    @abstractmethod
    def add_tile_to_plant(self, plant, center_xy: np.ndarray, prefix: str) -> None:
        """Register one tile's geometry centred at `center_xy`."""

    def tile_centers(self) -> np.ndarray:
        k = np.arange(TILE_REPEATS) - (TILE_REPEATS - 1) / 2
        return np.array([(i * self.pitch, j * self.pitch) for i in k for j in k])

    def _local(self, xy: np.ndarray) -> np.ndarray:
        """Chebyshev distance of each point to the centre of the tile it lies nearest to."""
        half = (TILE_REPEATS - 1) / 2
        index = np.clip(np.round(xy / self.pitch), -half, half)
        return np.max(np.abs(xy - index * self.pitch), axis=1)

    def height(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, float).reshape(-1, 2)
        return self.profile(self._local(xy))

    def friction(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, float).reshape(-1, 2)
        return np.full(xy.shape[0], self.mu)

    def footprint_half_extent(self) -> float:
        return TILE_REPEATS * self.pitch / 2

    def add_features_to_plant(self, plant, offset_xy, prefix: str) -> None:
        offset = np.asarray(offset_xy, float)
        for k, c in enumerate(self.tile_centers()):
            self.add_tile_to_plant(plant, offset + c, f"{prefix}_tile{k}")

    def add_to_plant(self, plant) -> None:
        add_ground_slab(plant, f"{self.name}_ground", self.footprint_half_extent() + GROUND_RUNOUT, self.mu)
        self.add_features_to_plant(plant, np.zeros(2), self.name)
