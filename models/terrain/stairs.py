"""Stairs: a pyramid of `num_steps` steps up to a flat top, tiled 3 x 3.

Geometry: step k (k = 1..n, from the outside in) is a box of half width
``spawn_half_width + (n - k) * step_size`` whose top is at ``k * step_height``
(``step_height = max_height / n``, as the paper defines it). The top platform
is the spawn area (the robot spawns on it and first walks down). Boxes reach
down below z = 0 into the ground plane, so there are no cracks.
"""


from dataclasses import dataclass

import numpy as np

from models.terrain.params import validate_params
from models.terrain.tiled import PyramidTileTerrain, add_stepped_pyramid, stepped_pyramid_height


@dataclass(kw_only=True)
class StairsConfig:
    """Stairs parameters (paper's table) plus layout fields that are not sampled."""

    step_size: float = 0.10
    """Tread length of one step, m. Table U(0.01, 0.50), nominal 0.10."""
    max_height: float = 0.01
    """Height of the top platform above the ground, m. Table U(0.01, 1.50), nominal 0.01."""
    num_steps: float = 1.0
    """Number of steps; drawn continuous, rounded to the nearest integer. Table U(1, 20), nominal 1."""
    friction: float = 0.70
    """Coulomb friction of the whole terrain. Table U(0.10, 1.50), nominal 0.70."""
    spawn_half_width: float = 0.6
    """Half side of the flat top platform, m (holds the largest reference robot's feet)."""
    tile_gap: float = 0.3
    """Flat ground between neighbouring tiles, m."""

    def __post_init__(self):
        validate_params("stairs", self)
        if not (np.isfinite(self.spawn_half_width) and 0.2 <= self.spawn_half_width <= 5.0):
            raise ValueError(f"stairs terrain spawn_half_width: must be in [0.2, 5] m, got {self.spawn_half_width!r}")
        if not (np.isfinite(self.tile_gap) and 0.0 <= self.tile_gap <= 5.0):
            raise ValueError(f"stairs terrain tile_gap: must be in [0, 5] m, got {self.tile_gap!r}")

    @property
    def steps(self) -> int:
        return max(1, round(self.num_steps))

    @property
    def step_height(self) -> float:
        return self.max_height / self.steps


class StairsTerrain(PyramidTileTerrain):
    name = "stairs"

    def __init__(self, config: StairsConfig | None = None):
        self.config = StairsConfig() if config is None else config
        c = self.config
        super().__init__(c.friction, c.spawn_half_width + (c.steps - 1) * c.step_size, c.tile_gap)

    def profile(self, r: np.ndarray) -> np.ndarray:
        c = self.config
        return stepped_pyramid_height(r, c.spawn_half_width, c.step_size, c.steps, c.step_height)

    def add_tile_to_plant(self, plant, center_xy: np.ndarray, prefix: str) -> None:
        c = self.config
        add_stepped_pyramid(plant, prefix, center_xy, c.spawn_half_width, c.step_size, c.steps, c.step_height,
                            c.friction)
