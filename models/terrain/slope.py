"""Slopes: a square frustum (ramps on four sides up to a flat plateau), tiled 3 x 3.

Profile (Chebyshev distance r from the tile centre): a plateau at
``max_height`` of half width ``spawn_half_width + plateau_steps * step_size``,
then a planar ramp down to the ground over ``ramp_steps * step_size``
(``ramp_steps`` = 10 by default, so the gradient is max_height / (10 step_size):
at most 0.3 / 1.0 = 16.7 degrees over the table, 1.4 mm per 4 cm step nominal).

Geometry: each tile is one Drake ``Convex`` (the frustum with a 5 cm skirt
below ground). A frustum is convex, so the convex hull Drake uses for point
contact is the exact shape, and the height function (the minimum of the four
ramp planes and the plateau) matches it exactly — no stepped approximation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from models.terrain.geometry import add_convex
from models.terrain.params import validate_params
from models.terrain.tiled import PyramidTileTerrain

SKIRT_DEPTH = 0.05


@dataclass(kw_only=True)
class SlopeConfig:
    """Slope parameters (paper's table) plus layout fields that are not sampled."""

    step_size: float = 0.40
    """Length unit of the ramp and plateau, m. Table U(0.10, 1.00), nominal 0.40."""
    max_height: float = 0.01
    """Plateau height above the ground, m. Table U(0.01, 0.30), nominal 0.01."""
    plateau_steps: float = 1.0
    """Plateau extension beyond the spawn area, in step sizes (continuous). Table U(0, 10), nominal 1."""
    friction: float = 0.70
    """Coulomb friction of the whole terrain. Table U(0.10, 1.50), nominal 0.70."""
    ramp_steps: float = 10.0
    """Ramp run in step sizes (not in the table)."""
    spawn_half_width: float = 0.6
    """Half side of the flat spawn area on the centre plateau, m."""
    tile_gap: float = 0.3
    """Flat ground between neighbouring tiles, m."""

    def __post_init__(self):
        validate_params("slope", self)
        if not (np.isfinite(self.ramp_steps) and 1.0 <= self.ramp_steps <= 100.0):
            raise ValueError(f"slope terrain ramp_steps: must be in [1, 100], got {self.ramp_steps!r}")
        if not (np.isfinite(self.spawn_half_width) and 0.2 <= self.spawn_half_width <= 5.0):
            raise ValueError(f"slope terrain spawn_half_width: must be in [0.2, 5] m, got {self.spawn_half_width!r}")
        if not (np.isfinite(self.tile_gap) and 0.0 <= self.tile_gap <= 5.0):
            raise ValueError(f"slope terrain tile_gap: must be in [0, 5] m, got {self.tile_gap!r}")

    @property
    def plateau_half_width(self) -> float:
        return self.spawn_half_width + self.plateau_steps * self.step_size

    @property
    def ramp_run(self) -> float:
        return self.ramp_steps * self.step_size


class SlopeTerrain(PyramidTileTerrain):
    name = "slope"

    def __init__(self, config: SlopeConfig | None = None):
        self.config = SlopeConfig() if config is None else config
        c = self.config
        super().__init__(c.friction, c.plateau_half_width + c.ramp_run, c.tile_gap)

    def profile(self, r: np.ndarray) -> np.ndarray:
        c = self.config
        return c.max_height * np.clip((self.tile_half_width - r) / c.ramp_run, 0.0, 1.0)

    def frustum_vertices(self) -> np.ndarray:
        """Vertices (12, 3) of one tile's convex solid, tile-centred."""
        a, p, h = self.tile_half_width, self.config.plateau_half_width, self.config.max_height
        square = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], float)
        rings = [(a, -SKIRT_DEPTH), (a, 0.0), (p, h)]
        return np.vstack([np.column_stack([half * square, np.full(4, z)]) for half, z in rings])

    def add_tile_to_plant(self, plant, center_xy: np.ndarray, prefix: str) -> None:
        add_convex(plant, f"{prefix}_frustum", self.frustum_vertices(), center_xy, self.config.friction)
