"""`ppal train`: PPO over a process pool (or a Ray cluster) of simulation Diagrams.

A run starts from a shipped config (training/configs: moral, moral_blind,
moral_plus, ppal, smoke) or a YAML file, with command-line overrides, and
writes everything to its run directory (see training/runner.py).
``--resume RUN_DIR`` continues a run from its newest checkpoint with the
config it was started with (only ``--iterations``, ``--checkpoint-every``,
the worker placement options, ``--mean-probe-every`` and ``--keep-models-every`` may change).
Ctrl-C (SIGINT) or SIGTERM stops cleanly after writing a checkpoint, also when
the run was started in the background (``nohup ppal train ... &``), where the
shell starts it with SIGINT ignored.
"""

import argparse
import contextlib
import dataclasses
import signal
import time
from pathlib import Path

from diagrams.commands.output import add_json_flag, comma_names, emit


def register(subparsers) -> None:
    p = subparsers.add_parser("train", help="train a controller with PPO over a pool of simulation Diagrams",
                              description=__doc__.splitlines()[0])
    p.add_argument("--config", default="moral_plus",
                   help="shipped config name (moral, moral_blind, moral_plus, ppal, smoke) or a YAML file "
                        "(default moral_plus; 'smoke' runs 2 iterations in well under a minute)")
    p.add_argument("--run-dir", type=Path, default=None, help="run directory (default runs/<name>_<time>)")
    p.add_argument("--resume", type=Path, default=None, metavar="RUN_DIR",
                   help="continue the run in RUN_DIR from its newest checkpoint")
    p.add_argument("--iterations", type=int, default=None, help="total iterations to reach")
    p.add_argument("--envs", type=int, default=None, help="environments in total")
    p.add_argument("--steps", type=int, default=None, help="control steps per environment per iteration")
    p.add_argument("--workers", type=int, default=None, help="rollout worker processes / Ray actors")
    p.add_argument("--backend", choices=("process", "ray"), default=None, help="where workers run (default process)")
    p.add_argument("--ray-address", default=None, help="join this Ray cluster (with --backend ray)")
    p.add_argument("--vectorized", action=argparse.BooleanOptionalAction, default=None,
                   help="step each worker's environments together in shared plants (env.vectorized); an execution "
                        "setting like --workers, so a resumed run may change it")
    p.add_argument("--seed", type=int, default=None, help="seed of every random draw")
    p.add_argument("--variant", default=None, help="controller variant (overrides the config's env.variant)")
    p.add_argument("--robots", default=None, help="comma-separated reference robots (overrides env.robots)")
    p.add_argument("--terrains", default=None, help="comma-separated terrain kinds (overrides env.terrain_kinds)")
    p.add_argument("--checkpoint-every", type=int, default=None, help="iterations between checkpoints")
    p.add_argument("--init-checkpoint", default=None, metavar="MODEL",
                   help="start from this model checkpoint's networks (fresh optimiser and curricula)")
    p.add_argument("--mean-probe-every", type=int, default=None, metavar="N",
                   help="every N iterations, log the policy mean's tracking without action noise (policy_mean/* "
                        "in metrics.jsonl; runner.mean_probe_every); observes only, so a resumed run may change it")
    p.add_argument("--keep-models-every", type=int, default=None, metavar="N",
                   help="also keep the model file of every N-th iteration from pruning, as members for ppal export "
                        "--average (runner.keep_models_every); prunes only, so a resumed run may change it")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--no-tensorboard", action="store_true", help="no TensorBoard event files")
    add_json_flag(p)
    p.set_defaults(func=run)


def _resolve(args):
    from training.config import load_config, named_config, resume_config, validate

    if args.resume is not None:
        forbidden = [name for name in ("envs", "steps", "seed", "variant", "robots", "terrains", "init_checkpoint")
                     if getattr(args, name) is not None]
        if forbidden:
            raise ValueError(f"--resume: the run keeps its config; cannot change --{', --'.join(n.replace('_', '-') for n in forbidden)}")
        config = resume_config(args.resume)
    else:
        path = Path(args.config)
        config = load_config(path) if path.suffix in (".yaml", ".yml") else named_config(args.config)
    env, runner = config.env, config.runner
    if args.variant is not None:
        env = dataclasses.replace(env, variant=args.variant)
    if args.robots is not None:
        env = dataclasses.replace(env, robots=comma_names(args.robots))
    if args.terrains is not None:
        env = dataclasses.replace(env, terrain_kinds=comma_names(args.terrains))
    if args.vectorized is not None:
        env = dataclasses.replace(env, vectorized=args.vectorized)
    overrides = {"iterations": args.iterations, "num_envs": args.envs, "steps_per_env": args.steps,
                 "workers": args.workers, "backend": args.backend, "ray_address": args.ray_address,
                 "seed": args.seed, "checkpoint_every": args.checkpoint_every,
                 "mean_probe_every": args.mean_probe_every, "keep_models_every": args.keep_models_every,
                 "init_checkpoint": None if args.init_checkpoint is None else str(args.init_checkpoint)}
    runner = dataclasses.replace(runner, **{k: v for k, v in overrides.items() if v is not None})
    if args.no_progress or args.json:
        runner = dataclasses.replace(runner, progress=False)
    if args.no_tensorboard:
        runner = dataclasses.replace(runner, tensorboard=False)
    config = dataclasses.replace(config, env=env, runner=runner)
    validate(config)
    return config


@contextlib.contextmanager
def _stop_cleanly_on_signals(runner, log):
    """While the run trains, SIGINT and SIGTERM stop it after the iteration under way, with a checkpoint
    of it; a second signal stops at once (KeyboardInterrupt), keeping the last checkpoint written. The
    previous handlers come back afterwards.

    Why explicit: a shell starts a background job (`nohup ppal train ... &`) with SIGINT ignored and
    Python keeps it ignored, so `kill -INT` did nothing; SIGTERM (`kill`, a batch scheduler's stop)
    killed the run without a checkpoint of its last iterations and left the workers behind."""
    def handle(signum, frame):
        if runner.stop_requested:
            raise KeyboardInterrupt(signal.Signals(signum).name)
        runner.request_stop()
        # The iteration under way may already be counted (the signal can land between its update and its
        # checkpoint), so name what is done, not a number that may be one ahead of the checkpoint.
        log(f"{signal.Signals(signum).name}: stopping after the iteration under way with a checkpoint "
            f"({runner.iteration} done so far; signal again to stop now)")

    previous = {s: signal.signal(s, handle) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


def run(args) -> int:
    import sys

    from training.checkpoint_files import checkpoint_file, latest_checkpoint
    from training.runner import Runner

    config = _resolve(args)
    if args.resume is not None:
        run_dir = args.resume
    else:
        run_dir = args.run_dir or Path("runs") / f"{config.name}_{time.strftime('%Y%m%d-%H%M%S')}"
        if (Path(run_dir) / "config.yaml").exists():
            raise ValueError(f"--run-dir: {run_dir} already holds a run; use --resume {run_dir} to continue it")
    log = (lambda message: print(f"ppal train: {message}", file=sys.stderr))
    with Runner(config, run_dir, resume=args.resume is not None, log=log) as runner:
        try:
            with _stop_cleanly_on_signals(runner, log):
                summary = runner.train()
        except KeyboardInterrupt:  # a second signal: an update may be half done, so keep the last checkpoint
            i = latest_checkpoint(run_dir)
            summary = {"iterations": runner.iteration, "run_dir": str(run_dir), "interrupted": True, "last": {},
                       "checkpoint": None if i is None else str(checkpoint_file(runner.checkpoint_dir, i))}
        if summary.get("interrupted"):
            log(f"interrupted at iteration {summary['iterations']}; checkpoint {summary['checkpoint']}")
    last = summary.get("last", {})
    keep = ("episode/return", "episode/length_s", "reward/total_per_step", "perf/samples_per_s",
            "time/collection_s", "time/update_s", "policy/learning_rate", "policy/kl", "workers/replacements")
    result = {"iterations": summary["iterations"], "run_dir": str(run_dir), "checkpoint": summary["checkpoint"],
              "variant": config.env.variant, "worker_replacements": summary.get("worker_replacements", 0),
              "interrupted": bool(summary.get("interrupted")),
              **{k: last[k] for k in keep if k in last}}
    emit(result, args.json, f"ppal train: {result['iterations']} iterations in {run_dir}; "
                            f"checkpoint {result['checkpoint']}")
    return 0
