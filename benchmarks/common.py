"""Helpers shared by benchmarks: timing with repeats, and JSON/human output."""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time


def parser(description: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--json", action="store_true", help="print one JSON object and nothing else on stdout")
    p.add_argument("--repeats", type=int, default=3, help="timed repeats per case; the median is reported")
    return p


def median_seconds(fn, repeats: int) -> float:
    """Median wall time of `fn()` over `repeats` calls (fn does its own setup outside the timing)."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def machine() -> dict:
    from importlib.metadata import version

    return {"cpu_count": os.cpu_count(), "python": platform.python_version(), "machine": platform.machine(),
            "drake": version("drake")}


def report(result: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(result))
    else:
        print(json.dumps(result, indent=2))
