"""Hills: a seeded fractal height field on one square tile with a flat spawn pad.

The raw field is ``z_scale * (fbm + a) / 2`` with |fbm| <= a (so
0 <= h <= z_scale; fbm and its bound a from :mod:`models.terrain.noise`; a = 0,
flat ground, for zero octaves) sampled on ``num_samples x num_samples`` cells
over ``tile_size`` (the paper's "number of samples" is the height-field
resolution, as in RaiSim's terrain generator). It is faded to 0 on the spawn
pad at the centre and at the tile border (smoothstep over ``blend``), so the
robot spawns on flat ground and the tile joins the surrounding ground.

Drake has no height field, so two representations, each with its own exact
height function:

- ``columns`` (default; point contact): heights quantised to
  ``height_resolution``; ``height()`` is piecewise constant per cell. The
  columns are stacked superlevel sets: for each level l, boxes from below the
  ground up to l cover the cells of level >= l (merged into rectangles), so a
  cell's height is the tallest box over it (overlapping boxes, as the stairs'
  and slopes' concentric ones). Why stacked and not one box per
  region of equal height: a rectangle may run across the higher cells inside
  its level, so the count drops by a third (measured over SR 0.1 draws: 259
  against 384 boxes per tile), and anchored-geometry memory and build time
  grow quadratically with the count per plant. A tile never has more than
  ``max_columns``: where the field would need more, the height quantum doubles
  from ``height_resolution`` until it fits (``height_quantum``; only steep,
  high hills at large SR, e.g. 4 022 columns at 1 cm, 1 038 at 4 cm), so one
  draw cannot take a training worker's memory (measured: a plant of two hill
  tiles at SR 1.0, 1 575 geometries, 0.55 GB; quadratic growth puts 4 000 at
  about 3.5 GB).
- ``mesh`` (rigid hydroelastic): one triangulated surface through the cell
  corners; ``height()`` interpolates linearly on the same triangles. It needs
  compliant-hydroelastic feet and ``contact_model="hydroelastic_with_fallback"``
  (a mesh in point contact is its convex hull), and simulates about 5x slower
  (benchmarks/terrain.py measures both).
"""


from dataclasses import dataclass

import numpy as np

from models.terrain.base import Terrain
from models.terrain.geometry import FEATURE_COLOR, GROUND_RUNOUT, add_box, add_ground_slab, in_memory_mesh, obj_text
from models.terrain.noise import FractalNoise
from models.terrain.params import validate_params

REPRESENTATIONS = ("columns", "mesh")
COLUMN_DEPTH_BELOW_GROUND = 0.05


@dataclass(kw_only=True)
class HillyConfig:
    """Hill parameters (paper's table) plus layout fields that are not sampled."""

    octaves: float = 1.0
    """Fractal octaves (continuous; the last one weighted by the fraction). Table U(0, 5), nominal 1."""
    lacunarity: float = 2.0
    """Frequency ratio between octaves. Table U(1, 5), nominal 2."""
    gain: float = 0.45
    """Amplitude ratio between octaves. Table U(0.1, 1), nominal 0.45."""
    z_scale: float = 0.15
    """Peak height, m. Table U(0.01, 0.75), nominal 0.15."""
    friction: float = 0.70
    """Coulomb friction. Table U(0.10, 1.50), nominal 0.70."""
    num_samples: float = 50.0
    """Height-field cells per side (rounded). Table U(50, 100), nominal 50."""
    seed: int = 0
    """Seed of the noise lattice."""
    tile_size: float = 8.0
    """Side of the square hill tile, m."""
    base_frequency: float = 0.5
    """Frequency of the first octave, 1/m (hill spacing about 2 m)."""
    spawn_half_width: float = 0.6
    """Half side of the flat spawn pad at the centre, m."""
    blend: float = 0.4
    """Distance over which the hills fade in from the pad and out to the border, m."""
    height_resolution: float = 0.01
    """Finest height quantum of the columns, m (columns only; see ``max_columns``)."""
    max_columns: int = 1500
    """Most stacked columns in the tile (columns only): the quantum doubles from
    ``height_resolution`` until the columns fit."""
    representation: str = "columns"
    """'columns' (point contact, default) or 'mesh' (rigid hydroelastic)."""

    def __post_init__(self):
        validate_params("hilly", self)
        if self.representation not in REPRESENTATIONS:
            raise ValueError(f"hilly terrain representation: must be one of {REPRESENTATIONS}, got {self.representation!r}")
        checks = {
            "tile_size": (1.0, 50.0), "base_frequency": (0.01, 10.0), "spawn_half_width": (0.2, 5.0),
            "blend": (0.0, 5.0), "height_resolution": (1e-4, 0.1),
        }
        for name, (lo, hi) in checks.items():
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and lo <= v <= hi):
                raise ValueError(f"hilly terrain {name}: must be a finite number in [{lo:g}, {hi:g}], got {v!r}")
        if not (isinstance(self.max_columns, int) and 100 <= self.max_columns <= 100_000):
            raise ValueError(f"hilly terrain max_columns: must be an integer in [100, 100000], got {self.max_columns!r}")
        if self.tile_size / 2 < self.spawn_half_width + 2 * self.blend:
            raise ValueError(f"hilly terrain tile_size: must be >= 2 (spawn_half_width + 2 blend), got {self.tile_size!r}")

    @property
    def cells(self) -> int:
        return round(self.num_samples)


def _smoothstep(t: np.ndarray) -> np.ndarray:
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3 - 2 * t)


def merge_equal_cells(levels: np.ndarray) -> list[tuple[int, int, int, int, int]]:
    """Cover a 2-D integer grid with rectangles of equal value.

    Greedy: runs of equal value along axis 1 in each row, then identical runs in
    consecutive rows are stacked. Returns (i0, i1, j0, j1, level), half-open.
    Cells with level 0 are left out (the ground plane is there).
    """
    open_runs: dict[tuple[int, int, int], int] = {}  # (j0, j1, level) -> first row
    out = []
    n_i, n_j = levels.shape
    for i in range(n_i + 1):
        runs = set()
        if i < n_i:
            row = levels[i]
            j0 = 0
            for j in range(1, n_j + 1):
                if j == n_j or row[j] != row[j0]:
                    if row[j0] != 0:
                        runs.add((j0, j, int(row[j0])))
                    j0 = j
        for key in list(open_runs):
            if key not in runs:
                out.append((open_runs.pop(key), i, key[0], key[1], key[2]))
        for key in runs:
            open_runs.setdefault(key, i)
    return out


def superlevel_rectangles(levels: np.ndarray) -> list[tuple[int, int, int, int, int]]:
    """Rectangles (i0, i1, j0, j1, level), half-open, whose stacked union is the grid.

    For each level l >= 1 the cells of level >= l are merged into rectangles
    (``merge_equal_cells`` on that mask); the tallest rectangle over a cell is
    the cell's level. Rectangles of one level never overlap each other.
    """
    out = []
    for level in range(1, int(levels.max(initial=0)) + 1):
        mask = (levels >= level).astype(np.int64)
        out += [(i0, i1, j0, j1, level) for i0, i1, j0, j1, _ in merge_equal_cells(mask)]
    return out


class HillyTerrain(Terrain):
    name = "hilly"

    def __init__(self, config: HillyConfig | None = None):
        self.config = c = HillyConfig() if config is None else config
        self.mu = float(c.friction)
        self.cell = c.tile_size / c.cells
        self.half = c.tile_size / 2
        self._noise = FractalNoise(np.random.default_rng(c.seed), c.octaves, c.lacunarity, c.gain, c.base_frequency)
        centers = (np.arange(c.cells) + 0.5) * self.cell - self.half
        corners = np.arange(c.cells + 1) * self.cell - self.half
        if c.representation == "columns":
            raw = self.raw_height(self._grid(centers)).reshape(c.cells, c.cells)
            self.height_quantum = c.height_resolution
            while True:
                self.levels = np.round(raw / self.height_quantum).astype(np.int64)
                self._rectangles = superlevel_rectangles(self.levels)
                if len(self._rectangles) <= c.max_columns:
                    break
                self.height_quantum *= 2.0
            self.cell_heights = self.levels * self.height_quantum
        else:
            self.corner_heights = self.raw_height(self._grid(corners)).reshape(c.cells + 1, c.cells + 1)

    @staticmethod
    def _grid(v: np.ndarray) -> np.ndarray:
        gx, gy = np.meshgrid(v, v, indexing="ij")
        return np.column_stack([gx.ravel(), gy.ravel()])

    def raw_height(self, xy: np.ndarray) -> np.ndarray:
        """The continuous faded fractal field (before cell sampling)."""
        c = self.config
        r = np.max(np.abs(xy), axis=1)
        blend = max(c.blend, 1e-9)
        fade = _smoothstep((r - c.spawn_half_width) / blend) * _smoothstep((self.half - blend - r) / blend)
        return c.z_scale * 0.5 * (self._noise(xy) + self._noise.amplitude()) * fade

    def height(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, float).reshape(-1, 2)
        n = self.config.cells
        u = (xy + self.half) / self.cell  # cell coordinates
        inside = np.all((u >= 0) & (u < n), axis=1)
        out = np.zeros(xy.shape[0])
        if not np.any(inside):
            return out
        u = u[inside]
        i = np.minimum(np.floor(u).astype(np.int64), n - 1)
        if self.config.representation == "columns":
            out[inside] = self.cell_heights[i[:, 0], i[:, 1]]
            return out
        # Each cell is split along its (i, j) -> (i+1, j+1) diagonal, as in `surface_mesh`.
        f = u - i
        z = self.corner_heights
        z00, z11 = z[i[:, 0], i[:, 1]], z[i[:, 0] + 1, i[:, 1] + 1]
        z10, z01 = z[i[:, 0] + 1, i[:, 1]], z[i[:, 0], i[:, 1] + 1]
        lower = f[:, 0] >= f[:, 1]  # triangle (00, 10, 11)
        out[inside] = np.where(
            lower,
            z00 + f[:, 0] * (z10 - z00) + f[:, 1] * (z11 - z10),
            z00 + f[:, 1] * (z01 - z00) + f[:, 0] * (z11 - z01),
        )
        return out

    def friction(self, xy: np.ndarray) -> np.ndarray:
        xy = np.asarray(xy, float).reshape(-1, 2)
        return np.full(xy.shape[0], self.mu)

    def footprint_half_extent(self) -> float:
        return self.half

    def column_boxes(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """(centre (3), size (3)) of every stacked column, tile-centred: the rectangles of
        ``superlevel_rectangles`` reaching from below the ground to their level."""
        q = self.height_quantum
        boxes = []
        for i0, i1, j0, j1, level in self._rectangles:
            top = level * q
            x0, x1 = i0 * self.cell - self.half, i1 * self.cell - self.half
            y0, y1 = j0 * self.cell - self.half, j1 * self.cell - self.half
            center = np.array([(x0 + x1) / 2, (y0 + y1) / 2, (top - COLUMN_DEPTH_BELOW_GROUND) / 2])
            boxes.append((center, np.array([x1 - x0, y1 - y0, top + COLUMN_DEPTH_BELOW_GROUND])))
        return boxes

    def surface_mesh(self) -> tuple[np.ndarray, np.ndarray]:
        """Vertices and triangles of a closed solid whose top is the height field (mesh only).

        The top surface goes through the cell corners; side walls and a bottom at
        -COLUMN_DEPTH_BELOW_GROUND close it (hydroelastic rigid meshes need not be
        closed, but a closed solid also renders cleanly).
        """
        n = self.config.cells
        v = np.arange(n + 1) * self.cell - self.half
        gx, gy = np.meshgrid(v, v, indexing="ij")
        top = np.column_stack([gx.ravel(), gy.ravel(), self.corner_heights.ravel()])
        idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
        a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
        c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
        faces = [np.column_stack([a, b, c]), np.column_stack([a, c, d])]
        # Four bottom corners under the tile close the solid with fans to the border.
        base = len(top)
        h = self.half
        bottom = np.array([[-h, -h], [h, -h], [h, h], [-h, h]], float)
        verts = np.vstack([top, np.column_stack([bottom, np.full(4, -COLUMN_DEPTH_BELOW_GROUND)])])
        border = np.concatenate([idx[:, 0], idx[-1, 1:], idx[-2::-1, -1], idx[0, -2:0:-1]])
        corner_of = lambda k: base + int(np.argmin(np.sum((bottom - top[k, :2]) ** 2, axis=1)))
        walls = []
        for k0, k1 in zip(border, np.roll(border, -1)):
            c0, c1 = corner_of(k0), corner_of(k1)
            walls.append([k1, k0, c0])
            if c1 != c0:
                walls.append([k1, c0, c1])
        faces.append(np.array(walls))
        faces.append(np.array([[base, base + 3, base + 2], [base, base + 2, base + 1]]))
        return verts, np.vstack(faces)

    def add_features_to_plant(self, plant, offset_xy, prefix: str) -> None:
        offset = np.array([offset_xy[0], offset_xy[1], 0.0])
        if self.config.representation == "columns":
            for k, (center, size) in enumerate(self.column_boxes()):
                add_box(plant, f"{prefix}_column{k}", center + offset, size, self.mu)
            return
        from pydrake.geometry import AddRigidHydroelasticProperties, Mesh, ProximityProperties
        from pydrake.math import RigidTransform
        from pydrake.multibody.plant import CoulombFriction

        verts, faces = self.surface_mesh()
        shape = Mesh(in_memory_mesh(obj_text(verts, faces), f"{prefix}_hills.obj"))
        props = ProximityProperties()
        props.AddProperty("material", "coulomb_friction", CoulombFriction(self.mu, self.mu))
        AddRigidHydroelasticProperties(self.cell, props)
        X = RigidTransform(offset)
        plant.RegisterCollisionGeometry(plant.world_body(), X, shape, f"{prefix}_hills_collision", props)
        plant.RegisterVisualGeometry(plant.world_body(), X, shape, f"{prefix}_hills_visual", FEATURE_COLOR)

    def add_to_plant(self, plant) -> None:
        add_ground_slab(plant, f"{self.name}_ground", self.footprint_half_extent() + GROUND_RUNOUT, self.mu)
        self.add_features_to_plant(plant, np.zeros(2), self.name)
