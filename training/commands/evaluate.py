"""`ppal evaluate`: run one of the paper's evaluation protocols on a controller checkpoint.

Protocols: success (SR* over random commands), sweep (SR* over added base mass,
push and friction on flat ground), stairs (SR* over a 5-step stair grid),
tracking (RMSE of velocity tracking and of the velocity estimate, flat/rough,
with and without a 6 kg payload). Writes results.json, results.csv,
segments.csv, PNG plots and report.md to --out. See docs/evaluation.md.
"""

from __future__ import annotations

import os
from pathlib import Path

from diagrams.commands.output import add_json_flag, comma_floats, comma_names, emit


def register(subparsers) -> None:
    from training.evaluation.protocols import DEFAULT_ROBOTS, PROTOCOLS

    p = subparsers.add_parser("evaluate", help="evaluate a controller checkpoint with the paper's protocols",
                              description=__doc__.splitlines()[0])
    p.add_argument("--checkpoint", type=Path, required=True, help="controller checkpoint (its variant is recorded)")
    p.add_argument("--protocol", required=True, choices=PROTOCOLS, help="which protocol to run")
    p.add_argument("--robots", default=None,
                   help="comma-separated reference robots or morphology YAML files (Morphology.save_yaml; "
                        "`ppal robots --save-yaml DIR`) (default: "
                        + "; ".join(f"{k}: {','.join(v)}" for k, v in DEFAULT_ROBOTS.items()) + ")")
    p.add_argument("--out", type=Path, required=True, help="output directory")
    p.add_argument("--config", type=Path, default=None,
                   help="YAML/JSON file of protocol config fields (flags below override it)")
    p.add_argument("--segments", type=int, default=None, help="segments per condition (default 100; tracking 15)")
    p.add_argument("--seconds", type=float, default=None, help="seconds per segment (default 20)")
    p.add_argument("--range-fraction", type=float, default=None,
                   help="fraction of the training command ranges (default 1; sweep 0.8)")
    p.add_argument("--seed", type=int, default=None, help="base seed (default 0)")
    p.add_argument("--time-step", type=float, default=None,
                   help="physics step, s (default: the step the checkpoint trained at, else 0.005); another one "
                        "checks that a gait is not a property of the step (benchmarks/time_step_convergence.py)")
    p.add_argument("--sweep", default=None, help="sweep: which of mass,push,friction (default all)")
    p.add_argument("--mass-fractions", default=None, help="sweep: added base mass as fractions of the base mass")
    p.add_argument("--push-speeds", default=None, help="sweep: push velocity kicks, m/s")
    p.add_argument("--frictions", default=None, help="sweep: ground friction coefficients")
    p.add_argument("--stair-heights", default=None, help="stairs: max heights, m")
    p.add_argument("--stair-steps", default=None, help="stairs: step sizes (tread), m")
    p.add_argument("--terrains", default=None, help="tracking: flat,rough (default both)")
    p.add_argument("--payloads", default=None, help="tracking: payload masses, kg (default 0,6)")
    p.add_argument("--workers", type=int, default=None,
                   help=f"worker processes (default: the CPU count, {os.cpu_count()})")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    add_json_flag(p)
    p.set_defaults(func=run)


def _overrides(args) -> dict:
    out = {}
    if args.config is not None:
        out.update(_read_config(args.config))
    flags = {"segments": args.segments, "segment_seconds": args.seconds, "range_fraction": args.range_fraction,
             "seed": args.seed, "time_step": args.time_step}
    lists = {"parameters": ("--sweep", args.sweep, comma_names),
             "added_mass_fractions": ("--mass-fractions", args.mass_fractions, comma_floats),
             "push_speeds": ("--push-speeds", args.push_speeds, comma_floats),
             "frictions": ("--frictions", args.frictions, comma_floats),
             "max_heights": ("--stair-heights", args.stair_heights, comma_floats),
             "step_sizes": ("--stair-steps", args.stair_steps, comma_floats),
             "terrains": ("--terrains", args.terrains, comma_names),
             "payloads": ("--payloads", args.payloads, comma_floats)}
    protocol_fields = {"sweep": {"parameters", "added_mass_fractions", "push_speeds", "frictions"},
                       "stairs": {"max_heights", "step_sizes"}, "tracking": {"terrains", "payloads"}}
    out.update({k: v for k, v in flags.items() if v is not None})
    for name, (flag, text, parse) in lists.items():
        if text is None:
            continue
        if name not in protocol_fields.get(args.protocol, set()):
            raise ValueError(f"{flag}: not an option of the {args.protocol} protocol")
        try:
            out[name] = parse(text)
        except ValueError as err:
            raise ValueError(f"{flag}: {err}") from None
    return out


def _read_config(path: Path) -> dict:
    import json

    import yaml

    text = path.read_text()
    data = json.loads(text) if path.suffix == ".json" else yaml.safe_load(text)
    if not isinstance(data, dict):
        raise ValueError(f"--config: {path} must hold a mapping of config fields")
    return data


def run(args) -> int:
    from training.evaluation import evaluate, protocol_config, write_evaluation

    if not args.checkpoint.exists():
        raise ValueError(f"--checkpoint: no such file {args.checkpoint}")
    workers = (os.cpu_count() or 1) if args.workers is None else args.workers
    if workers < 1:
        raise ValueError(f"--workers: must be >= 1, got {workers}")
    overrides = _overrides(args)
    config = protocol_config(args.protocol, **overrides)
    robots = None if args.robots is None else comma_names(args.robots)
    evaluation = evaluate(args.protocol, args.checkpoint, robots, config, workers=workers,
                          progress=not (args.no_progress or args.json))
    paths = write_evaluation(evaluation, args.out)
    result = {"protocol": evaluation.protocol, "variant": evaluation.variant, "checkpoint": str(args.checkpoint),
              "robots": evaluation.robots, "segments": len(evaluation.segments), "rows": evaluation.rows, **paths}
    lines = [f"{evaluation.variant} {evaluation.protocol}: {len(evaluation.segments)} segments"]
    for r in evaluation.rows:
        key = ", ".join(f"{k}={r[k]}" for k in r if k in ("robot", "parameter", "value", "max_height", "step_size",
                                                           "terrain", "payload"))
        lines.append(f"  {key}: SR* {r['sr']:.2f} [{r['sr_low']:.2f}, {r['sr_high']:.2f}]"
                     + (f", RMSE v_x {r['rmse_v_x']:.3f} v_y {r['rmse_v_y']:.3f} v_yaw {r['rmse_v_yaw']:.3f}"
                        f" (settled {r['rmse_settled_v_x']:.3f} {r['rmse_settled_v_y']:.3f} "
                        f"{r['rmse_settled_v_yaw']:.3f})" if evaluation.protocol == "tracking" else ""))
    lines.append(f"report: {paths['report']}")
    emit(result, args.json, "\n".join(lines))
    return 0
