"""`ppal tracking-floor`: the tracking RMSE no controller can beat on an evaluation's command streams.

Replays the command streams of `ppal evaluate`'s segments (the same seeds) through an ideal tracker
that accelerates at a limit (by default the friction limit mu g) and prints its RMSE: the part of a
report's all-samples RMSE that the command jumps force on any robot (training/evaluation/tracking_floor.py).
"""

from __future__ import annotations

from diagrams.commands.output import add_json_flag, comma_floats, emit


def _positive_floats(flag: str, text: str) -> list[float]:
    try:
        values = comma_floats(text)
    except ValueError:
        raise ValueError(f"{flag}: expected comma-separated numbers > 0, got {text!r}") from None
    if not values or not all(v > 0 and v < float("inf") for v in values):
        raise ValueError(f"{flag}: expected comma-separated finite numbers > 0, got {text!r}")
    return values


def register(subparsers) -> None:
    p = subparsers.add_parser("tracking-floor", help="the tracking RMSE an ideal, acceleration-limited robot gets "
                              "on an evaluation's command streams", description=__doc__.splitlines()[0])
    p.add_argument("--range-fraction", type=float, default=1.0,
                   help="fraction of the training command ranges, in (0, 1] (default 1, as `ppal evaluate`)")
    p.add_argument("--segments", type=int, default=100, help="segments (default 100; the tracking protocol: 15)")
    p.add_argument("--seconds", type=float, default=20.0, help="seconds per segment (default 20)")
    p.add_argument("--seed", type=int, default=0, help="base seed of the evaluation (default 0)")
    p.add_argument("--friction", type=float, default=0.7,
                   help="ground friction coefficient; the default acceleration limit is friction x g (default 0.7)")
    p.add_argument("--accel", default=None,
                   help="comma-separated linear acceleration limits, m/s^2 (default: friction x g)")
    p.add_argument("--yaw-accel", default=None,
                   help="comma-separated yaw acceleration limits, rad/s^2, paired with --accel (one value: for "
                        "every --accel); without it no v_yaw floor")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from systems.velocity_command_source import CommandRanges
    from training.evaluation.protocols import protocol_config, segment_seed
    from training.evaluation.tracking_floor import GRAVITY, tracking_floor

    if args.segments < 1:
        raise ValueError(f"--segments: must be >= 1, got {args.segments}")
    if not (0 < args.friction < float("inf")):
        raise ValueError(f"--friction: must be a finite number > 0, got {args.friction}")
    config = protocol_config("success", range_fraction=args.range_fraction, segment_seconds=args.seconds,
                             seed=args.seed, segments=args.segments)
    accels = [args.friction * GRAVITY] if args.accel is None else _positive_floats("--accel", args.accel)
    yaws = [None] * len(accels)
    if args.yaw_accel is not None:
        yaws = _positive_floats("--yaw-accel", args.yaw_accel)
        if len(yaws) == 1:
            yaws = yaws * len(accels)
        if len(yaws) != len(accels):
            raise ValueError(f"--yaw-accel: give one value or one per --accel ({len(accels)}), got {len(yaws)}")
    ranges = CommandRanges(range_fraction=config.range_fraction, zero_fraction=config.zero_fraction,
                           resample_period=config.resample_period)
    seeds = [segment_seed(config.seed, j) for j in range(config.segments)]
    floors = [tracking_floor(ranges, seeds, a, w, seconds=config.segment_seconds, check_period=config.check_period)
              for a, w in zip(accels, yaws)]
    result = {"range_fraction": config.range_fraction, "segments": config.segments, "seed": config.seed,
              "seconds": config.segment_seconds, "resample_period": config.resample_period, "floors": floors}
    lines = [(f"tracking floor over {config.segments} segments of {config.segment_seconds:g} s at "
             f"{config.range_fraction:g} of the command ranges (seed {config.seed}):")]
    for f in floors:
        yaw = "" if f["yaw_acceleration"] is None else f", v_yaw {f['v_yaw']:.3f} at {f['yaw_acceleration']:g} rad/s^2"
        lines.append(f"  {f['acceleration']:.2f} m/s^2: v_x {f['v_x']:.3f}, v_y {f['v_y']:.3f}, "
                     f"planar {f['planar']:.3f}{yaw}")
    emit(result, args.json, "\n".join(lines))
    return 0
