"""`ppal analyse`: look inside a controller with Drake — graph, system properties, linearisation, Hn sensitivity.

Writes to --out: closed_loop.{dot,svg,png} and controller.{dot,svg,png} (pydot
+ Graphviz), properties.md, eigenvalues.png, heightmap_sensitivity.png,
analysis.json and report.md.
"""

from __future__ import annotations

from pathlib import Path

from diagrams.commands.output import add_json_flag, emit


def register(subparsers) -> None:
    from models.reference_robots import REFERENCE_ROBOTS

    p = subparsers.add_parser("analyse", help="graph, properties, linearisation and Hn sensitivity of a controller",
                              description=__doc__.splitlines()[0])
    p.add_argument("--checkpoint", type=Path, default=None, help="controller checkpoint (its variant is recorded)")
    p.add_argument("--variant", default=None,
                   help="variant (moral, moral_blind, moral_plus, ppal): must match the checkpoint; "
                        "without --checkpoint, freshly initialised networks of this variant")
    p.add_argument("--robot", default="anymal_c",
                   help=f"robot of the closed loop ({', '.join(REFERENCE_ROBOTS)}; default anymal_c)")
    p.add_argument("--out", type=Path, required=True, help="output directory")
    p.add_argument("--seed", type=int, default=0, help="seed of the sensitivity run (default 0)")
    p.add_argument("--settle-seconds", type=float, default=3.0,
                   help="seconds of standing before linearising (default 3)")
    p.add_argument("--sensitivity-seconds", type=float, default=2.0,
                   help="seconds of the run that gives the sensitivity's operating points (default 2)")
    p.add_argument("--no-linearise", action="store_true", help="skip the closed-loop linearisation")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    import sys

    from diagrams.analysis import analyse
    from models.reference_robots import reference_robot
    from systems.checkpoint import load_checkpoint
    from systems.networks import make_networks
    from systems.variants import variant

    if args.checkpoint is None and args.variant is None:
        raise ValueError("--checkpoint: give a checkpoint (or --variant for freshly initialised networks)")
    if args.seed < 0:
        raise ValueError(f"--seed: must be >= 0, got {args.seed}")
    if args.checkpoint is not None:
        if not args.checkpoint.exists():
            raise ValueError(f"--checkpoint: no such file {args.checkpoint}")
        networks, _, _ = load_checkpoint(args.checkpoint, expected_variant=args.variant)
    else:
        variant(args.variant)
        print(f"ppal analyse: no --checkpoint: {args.variant} with freshly initialised networks", file=sys.stderr)
        networks = make_networks(args.variant, args.seed)
    result = analyse(networks, reference_robot(args.robot), args.out,
                     checkpoint=None if args.checkpoint is None else str(args.checkpoint),
                     settle_seconds=args.settle_seconds, sensitivity_seconds=args.sensitivity_seconds,
                     seed=args.seed, linearise=not args.no_linearise)
    lin, s = result["linearisation"], result["sensitivity"]
    summary = {"variant": result["variant"], "robot": result["robot"], "checkpoint": result["checkpoint"],
               "systems": len(result["properties"]), "graph": result["graph"], "json": result["json"],
               "report": result["report"], "plots": result["plots"],
               "sensitivity": {k: v for k, v in s.items() if k != "scan_point_importance"}}
    if lin is not None:
        summary["linearisation"] = {k: lin[k] for k in ("method", "systems_without_autodiff", "period",
                                                          "state_dimension", "spectral_radius",
                                                          "spectral_radius_per_control_period", "verdict",
                                                          "equilibrium_residual", "standing")}
    human = [f"{result['variant']} on {result['robot']}: {len(result['properties'])} systems"]
    if lin is not None:
        human.append(f"closed loop ({lin['method']}, {lin['state_dimension']} states, {lin['period']:g} s map): "
                     f"spectral radius {lin['spectral_radius']:.6f} -> {lin['verdict']}")
    human.append(f"Hn sensitivity: RMS |da| per cm of scan noise {s['rms_action_per_cm']:.3g}")
    human.append(f"report: {result['report']}")
    emit(summary, args.json, "\n".join(human))
    return 0
