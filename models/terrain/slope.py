"""Slopes: a square pyramid of ramps up to a flat plateau, tiled 3 x 3.

Profile (Chebyshev distance r from the tile centre): a plateau at
``max_height`` of half width ``spawn_half_width + plateau_steps * step_size``,
then ramps down to the ground over ``ramp_steps * step_size`` (``ramp_steps``
= 10 by default, so the gradient is max_height / (10 step_size): at most
0.3 / 1.0 = 16.7 degrees over the table, 0.14 degrees nominal).

Geometry: the ramp is a stepped pyramid of ``terrace_count`` concentric boxes,
as few as keep every riser at most ``max_riser`` (7.5 mm, less than a foot
radius, so feet roll over them as over a slope) and never more than
``terraces`` (40: 0.30 m / 40 = 7.5 mm). Why as few: anchored boxes cost
memory and build time quadratic in their number per plant (a 3 x 3 tiling of
40 terraces is 361 boxes, 60 MB per training world), and a 4 cm ramp needs 6
terraces, not 40, to keep its risers under 7.5 mm. ``height()`` is that exact
terraced profile. A single Drake ``Convex`` frustum would be the exact smooth ramp, but
Drake's sphere-convex penetration on such flat polytopes is wrong near the
ramp foot (measured: 14.5 mm depth reported for a 0.5 mm penetration, the
sideways escape instead of the normal one), and pyramid faces meet on
diagonals that rotated boxes cannot reproduce.
"""

from dataclasses import dataclass

import numpy as np

from models.terrain.params import validate_params
from models.terrain.tiled import PyramidTileTerrain, add_stepped_pyramid, stepped_pyramid_height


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
    terraces: int = 40
    """Most boxes that approximate the ramp (not in the table); see ``terrace_count``."""
    max_riser: float = 0.0075
    """Largest riser of the terraced ramp, m (not in the table): ``terrace_count`` is the fewest
    terraces that keep every riser at most this, capped at ``terraces``."""
    spawn_half_width: float = 0.6
    """Half side of the flat spawn area on the centre plateau, m."""
    tile_gap: float = 0.3
    """Flat ground between neighbouring tiles, m."""

    def __post_init__(self):
        validate_params("slope", self)
        if not (np.isfinite(self.ramp_steps) and 1.0 <= self.ramp_steps <= 100.0):
            raise ValueError(f"slope terrain ramp_steps: must be in [1, 100], got {self.ramp_steps!r}")
        if not (isinstance(self.terraces, int) and 1 <= self.terraces <= 200):
            raise ValueError(f"slope terrain terraces: must be an integer in [1, 200], got {self.terraces!r}")
        if not (isinstance(self.max_riser, (int, float)) and np.isfinite(self.max_riser)
                and 1e-4 <= self.max_riser <= 0.3):
            raise ValueError(f"slope terrain max_riser: must be in [0.0001, 0.3] m, got {self.max_riser!r}")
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

    @property
    def terrace_count(self) -> int:
        """Boxes in the ramp: ceil(max_height / max_riser), at least 1 and at most ``terraces``."""
        # The 1e-9 keeps an exact multiple (0.3 / 0.0075 = 40) from rounding up to 41.
        return int(min(self.terraces, max(1, np.ceil(self.max_height / self.max_riser - 1e-9))))

    @property
    def rise(self) -> float:
        return self.max_height / self.terrace_count

    @property
    def tread(self) -> float:
        return self.ramp_run / self.terrace_count


class SlopeTerrain(PyramidTileTerrain):
    name = "slope"

    def __init__(self, config: SlopeConfig | None = None):
        self.config = SlopeConfig() if config is None else config
        c = self.config
        # The top box is the plateau; terrace_count - 1 treads reach out to the ramp's foot.
        super().__init__(c.friction, c.plateau_half_width + (c.terrace_count - 1) * c.tread, c.tile_gap)

    def profile(self, r: np.ndarray) -> np.ndarray:
        c = self.config
        return stepped_pyramid_height(r, c.plateau_half_width, c.tread, c.terrace_count, c.rise)

    def add_tile_to_plant(self, plant, center_xy: np.ndarray, prefix: str) -> None:
        c = self.config
        add_stepped_pyramid(plant, prefix, center_xy, c.plateau_half_width, c.tread, c.terrace_count, c.rise,
                            c.friction)
