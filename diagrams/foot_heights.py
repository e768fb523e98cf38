"""How high and how long a closed loop's feet swing, sampled at the monitor's checks (``ppal simulate --json``).

A foot's height is the bottom of its foot sphere above the terrain under the sphere's centre, the
quantity the optional ``rewards.foot_clearance`` term reads (systems/reward_terms.py). A gait whose
feet stay within a centimetre or two of the ground catches the edge of any step higher than that,
which is why the stair grid fails (docs/training.md, "What we learned").

A swing is a run of samples in which the foot touches no ground (the plant's contact results, as
the reward's air-time term sees them), with contact before and after it. Its duration and apex tell
a stride from a tap: a trot swings each foot 2-3 times a second for 0.15-0.3 s, while a policy that
hops its feet 10-20 ms at a time, a centimetre high, has learnt to move without stepping. Sample at
the control period (``ppal simulate`` does, through :meth:`FootHeightRecorder.monitor`) or the
shortest swings fall between samples.

Where the diagram exports the controller's ``joint_position_command``, the recorder keeps the joint
targets too, and :func:`target_stats` says what drives the feet: how fast the targets change from
one control update to the next and at what frequency each leg's targets move. A stride moves them at
the gait frequency (a few Hz); every MorAL_blind we trained vibrates them at 16-20 Hz, with nearly all
of their power above :data:`HIGH_FREQUENCY_HZ` (docs/training.md, "What we learned").
"""

from __future__ import annotations

import math

import numpy as np

from models.morphology import LEG_NAMES
from systems.contacts import foot_centers_world, foot_contacts, summarize_contacts

THRESHOLDS_M = (0.02, 0.04)
"""Heights whose exceedance fraction the summary reports, m (the stair grid's lowest risers)."""

HIGH_FREQUENCY_HZ = 8.0
"""Above this a joint target's motion is vibration, not gait: trots and bounds cycle at 1.5-5 Hz."""


class FootHeightRecorder:
    """Records (t, the four foot heights and ground contacts, LEG_NAMES order) at every call of
    :meth:`accumulate`."""

    def __init__(self, diagram, sim):
        self._poses = diagram.GetOutputPort("body_poses")
        self._contact_results = diagram.GetOutputPort("contact_results")
        self._indices = sim.indices
        self._centres = np.array([sim.morphology.foot_sphere_center(leg) for leg in LEG_NAMES], float)
        self._radius = float(sim.morphology.foot_radius)
        self._terrain = sim.terrain
        self._targets = (diagram.GetOutputPort("joint_position_command")
                         if diagram.HasOutputPort("joint_position_command") else None)
        self.times, self.heights, self.contacts, self.targets = [], [], [], []

    def accumulate(self, context) -> None:
        centres = foot_centers_world(self._poses.Eval(context), self._indices, self._centres)
        self.times.append(float(context.get_time()))
        self.heights.append(centres[:, 2] - np.asarray(self._terrain.height(centres[:, :2]), float) - self._radius)
        self.contacts.append(foot_contacts(summarize_contacts(self._contact_results.Eval(context), self._indices),
                                           self._indices))
        if self._targets is not None:
            self.targets.append(self._targets.Eval(context).copy())

    def monitor(self, period: float):
        """A ``Simulator.set_monitor`` callback that accumulates at the end of the first simulator step
        at or after each multiple of `period` s from `period` on (not the spawn pose at 0, as the
        monitor's checks); it leaves the steps where they are (an AdvanceTo per sample would not)."""
        next_time = [period]

        def on_step(context):
            t = context.get_time()
            if t >= next_time[0] - 1e-9:
                self.accumulate(context)
                next_time[0] = (math.floor(t / period + 1e-6) + 1) * period
        return on_step

    def summary(self, schedule=None, until: float = math.inf) -> dict:
        """Per leg, over the samples up to `until` (e.g. a fall): median, 90th percentile and highest
        foot height (m), the fraction of samples above each of THRESHOLDS_M, the swings
        (:func:`swing_stats`) and, where the joint targets were recorded, ``joint_targets``
        (:func:`target_stats`); with a CommandSchedule the same per phase."""
        t = np.asarray(self.times, float)
        h = np.asarray(self.heights, float).reshape(-1, len(LEG_NAMES))
        c = np.asarray(self.contacts, bool).reshape(-1, len(LEG_NAMES))
        keep = t <= until + 1e-9
        t, h, c = t[keep], h[keep], c[keep]
        q = np.asarray(self.targets, float).reshape(-1, 3 * len(LEG_NAMES))[keep] if self.targets else None
        period = float(np.median(np.diff(t))) if len(t) > 1 else 0.0

        def block(rows):
            out = {**_stats(h[rows]), "swings": swing_stats(h[rows], c[rows], period)}
            if q is not None:
                out["joint_targets"] = target_stats(q[rows], period)
            return out

        out = {"legs": list(LEG_NAMES), **block(slice(None))}
        if schedule is not None:
            index = schedule.phase_index(t)
            out["phases"] = [{"name": p.name, **block(index == i)} for i, p in enumerate(schedule.phases)]
        return out


def swing_stats(heights: np.ndarray, contacts: np.ndarray, period: float) -> dict:
    """Per leg, the complete swings in evenly spaced samples (`period` s apart) of foot heights
    (n, 4) and ground contacts (n, 4): how many per second, their median duration (samples out of
    contact times `period`, s) and their median and highest apex (m). A swing cut by the start or end
    of the samples is not counted."""
    n = len(heights)
    seconds = n * period
    legs = {"per_second": [], "median_duration": [], "median_apex": [], "max_apex": []}
    for leg in range(heights.shape[1]):
        durations, apexes = [], []
        air = ~contacts[:, leg]
        # Runs of True in `air`: their starts and (exclusive) ends.
        edges = np.diff(np.concatenate([[0], air.astype(int), [0]]))
        for start, end in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
            if start > 0 and end < n:
                durations.append((end - start) * period)
                apexes.append(float(heights[start:end, leg].max()))
        legs["per_second"].append(len(durations) / seconds if seconds > 0 else None)
        legs["median_duration"].append(float(np.median(durations)) if durations else None)
        legs["median_apex"].append(float(np.median(apexes)) if apexes else None)
        legs["max_apex"].append(max(apexes) if apexes else None)
    return {"sample_period": period, **legs}


def target_stats(targets: np.ndarray, period: float) -> dict:
    """Per leg, from joint targets (n, 12; three joints a leg, LEG_NAMES order) sampled every `period`
    s: ``rms_change``, the rms change of the leg's targets from one sample to the next (rad);
    ``dominant_hz``, the peak of the summed power spectrum of its three mean-removed targets; and
    ``fraction_above_hz``, the share of that power above HIGH_FREQUENCY_HZ. None where there are
    fewer than 4 samples or the targets do not move."""
    legs = {"rms_change": [], "dominant_hz": [], "fraction_above_hz": []}
    n = len(targets)
    frequencies = np.fft.rfftfreq(n, period) if n >= 4 and period > 0 else None
    for leg in range(len(LEG_NAMES)):
        q = targets[:, 3 * leg:3 * leg + 3]
        power = (None if frequencies is None
                 else (np.abs(np.fft.rfft(q - q.mean(axis=0), axis=0)) ** 2).sum(axis=1)[1:])
        moving = power is not None and power.sum() > 1e-20
        legs["rms_change"].append(float(np.sqrt(np.mean(np.diff(q, axis=0) ** 2))) if n >= 2 else None)
        legs["dominant_hz"].append(float(frequencies[1:][np.argmax(power)]) if moving else None)
        legs["fraction_above_hz"].append(float(power[frequencies[1:] > HIGH_FREQUENCY_HZ].sum() / power.sum())
                                         if moving else None)
    return {"high_frequency_hz": HIGH_FREQUENCY_HZ, **legs}


def _stats(h: np.ndarray) -> dict:
    if len(h) == 0:
        return {"samples": 0, "median": None, "p90": None, "max": None,
                **{f"fraction_above_{x:g}": None for x in THRESHOLDS_M}}
    return {"samples": len(h), "median": np.median(h, axis=0).tolist(),
            "p90": np.percentile(h, 90, axis=0).tolist(), "max": h.max(axis=0).tolist(),
            **{f"fraction_above_{x:g}": float(np.mean(h > x)) for x in THRESHOLDS_M}}
