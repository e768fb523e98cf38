"""training_curve.png of a shipped controller (training/export.py): each stage's per-iteration metrics
against cumulative samples, stage boundaries dashed."""

from __future__ import annotations

from pathlib import Path

import numpy as np

SMOOTHING = 20
"""Iterations of the running mean drawn over the raw curves."""


def _running_mean(y: np.ndarray, window: int) -> np.ndarray:
    """Trailing mean over up to `window` points (shorter at the start)."""
    c = np.concatenate([[0.0], np.cumsum(y)])
    n = np.arange(1, len(y) + 1)
    lo = np.maximum(0, n - window)
    return (c[n] - c[lo]) / (n - lo)


def plot_training_curve(stages: list, path: Path) -> Path:
    """training_curve.png: per-iteration metrics against cumulative samples, stage boundaries dashed."""
    from training.evaluation.plots import _pyplot, _save

    plt = _pyplot()
    panels = [("reward per step: tracking", ("reward/lin_vel", "reward/ang_vel")),
              ("reward per step: total, as trained", ("reward/total_per_step",)),
              ("fraction of the commanded motion achieved (dots: policy mean)",
               ("tracking/planar_speed_ratio", "tracking/yaw_rate_ratio",
                "policy_mean/planar_speed_ratio", "policy_mean/yaw_rate_ratio")),
              ("penalty curriculum k_c", ("curriculum/penalty_scale",)),
              ("episode length (s)", ("episode/length_s",)),
              ("early-terminated fraction (all; by self-collision)",
               ("episode/terminated_fraction", "episode/terminated_by/self_collision")),
              ("learning rate", ("policy/learning_rate",)),
              ("action std / estimator loss", ("policy/action_std", "loss/estimator"))]
    fig, axes = plt.subplots(4, 2, figsize=(10, 10.5), sharex=True)
    offset, boundaries, labelled = 0, [], set()
    for s in stages:
        n = s.samples_per_iteration
        for ax, (title, keys) in zip(axes.flat, panels):
            for key, colour in zip(keys, ("tab:blue", "tab:orange") * 2):
                pts = [(offset + r["iteration"] * n, r[key]) for r in s.metrics
                       if isinstance(r.get(key), (int, float)) and np.isfinite(r[key])]
                if pts and key.startswith("policy_mean/"):  # a probe every few iterations: each one shown
                    x, y = np.array(pts).T
                    ax.plot(x / 1e6, y, "o-", color=colour, ms=3, lw=0.8, mfc="white",
                            label=None if key in labelled else "mean " + key.split("/")[-1])
                    labelled.add(key)
                elif pts:
                    x, y = np.array(pts).T
                    # Per-iteration values are noisy (a few thousand samples each): raw faint, a running
                    # mean over SMOOTHING iterations on top.
                    ax.plot(x / 1e6, y, color=colour, lw=0.5, alpha=0.3)
                    ax.plot(x / 1e6, _running_mean(y, SMOOTHING), color=colour, lw=1.2,
                            label=None if key in labelled else key.split("/")[-1])
                    labelled.add(key)
            ax.set_title(title, fontsize=9)
        offset += len(s.metrics) * n
        boundaries.append(offset)
    for ax in axes.flat:
        for b in boundaries[:-1]:
            ax.axvline(b / 1e6, color="grey", ls="--", lw=0.8)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    axes.flat[6].set_yscale("log")
    axes.flat[7].set_yscale("log")
    for ax in axes[-1]:
        ax.set_xlabel("samples (millions)")
    fig.suptitle(f"{stages[-1].config['env']['variant']}: " + " -> ".join(s.run_dir.name for s in stages), fontsize=10)
    fig.tight_layout()
    return _save(fig, path)
