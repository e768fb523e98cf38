"""`ppal distill`: teach a student controller to act like a teacher checkpoint (DAgger).

The student's estimator is fitted to the true base velocity and morphology, and its
actor, reading those estimates, to the teacher's mean actions on the states the student
visits (training/distill.py). Its checkpoints start a PPO stage through
``runner.init_checkpoint``.
"""

from __future__ import annotations

from pathlib import Path

from diagrams.commands.output import add_json_flag, emit


def register(subparsers) -> None:
    from training.distill import DistillConfig

    d = DistillConfig()
    p = subparsers.add_parser("distill", help="teach a student controller to act like a teacher checkpoint (DAgger)",
                              description=__doc__.splitlines()[0])
    p.add_argument("teacher", type=Path, help="the teacher's checkpoint (a model_N.pt or policy.pt)")
    p.add_argument("--run-dir", type=Path, required=True, help="new directory for the student's checkpoints")
    p.add_argument("--config", default=None,
                   help="training config (shipped name or YAML) whose environment the rollouts use "
                        "(default: the one stored in the teacher's checkpoint)")
    p.add_argument("--rounds", type=int, default=d.rounds, help=f"DAgger rounds (default {d.rounds})")
    p.add_argument("--envs", type=int, default=d.num_envs, help=f"environments per round (default {d.num_envs})")
    p.add_argument("--steps", type=int, default=d.steps_per_env,
                   help=f"control steps per environment and round (default {d.steps_per_env})")
    p.add_argument("--epochs", type=int, default=d.epochs, help=f"fitting passes per round (default {d.epochs})")
    p.add_argument("--seed", type=int, default=d.seed, help=f"seed (default {d.seed})")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from systems.checkpoint import load_checkpoint
    from training.config import config_from_dict, load_config, named_config
    from training.distill import DistillConfig, distill

    if args.config is None:
        _, stored, _ = load_checkpoint(args.teacher)
        if not stored:
            raise ValueError(f"--config: {args.teacher} stores no training config; name one")
        train_config = config_from_dict(stored)
    else:
        path = Path(args.config)
        train_config = load_config(path) if path.suffix in (".yaml", ".yml") else named_config(args.config)
    config = DistillConfig(rounds=args.rounds, num_envs=args.envs, steps_per_env=args.steps, epochs=args.epochs,
                           seed=args.seed)
    row = distill(args.teacher, train_config, args.run_dir, config, log=(lambda m: None) if args.json else print)
    emit({"run_dir": str(args.run_dir), "last_round": row}, args.json,
         f"distilled {args.teacher} into {args.run_dir / 'checkpoints'} ({config.rounds} rounds)")
    return 0
