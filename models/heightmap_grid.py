"""The robot-centric heightmap scan pattern (paper, "Heightmap Sampling").

Given the nominal foot positions p_i (base frame, xy), the axis-aligned box
[min p_i, max p_i] is padded by (pad_x, pad_y); the spacing along each axis is

    delta = max(round_res(extent / (N - 1)), min_spacing)

with round_res rounding half up to a multiple of `resolution` (1 cm); the N x M
grid is centred on the feet centroid c = mean p_i (not on the box centre):

    x_i = c_x - (N - 1) delta_x / 2 + i delta_x,  y_j = c_y - (M - 1) delta_y / 2 + j delta_y.

Point order is x-major: point k = i * M + j (i over the N = 12 x values, j over
the M = 9 y values), i.e. ``meshgrid(xs, ys, indexing="ij")`` flattened.
"""

from __future__ import annotations

import numpy as np

from models.kinematics import foot_positions
from models.morphology import Morphology

SCAN_N = 12
SCAN_M = 9


def _round_to(value: float, resolution: float) -> float:
    # Half up (not numpy's half-to-even) so 0.125 m -> 0.13 m as a person would round.
    return float(np.floor(value / resolution + 0.5 + 1e-9) * resolution)


def grid_spacing(extent: float, count: int, resolution: float = 0.01, min_spacing: float = 0.02) -> float:
    return max(_round_to(extent / (count - 1), resolution), min_spacing)


def scan_grid(foot_xy: np.ndarray, n: int = SCAN_N, m: int = SCAN_M, pad_x: float = 0.5, pad_y: float = 0.5,
              resolution: float = 0.01, min_spacing: float = 0.02) -> np.ndarray:
    """Scan points (n * m, 2) in the base frame, x-major (see module docstring)."""
    feet = np.asarray(foot_xy, float).reshape(-1, 2)
    if n < 2 or m < 2:
        raise ValueError(f"scan grid n, m: must be >= 2, got {n}, {m}")
    if not np.all(np.isfinite(feet)):
        raise ValueError("scan grid foot_xy: must be finite")
    lo = feet.min(axis=0) - [pad_x, pad_y]
    hi = feet.max(axis=0) + [pad_x, pad_y]
    c = feet.mean(axis=0)
    dx = grid_spacing(hi[0] - lo[0], n, resolution, min_spacing)
    dy = grid_spacing(hi[1] - lo[1], m, resolution, min_spacing)
    xs = c[0] - (n - 1) * dx / 2 + np.arange(n) * dx
    ys = c[1] - (m - 1) * dy / 2 + np.arange(m) * dy
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    return np.column_stack([gx.ravel(), gy.ravel()])


def scan_grid_for(morphology: Morphology, **kwargs) -> np.ndarray:
    """The scan grid of a morphology from its nominal foot positions."""
    return scan_grid(foot_positions(morphology)[:, :2], **kwargs)
