"""A PNG of a terrain's height map, optionally with a robot's scan points at its spawn pose."""

from __future__ import annotations

import numpy as np

from models.terrain.base import Terrain


def _default_extent(terrain: Terrain) -> float:
    half = terrain.footprint_half_extent()
    return float(min(max(half + 0.5, 2.0), 20.0))


def render_terrain_png(terrain: Terrain, path, morphology=None, extent: float | None = None,
                       resolution: int = 400) -> None:
    """Draw the height map over the square of half side `extent` (m) around the spawn point.

    `resolution` is the pixels per side of the sampled map. With a `morphology`,
    its heightmap scan points are drawn at the spawn pose (base yaw 0).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    extent = _default_extent(terrain) if extent is None else float(extent)
    if not (np.isfinite(extent) and extent > 0):
        raise ValueError(f"render extent: must be a finite number > 0, got {extent!r}")
    center = terrain.spawn_xy()
    v = np.linspace(-extent, extent, int(resolution))
    gx, gy = np.meshgrid(v + center[0], v + center[1], indexing="xy")
    heights = terrain.height(np.column_stack([gx.ravel(), gy.ravel()])).reshape(gx.shape)
    fig, ax = plt.subplots(figsize=(6.4, 5.6), dpi=100)
    image = ax.imshow(heights, origin="lower", cmap="terrain", interpolation="nearest",
                      extent=[center[0] - extent, center[0] + extent, center[1] - extent, center[1] + extent])
    fig.colorbar(image, ax=ax, label="height z [m]")
    if morphology is not None:
        from models.heightmap_grid import scan_grid_for
        from models.kinematics import foot_positions

        points = scan_grid_for(morphology) + center
        feet = foot_positions(morphology)[:, :2] + center
        ax.scatter(points[:, 0], points[:, 1], s=6, c="red", label=f"scan points ({len(points)})")
        ax.scatter(feet[:, 0], feet[:, 1], s=30, marker="x", c="black", label="nominal feet")
        ax.legend(loc="upper right", fontsize=8)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{terrain.name} terrain" + (f" — {morphology.name}" if morphology is not None else ""))
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
