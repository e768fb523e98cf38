"""PNG plots of evaluation rows (matplotlib, Agg backend: no display needed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

PARAMETER_LABELS = {"mass": "added base mass (fraction of base mass)", "push": "push velocity kick (m/s)",
                    "friction": "ground friction coefficient"}
RMSE_COLUMNS = ("rmse_v_x", "rmse_v_y", "rmse_v_yaw", "rmse_e_x", "rmse_e_y", "rmse_e_z")
RMSE_HEADERS = ("v_x", "v_y", "v_θ", "e_x", "e_y", "e_z")


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, bbox_inches="tight", metadata={"Software": None})
    _pyplot().close(fig)
    return path


def plot_success(rows, out: Path, title: str) -> list[Path]:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(1.5 + 1.2 * len(rows), 3.2))
    robots = [r["robot"] for r in rows]
    sr = np.array([r["sr"] for r in rows])
    err = np.array([[r["sr"] - r["sr_low"], r["sr_high"] - r["sr"]] for r in rows]).T
    ax.bar(robots, sr, yerr=err, capsize=4, color="tab:blue")
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("SR*")
    ax.set_title(title)
    return [_save(fig, out / "success.png")]


def plot_sweep(rows, out: Path, title: str) -> list[Path]:
    plt = _pyplot()
    parameters = list(dict.fromkeys(r["parameter"] for r in rows))
    robots = list(dict.fromkeys(r["robot"] for r in rows))
    paths = []
    for p in parameters:
        fig, ax = plt.subplots(figsize=(4.5, 3.2))
        for robot in robots:
            pts = sorted((r["value"], r["sr"], r["sr_low"], r["sr_high"]) for r in rows
                         if r["parameter"] == p and r["robot"] == robot)
            x, y, lo, hi = (np.array(c) for c in zip(*pts))
            ax.plot(x, y, marker="o", label=robot)
            ax.fill_between(x, lo, hi, alpha=0.15)
        ax.set_ylim(-0.02, 1.05)
        ax.set_xlabel(PARAMETER_LABELS[p])
        ax.set_ylabel("SR*")
        ax.set_title(f"{title}: {p}")
        ax.legend(fontsize=8)
        paths.append(_save(fig, out / f"sweep_{p}.png"))
    return paths


def plot_stairs(rows, out: Path, title: str) -> list[Path]:
    plt = _pyplot()
    paths = []
    for robot in dict.fromkeys(r["robot"] for r in rows):
        mine = [r for r in rows if r["robot"] == robot]
        heights = sorted({r["max_height"] for r in mine})
        steps = sorted({r["step_size"] for r in mine})
        grid = np.full((len(heights), len(steps)), np.nan)
        for r in mine:
            grid[heights.index(r["max_height"]), steps.index(r["step_size"])] = r["sr"]
        fig, ax = plt.subplots(figsize=(1.5 + 0.8 * len(steps), 1.2 + 0.6 * len(heights)))
        image = ax.imshow(grid, origin="lower", vmin=0, vmax=1, cmap="viridis", aspect="auto")
        ax.set_xticks(range(len(steps)), [f"{s:g}" for s in steps])
        ax.set_yticks(range(len(heights)), [f"{h:g}" for h in heights])
        for i in range(len(heights)):
            for j in range(len(steps)):
                if np.isfinite(grid[i, j]):
                    ax.text(j, i, f"{grid[i, j]:.2f}", ha="center", va="center",
                            color="white" if grid[i, j] < 0.6 else "black", fontsize=8)
        ax.set_xlabel("step size (m)")
        ax.set_ylabel("max height (m)")
        ax.set_title(f"{title}: {robot}")
        fig.colorbar(image, ax=ax, label="SR*")
        paths.append(_save(fig, out / f"stairs_{robot}.png"))
    return paths


def plot_tracking(rows, out: Path, title: str) -> list[Path]:
    """One rendered RMSE table per payload (the layout of the paper's two hardware tables)."""
    plt = _pyplot()
    paths = []
    for payload in dict.fromkeys(r["payload"] for r in rows):
        mine = [r for r in rows if r["payload"] == payload]
        cells = [[r["robot"], r["terrain"], *(f"{r[c]:.4f}" for c in RMSE_COLUMNS), str(r["falls"])] for r in mine]
        fig, ax = plt.subplots(figsize=(8.5, 0.6 + 0.35 * (len(cells) + 1)))
        ax.axis("off")
        table = ax.table(cellText=cells, colLabels=["robot", "terrain", *RMSE_HEADERS, "falls"], loc="center",
                         cellLoc="center")
        table.scale(1, 1.3)
        ax.set_title(f"{title}: RMSE, payload {payload:g} kg", fontsize=10)
        tag = f"{payload:g}".replace(".", "p")
        paths.append(_save(fig, out / f"tracking_payload_{tag}kg.png"))
    return paths


PLOTTERS = {"success": plot_success, "sweep": plot_sweep, "stairs": plot_stairs, "tracking": plot_tracking}


def plot_rows(protocol: str, rows, out: Path, title: str) -> list[Path]:
    return PLOTTERS[protocol](rows, Path(out), title)
