"""Batch-1 latency of the actor and estimator: torch vs numpy copies (the LeafSystems use numpy float32).

For each network (PPAL actor 185 -> 512 -> 256 -> 128 -> 12, estimator
270 -> 512 -> 256 -> 64 -> 20), in the same run: torch float32 under
``torch.inference_mode`` with one thread, and :class:`systems.checkpoint.NumpyMLP`
in float64 and float32. Each call is timed alone (perf_counter_ns) after a
warm-up; p50 and p99 are in microseconds.
"""

from __future__ import annotations

import time

import numpy as np
import torch

from benchmarks.common import machine, parser, report
from systems.checkpoint import NumpyMLP
from systems.networks import make_networks


def _percentiles_us(fn, x, calls: int, warmup: int = 200) -> dict:
    for _ in range(warmup):
        fn(x)
    times = np.empty(calls)
    for i in range(calls):
        start = time.perf_counter_ns()
        fn(x)
        times[i] = time.perf_counter_ns() - start
    return {"p50_us": round(float(np.percentile(times, 50)) / 1e3, 2),
            "p99_us": round(float(np.percentile(times, 99)) / 1e3, 2)}


def _cases(mlp, calls: int) -> dict:
    rng = np.random.default_rng(0)
    x64 = rng.standard_normal(mlp.input_size)
    x32 = torch.as_tensor(x64, dtype=torch.float32)
    numpy64, numpy32 = NumpyMLP.from_torch(mlp, np.float64), NumpyMLP.from_torch(mlp, np.float32)

    def torch_call(x):
        with torch.inference_mode():
            return mlp(x)

    def torch_from_numpy(x):
        # what a LeafSystem would pay: Drake's float64 vector in, numpy out
        with torch.inference_mode():
            return mlp(torch.from_numpy(x).float()).numpy()

    return {"torch_float32": _percentiles_us(torch_call, x32, calls),
            "torch_float32_from_numpy": _percentiles_us(torch_from_numpy, x64, calls),
            "numpy_float64": _percentiles_us(numpy64, x64, calls),
            "numpy_float32": _percentiles_us(numpy32, x64.astype(np.float32), calls)}


def main(argv=None) -> None:
    p = parser(__doc__.splitlines()[0])
    p.add_argument("--calls", type=int, default=5000, help="timed calls per case")
    args = p.parse_args(argv)
    torch.set_num_threads(1)  # a simulation worker runs one thread; batch-1 gains nothing from more
    networks = make_networks("ppal", seed=0).eval()
    result = {"benchmark": "network_latency", "machine": machine(), "calls": args.calls,
              "torch_threads": torch.get_num_threads(),
              "actor": _cases(networks.actor.mlp, args.calls),
              "estimator": _cases(networks.estimator.mlp, args.calls)}
    for net in ("actor", "estimator"):
        r = result[net]
        for dtype in ("float64", "float32"):
            r[f"speedup_p50_numpy_{dtype}_vs_torch"] = round(
                r["torch_float32"]["p50_us"] / r[f"numpy_{dtype}"]["p50_us"], 2)
    report(result, args.json)


if __name__ == "__main__":
    main()
