"""`ppal terrain`: render a terrain's height map, with a robot's scan points, to a PNG."""

from __future__ import annotations

from pathlib import Path

from diagrams.commands.output import add_json_flag, emit


def register(subparsers) -> None:
    p = subparsers.add_parser("terrain", help="render a terrain's height map to a PNG",
                              description=__doc__.splitlines()[0])
    p.add_argument("--kind", default="hilly", help="flat, slope, stairs or hilly (default hilly)")
    p.add_argument("--seed", type=int, default=0, help="seed of the parameter draw (default 0)")
    p.add_argument("--sr", type=float, default=0.1, help="sampling range in (0, 1] (default 0.1: easy)")
    p.add_argument("--robot", default="a1", help="draw this robot's scan points at the spawn pose (default a1)")
    p.add_argument("--png", type=Path, default=Path("terrain.png"), help="output PNG (default terrain.png)")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    import dataclasses

    import numpy as np

    from models.reference_robots import reference_robot
    from models.terrain.factory import sample_terrain_config, terrain_from_config
    from models.terrain.render import render_terrain_png

    config = sample_terrain_config(args.kind, args.sr, np.random.default_rng(args.seed))
    terrain = terrain_from_config(args.kind, config)
    args.png.parent.mkdir(parents=True, exist_ok=True)
    render_terrain_png(terrain, args.png, morphology=reference_robot(args.robot))
    result = {"kind": args.kind, "seed": args.seed, "sr": args.sr, "robot": args.robot, "png": str(args.png),
              "parameters": dataclasses.asdict(config), "spawn_height": terrain.spawn_height()}
    emit(result, args.json, f"{args.kind} terrain (seed {args.seed}, SR {args.sr}) written to {args.png}")
    return 0
