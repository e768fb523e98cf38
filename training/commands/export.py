"""`ppal export`: ship a training run's checkpoint as checkpoints/<variant>/ (policy.pt, config, curves, notes).

See training/export.py for what is written. The default destination is the
repository's checkpoints/<variant>/, the directory `ppal simulate` and `ppal deploy`
load by default.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from diagrams.commands.output import add_json_flag, comma_names, emit


def register(subparsers) -> None:
    p = subparsers.add_parser("export", help="ship a training run's checkpoint as checkpoints/<variant>/",
                              description=__doc__.splitlines()[0])
    p.add_argument("run_dir", type=Path, nargs="?", default=None,
                   help="training run directory (config.yaml, metrics.jsonl, checkpoints/)")
    p.add_argument("--iteration", type=_iteration, default=None,
                   help="which checkpoint: an iteration, or 'best' for the best policy-mean probe's "
                        "(checkpoints/best.json, runner.keep_best); default: the newest")
    p.add_argument("--average", type=_iterations, default=None, metavar="ITERATIONS",
                   help="instead of one checkpoint: the mean of the weights of these checkpoints of the run "
                        "(comma-separated iterations, e.g. 250,275,300; the normalisers are the newest's; "
                        "training/weight_average.py)")
    p.add_argument("--to", type=Path, default=None,
                   help="destination directory (default: the repository's checkpoints/<variant>/)")
    p.add_argument("--evaluate", action="store_true",
                   help="also run the standard evaluations (training/export.py STANDARD_EVALUATIONS: SR* at 80 %% "
                        "and 100 %% of the command ranges on A1, Laikago, ANYmal C; tracking RMSE on flat ground) "
                        "into <destination>/evaluation/ and add their tables to the README; for a controller "
                        "trained on terrain also TERRAIN_EVALUATIONS: rough-terrain tracking and the stair grid")
    p.add_argument("--terrain", action="store_true",
                   help="with --evaluate or --reevaluate: run TERRAIN_EVALUATIONS also for a controller trained on "
                        "flat ground (the baseline the terrain-trained ones are compared with)")
    p.add_argument("--reevaluate", type=Path, default=None, metavar="DIR",
                   help="instead of exporting: run the evaluations again on the controller already shipped in DIR "
                        "(e.g. checkpoints/moral_plus after the evaluation code changed) and rewrite its README; "
                        "its weights and training record stay as they are")
    p.add_argument("--set-status", type=Path, default=None, metavar="DIR",
                   help="instead of exporting: replace the --status of the controller already shipped in DIR "
                        "(training.json, policy.pt's training record, the README's top); its weights and "
                        "evaluation reports stay as they are")
    p.add_argument("--only", type=comma_names, default=None, metavar="NAMES",
                   help="with --evaluate or --reevaluate: just these evaluations (comma-separated names of "
                        "STANDARD_EVALUATIONS and TERRAIN_EVALUATIONS, e.g. stairs,tracking_rough); the other "
                        "reports in the destination are kept")
    p.add_argument("--segments", type=int, default=None,
                   help="with --evaluate or --reevaluate: segments per row (default: the protocols' 100 / 15)")
    p.add_argument("--seconds", type=float, default=None,
                   help="with --evaluate or --reevaluate: seconds per segment (default 20)")
    p.add_argument("--workers", type=int, default=None,
                   help="with --evaluate or --reevaluate: worker processes (default: CPU count)")
    p.add_argument("--status", default=None, metavar="TEXT",
                   help="a one-paragraph verdict shown at the top of the README and kept in training.json "
                        "(e.g. 'partial: trained on 40 %% of the command ranges'); it survives --evaluate")
    add_json_flag(p)
    p.set_defaults(func=run)


def _iteration(text: str) -> int | str:
    if text == "best":
        return text
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer or 'best', got {text!r}") from None


def _iterations(text: str) -> list[int]:
    try:
        return [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be comma-separated integers, got {text!r}") from None


def run(args) -> int:
    import yaml

    from diagrams.default_controller import CHECKPOINTS_DIR
    from training.export import export_run

    if args.set_status is not None:
        return _set_status(args)
    if args.reevaluate is not None:
        return _reevaluate(args)
    if args.run_dir is None:
        raise ValueError("run_dir: required (or --reevaluate DIR to evaluate a shipped controller again)")
    if args.only is not None and not args.evaluate:
        raise ValueError("--only: only with --evaluate or --reevaluate")
    config = args.run_dir / "config.yaml"
    if not config.is_file():
        raise ValueError(f"run_dir: {args.run_dir} is not a training run directory (no config.yaml)")
    variant = yaml.safe_load(config.read_text())["env"]["variant"]
    destination = args.to if args.to is not None else CHECKPOINTS_DIR / variant
    if args.to is None and destination.is_relative_to(Path.cwd()):
        destination = destination.relative_to(Path.cwd())  # the committed README and reports name it so
    if not args.evaluate and (args.segments is not None or args.seconds is not None or args.workers is not None
                              or args.terrain):
        raise ValueError("--segments/--seconds/--workers/--terrain: only with --evaluate or --reevaluate")
    summary = export_run(args.run_dir, destination, args.iteration, args.status, args.average)
    result = {"destination": str(destination), **summary}
    if args.evaluate:
        result["evaluation"] = _evaluate(args, destination)
    human = (f"exported {args.run_dir} ({summary['total_samples'] / 1e6:.2f} M samples over "
             f"{len(summary['stages'])} stage(s), {summary['total_wall_seconds'] / 3600:.1f} h) to {destination}")
    if args.evaluate:
        human += f"\nevaluation reports in {destination / 'evaluation'}; tables in {destination / 'README.md'}"
    emit(result, args.json, human)
    return 0


def _evaluate(args, destination) -> dict:
    """The shipped-controller evaluations --evaluate and --reevaluate run, as their flags ask."""
    from training.export import evaluate_shipped

    return evaluate_shipped(destination, args.segments, args.seconds, args.workers, progress=not args.json,
                            terrain=True if args.terrain else None, only=args.only)


def _reevaluate(args) -> int:
    if (args.run_dir is not None or args.iteration is not None or args.to is not None or args.status is not None
            or args.average is not None):
        raise ValueError("--reevaluate: evaluates a shipped controller in place; run_dir, --iteration, --average, "
                         "--to and --status are for an export")
    destination = args.reevaluate
    evaluation = _evaluate(args, destination)
    result = {"destination": str(destination), "evaluation": evaluation}
    emit(result, args.json, f"evaluation reports in {destination / 'evaluation'} ({', '.join(evaluation)}); "
                            f"tables in {destination / 'README.md'}")
    return 0


def _set_status(args) -> int:
    from training.export_readme import set_status

    others = [flag for flag, value in [("run_dir", args.run_dir), ("--iteration", args.iteration),
                                       ("--average", args.average), ("--to", args.to),
                                       ("--reevaluate", args.reevaluate), ("--evaluate", args.evaluate or None),
                                       ("--only", args.only), ("--terrain", args.terrain or None)]
              if value is not None]
    if others or args.status is None:
        raise ValueError("--set-status: needs --status TEXT ('' clears it) and nothing else: it edits a shipped "
                         f"controller's verdict in place (got {', '.join(others) or 'no --status'})")
    summary = set_status(args.set_status, args.status)
    emit({"destination": str(args.set_status), "status": summary["status"]}, args.json,
         f"status of {args.set_status} set; weights and evaluation reports unchanged")
    return 0
