"""`ppal compare`: the shipped controllers' evaluation reports side by side, in the layout of the paper's results.

Reads each controller directory's evaluation/*/results.json (written by `ppal export --evaluate`) and
writes one Markdown page: tracking and estimation RMSE on ANYmal C (flat and rough, 0 and 6 kg) beside the
paper's hardware numbers, SR* on flat ground, and the stair grid. Nothing is re-run.
"""

from __future__ import annotations

from pathlib import Path

from diagrams.commands.output import add_json_flag, emit


def register(subparsers) -> None:
    p = subparsers.add_parser("compare", help="the shipped controllers' evaluations side by side (paper layout)",
                              description=__doc__.splitlines()[0])
    p.add_argument("controllers", type=Path, nargs="*",
                   help="exported controller directories (default: every checkpoints/<variant>/, "
                        "checkpoints/<variant>_terrain/ and checkpoints/<variant>_pose/ with evaluation "
                        "reports, in the order moral, moral_blind, moral_plus, ppal, each flat one before "
                        "its terrain and stand-pose ones)")
    p.add_argument("--out", type=Path, default=None, help="write the Markdown page here (default: print it)")
    add_json_flag(p)
    p.set_defaults(func=run)


def default_controllers() -> list[Path]:
    """The repository's shipped controllers that have evaluation reports, in the variants' order, each
    variant's flat directory before its terrain and stand-pose ones (diagrams/default_controller.SHIPPED_SUFFIXES)."""
    from diagrams.default_controller import CHECKPOINTS_DIR, SHIPPED_SUFFIXES
    from systems.variants import VARIANTS

    names = [v + suffix for v in VARIANTS for suffix in SHIPPED_SUFFIXES]
    found = [CHECKPOINTS_DIR / n for n in names if (CHECKPOINTS_DIR / n / "evaluation").is_dir()]
    # Relative to the working directory where it lies below it, so a committed page names no machine's paths.
    return [d.relative_to(Path.cwd()) if d.is_relative_to(Path.cwd()) else d for d in found]


def run(args) -> int:
    from training.evaluation.compare import comparison_markdown, load_shipped, write_comparison

    directories = list(args.controllers) or default_controllers()
    if not directories:
        raise ValueError("controllers: none given and no checkpoints/<variant>/evaluation/ in the repository")
    controllers = [load_shipped(d) for d in directories]
    if args.out is not None:
        write_comparison(controllers, args.out)
        human = f"comparison of {len(directories)} controller(s) written to {args.out}"
    else:
        human = comparison_markdown(controllers)
    emit({"controllers": [{"directory": str(c.directory), "variant": c.variant, "samples": c.samples,
                           "evaluations": sorted(c.results)} for c in controllers],
          "out": None if args.out is None else str(args.out)}, args.json, human)
    return 0
