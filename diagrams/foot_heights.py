"""How high a closed loop's feet swing, sampled at the monitor's checks (``ppal simulate --json``).

A foot's height is the bottom of its foot sphere above the terrain under the sphere's centre, the
quantity the optional ``rewards.foot_clearance`` term reads (systems/reward_terms.py). A gait whose
feet stay within a centimetre or two of the ground catches the edge of any step higher than that,
which is why the stair grid fails (docs/training.md, "What we learned").
"""

from __future__ import annotations

import math

import numpy as np

from models.morphology import LEG_NAMES

THRESHOLDS_M = (0.02, 0.04)
"""Heights whose exceedance fraction the summary reports, m (the stair grid's lowest risers)."""


class FootHeightRecorder:
    """Records (t, the four foot heights, LEG_NAMES order) at every call of :meth:`accumulate`."""

    def __init__(self, diagram, sim):
        self._poses = diagram.GetOutputPort("body_poses")
        self._bodies = [int(b) for b in sim.indices.shank_body_indices]
        self._centres = [np.asarray(sim.morphology.foot_sphere_center(leg), float) for leg in LEG_NAMES]
        self._radius = float(sim.morphology.foot_radius)
        self._terrain = sim.terrain
        self.times, self.heights = [], []

    def accumulate(self, context) -> None:
        poses = self._poses.Eval(context)
        centres = np.array([poses[b].multiply(c) for b, c in zip(self._bodies, self._centres)])
        self.times.append(float(context.get_time()))
        self.heights.append(centres[:, 2] - np.asarray(self._terrain.height(centres[:, :2]), float) - self._radius)

    def summary(self, schedule=None, until: float = math.inf) -> dict:
        """Per leg, over the samples up to `until` (e.g. a fall): median, 90th percentile and highest
        foot height (m), and the fraction of samples above each of THRESHOLDS_M; with a CommandSchedule
        the same per phase."""
        t = np.asarray(self.times, float)
        h = np.asarray(self.heights, float).reshape(-1, len(LEG_NAMES))
        keep = t <= until + 1e-9
        t, h = t[keep], h[keep]
        out = {"legs": list(LEG_NAMES), **_stats(h)}
        if schedule is not None:
            index = schedule.phase_index(t)
            out["phases"] = [{"name": p.name, **_stats(h[index == i])} for i, p in enumerate(schedule.phases)]
        return out


def _stats(h: np.ndarray) -> dict:
    if len(h) == 0:
        return {"samples": 0, "median": None, "p90": None, "max": None,
                **{f"fraction_above_{x:g}": None for x in THRESHOLDS_M}}
    return {"samples": len(h), "median": np.median(h, axis=0).tolist(),
            "p90": np.percentile(h, 90, axis=0).tolist(), "max": h.max(axis=0).tolist(),
            **{f"fraction_above_{x:g}": float(np.mean(h > x)) for x in THRESHOLDS_M}}
