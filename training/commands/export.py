"""`ppal export`: ship a training run's checkpoint as checkpoints/<variant>/ (policy.pt, config, curves, notes).

See training/export.py for what is written. The default destination is the
repository's checkpoints/<variant>/, the directory `ppal simulate` and `ppal deploy`
load by default.
"""

from __future__ import annotations

from pathlib import Path

from diagrams.commands.output import add_json_flag, emit


def register(subparsers) -> None:
    p = subparsers.add_parser("export", help="ship a training run's checkpoint as checkpoints/<variant>/",
                              description=__doc__.splitlines()[0])
    p.add_argument("run_dir", type=Path, help="training run directory (config.yaml, metrics.jsonl, checkpoints/)")
    p.add_argument("--iteration", type=int, default=None, help="which checkpoint (default: the newest)")
    p.add_argument("--to", type=Path, default=None,
                   help="destination directory (default: the repository's checkpoints/<variant>/)")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    import yaml

    from diagrams.default_controller import CHECKPOINTS_DIR
    from training.export import export_run

    config = args.run_dir / "config.yaml"
    if not config.is_file():
        raise ValueError(f"run_dir: {args.run_dir} is not a training run directory (no config.yaml)")
    variant = yaml.safe_load(config.read_text())["env"]["variant"]
    destination = args.to if args.to is not None else CHECKPOINTS_DIR / variant
    summary = export_run(args.run_dir, destination, args.iteration)
    result = {"destination": str(destination), **summary}
    human = (f"exported {args.run_dir} ({summary['total_samples'] / 1e6:.2f} M samples over "
             f"{len(summary['stages'])} stage(s), {summary['total_wall_seconds'] / 3600:.1f} h) to {destination}")
    emit(result, args.json, human)
    return 0
