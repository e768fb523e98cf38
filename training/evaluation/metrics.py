"""Aggregates of segment results: SR* with a Wilson interval, RMSEs over pooled samples."""

from __future__ import annotations

import math

from training.evaluation.segment import ERROR_NAMES, TRACKING_NAMES


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95 % Wilson score interval of a success rate (nan, nan for n = 0)."""
    if n == 0:
        return float("nan"), float("nan")
    p = successes / n
    denominator = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denominator
    # At 0 and n successes the interval ends at 0 and 1 exactly; rounding would leave 1 - 1e-16, which
    # puts the rate itself outside its own interval.
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == n else min(1.0, centre + half)
    return low, high


def summarize(results) -> dict:
    """SR*, its interval, failure counts and RMSEs of a group of segment results."""
    n = len(results)
    successes = sum(bool(r.success) for r in results)
    low, high = wilson_interval(successes, n)
    samples = sum(r.samples for r in results)
    row = {"segments": n, "successes": successes, "sr": successes / n if n else float("nan"),
           "sr_low": low, "sr_high": high,
           "falls": sum(bool(r.failure) for r in results),
           "tracking_failures": sum(bool(r.tracking_failure) and not r.failure for r in results),
           "simulated_seconds": sum(r.simulated_seconds for r in results), "samples": samples}
    for name in ERROR_NAMES:
        total = sum(r.squared_errors[name] for r in results)
        row[f"rmse_{name}"] = math.sqrt(total / samples) if samples else float("nan")
    # The same RMSEs without each command's step response, and the part of them a per-interval offset
    # explains (training/evaluation/segment.py settled_error_sums).
    settled = sum(r.settled_samples for r in results)
    row["settled_samples"] = settled
    for name in TRACKING_NAMES:
        for kind, key in (("settled", "settled_squared_errors"), ("offset", "offset_squared_errors")):
            total = sum(getattr(r, key)[name] for r in results)
            row[f"rmse_{kind}_{name}"] = math.sqrt(total / settled) if settled else float("nan")
    return row
