"""Ship a trained controller: a run's checkpoint becomes ``checkpoints/<variant>/`` of the repository.

What lands in the destination (``ppal export RUN_DIR``):

- ``policy.pt``: the run's model checkpoint (networks, normalisers, action std, the
  resolved config), with ``extra.training`` added: the training summary below.
  ``ppal simulate`` / ``ppal deploy`` / ``ppal evaluate`` read it as they read any checkpoint.
- ``config.yaml``: the resolved config of the run the weights come from.
- ``training.json``: how it was trained, stage by stage (a run started with
  ``--init-checkpoint`` from another run's checkpoint continues that run's
  *lineage*, which is followed back while the earlier run directory exists):
  iterations, samples, wall time, samples/s, settings, the machine, and the
  averages of the last iterations. A first stage started from an exported
  ``policy.pt`` (no run directory behind it) keeps that export's own record
  under ``started_from``, and ``lineage_samples`` / ``lineage_wall_seconds``
  count both.
- With ``--average N,M,...`` (:func:`training.weight_average.averaged_run_payload`) ``policy.pt``
  holds the mean of the weights of those checkpoints of the run (the newest member's normalisers,
  config and lineage) and training.json a ``weight_average`` entry naming them.
- ``training_curve.png`` (training/training_curve.py): rewards, the fraction of the commanded motion achieved,
  the penalty curriculum, episode length, terminations, learning rate, action std
  and estimator loss against samples, every stage of the lineage.
- ``README.md``: the summary in words, written from training.json
  (training/export_readme.py).

With ``--evaluate`` (:func:`evaluate_shipped`) the standard evaluations of
:data:`STANDARD_EVALUATIONS` (and, for a controller trained on terrain, :data:`TERRAIN_EVALUATIONS`)
run on the shipped ``policy.pt`` and land in ``evaluation/<name>/`` (report.md,
results.json/csv, plots), and the README gains their tables. The settings are
fixed here, not chosen per checkpoint, so every shipped controller is measured
the same way.
"""

from __future__ import annotations

import json
import os
import platform
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
import yaml

from training.best_checkpoint import read_best
from training.checkpoint_files import checkpoint_file, checkpoint_iteration, checkpoint_iterations

SUMMARY_WINDOW = 20
"""Iterations averaged for the "final" metrics of a stage."""

FINAL_KEYS = ("reward/lin_vel", "reward/ang_vel", "reward/total_per_step", "episode/length_s",
              "episode/terminated_fraction", "policy/learning_rate", "policy/action_std", "loss/estimator",
              "perf/samples_per_s")


@dataclass
class Stage:
    """One training run of a lineage, cut at the iteration the next stage (or the export) took."""

    run_dir: Path
    config: dict
    metrics: list[dict]
    iteration: int

    @property
    def samples_per_iteration(self) -> int:
        runner = self.config["runner"]
        return int(runner["num_envs"]) * int(runner["steps_per_env"])


def _read_metrics(run_dir: Path, until: int) -> list[dict]:
    path = run_dir / "metrics.jsonl"
    if not path.is_file():
        return []
    rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    return [r for r in rows if r.get("iteration", 0) <= until]


def lineage(run_dir: Path, iteration: int) -> list[Stage]:
    """The stages that produced checkpoint `iteration` of `run_dir`, oldest first.

    A stage's ``runner.init_checkpoint`` naming ``<dir>/checkpoints/model_N.pt`` of a run
    directory that still exists (config.yaml beside it) makes that run, up to N, the stage before."""
    stages, seen = [], set()
    while run_dir is not None and run_dir.resolve() not in seen:
        seen.add(run_dir.resolve())
        config = yaml.safe_load((run_dir / "config.yaml").read_text())
        stages.append(Stage(run_dir, config, _read_metrics(run_dir, iteration), iteration))
        init = config.get("runner", {}).get("init_checkpoint") or ""
        previous = None
        if init:
            path = Path(init)
            i = checkpoint_iteration(path)
            parent = path.parent.parent
            if i is not None and path.parent.name == "checkpoints" and (parent / "config.yaml").is_file():
                previous, iteration = parent, i
        run_dir = previous
    return stages[::-1]


def _machine() -> dict:
    import importlib.metadata as md

    def version(name):
        try:
            return md.version(name)
        except md.PackageNotFoundError:
            return None

    return {"platform": platform.platform(), "processor": platform.processor() or platform.machine(),
            "cpu_count": os.cpu_count(), "python": platform.python_version(), "drake": version("drake"),
            "torch": torch.__version__, "gpu": torch.cuda.get_device_name(0) if torch.cuda.is_available() else None}


def _mean(rows: list[dict], key: str):
    values = [r[key] for r in rows if isinstance(r.get(key), (int, float)) and np.isfinite(r[key])]
    return float(np.mean(values)) if values else None


PROBE_KEYS = ("policy_mean/planar_speed_ratio", "policy_mean/yaw_rate_ratio", "policy_mean/falls_per_env")
"""What a stage's summary keeps of its last policy-mean probe (runner.mean_probe_every)."""


def _last_probe(rows: list[dict]) -> dict | None:
    probes = [r for r in rows if "policy_mean/falls_per_env" in r]
    if not probes:
        return None
    last = probes[-1]
    return {"iteration": last["iteration"], **{k.split("/", 1)[1]: last.get(k) for k in PROBE_KEYS}}


def exported_start(stages: list[Stage]) -> dict | None:
    """Where the oldest stage's lineage goes on when it started from an *exported* controller.

    A stage whose ``runner.init_checkpoint`` names a shipped ``policy.pt`` rather than a run's
    ``model_N.pt`` ends :func:`lineage`, but its weights had a training of their own: that export's
    record, read from the ``extra.training`` inside the file (the record of exactly those weights, even if
    ``training.json`` beside it was rewritten since). None when the oldest stage started from scratch,
    from a run's checkpoint, or from a file with no record."""
    init = stages[0].config.get("runner", {}).get("init_checkpoint") or ""
    if not init or not Path(init).is_file() or checkpoint_iteration(Path(init)) is not None:
        return None
    payload = torch.load(init, map_location="cpu", weights_only=True)
    record = (payload.get("extra") or {}).get("training")
    return {"checkpoint": init, "training": record} if isinstance(record, dict) else None


def _lineage_totals(summary: dict) -> tuple[int, float]:
    """Samples and training seconds of an export's whole lineage, its exported start's included."""
    start = (summary.get("started_from") or {}).get("training")
    samples, seconds = _lineage_totals(start) if start else (0, 0.0)
    return samples + summary["total_samples"], seconds + summary["total_wall_seconds"]


def summarize(stages: list[Stage], status: str | None = None, started_from: dict | None = None) -> dict:
    """training.json's content (plain data); `status` is the exporter's one-paragraph verdict, shown at
    the top of the README (e.g. that the controller is partial, and why); `started_from` is
    :func:`exported_start`'s record of the exported controller the first stage began from (kept whole,
    with ``lineage_samples`` / ``lineage_wall_seconds`` adding it to the totals)."""
    out_stages, total_samples, total_seconds = [], 0, 0.0
    for s in stages:
        iterations = len(s.metrics)
        samples = iterations * s.samples_per_iteration
        seconds = float(sum(r.get("time/iteration_s", 0.0) for r in s.metrics))
        total_samples += samples
        total_seconds += seconds
        runner, env = s.config["runner"], s.config["env"]
        out_stages.append({
            "run": s.run_dir.name, "config_name": s.config.get("name"), "iterations": iterations,
            "last_iteration": s.iteration, "samples": samples, "wall_seconds": seconds,
            "samples_per_s": samples / seconds if seconds > 0 else None,
            "settings": {"variant": env["variant"], "robots": env.get("robots"), "terrain_kinds": env.get("terrain_kinds"),
                         "terrain_weights": env.get("terrain_weights") or None,  # None: the paper's lottery
                         "heightmap_noise": env.get("heightmap_noise"),  # None: predates the field (the paper's)
                         "num_envs": runner["num_envs"], "steps_per_env": runner["steps_per_env"],
                         "workers": runner["workers"], "backend": runner.get("backend"),
                         "action_std": runner.get("action_std"), "learn_action_std": runner.get("learn_action_std"),
                         "init_checkpoint": runner.get("init_checkpoint") or None,
                         # How init_checkpoint's networks entered another variant (None: the option
                         # predates the config); training/warm_start.py.
                         "init_widen_actor": runner.get("init_widen_actor"),
                         "init_fresh_critic": runner.get("init_fresh_critic"),
                         "learning_rate": s.config["ppo"].get("learning_rate"),
                         "desired_kl": s.config["ppo"].get("desired_kl"), "seed": runner.get("seed"),
                         "command_range_fraction": (env.get("commands") or {}).get("range_fraction"),
                         # None: the config predates the option (those runs stepped one Diagram per
                         # environment); a resume that switched is in the run's events.jsonl.
                         "vectorized": env.get("vectorized")},
            "final": {k: _mean(s.metrics[-SUMMARY_WINDOW:], k) for k in FINAL_KEYS},
            "policy_mean": _last_probe(s.metrics),
            "probe_seconds": float(sum(r.get("policy_mean/seconds", 0.0) for r in s.metrics)),
        })
    summary = {"variant": stages[-1].config["env"]["variant"], "status": status or None,
               "stages": out_stages, "total_samples": total_samples, "total_wall_seconds": total_seconds}
    if started_from:
        summary["started_from"] = started_from
        summary["lineage_samples"], summary["lineage_wall_seconds"] = _lineage_totals(summary)
    return {**summary, "machine": _machine(),
            "note": "wall_seconds sums the iterations' time (collection + PPO update), probe_seconds the "
                    "policy-mean probes' (policy_mean: the last one); machine is where the export ran, which is "
                    "where the last stage trained unless it was copied"}


STANDARD_EVALUATIONS = {
    "success_80": ("success", {"range_fraction": 0.8}),
    "success": ("success", {}),
    "tracking_flat": ("tracking", {"terrains": ["flat"]}),
}
"""name -> (protocol, protocol-config overrides) run by ``ppal export --evaluate``, on the protocols'
default robots (A1, Laikago (unseen), ANYmal C for SR*; ANYmal C for tracking) and 100 (SR*) / 15
(tracking) segments of 20 s:

- ``success_80``: SR* at 80 % of the training command ranges (the target of issue 8 and the paper's
  robustness figures);
- ``success``: SR* over the full training ranges (the paper's SR* protocol);
- ``tracking_flat``: tracking and estimator RMSE on flat ground, with and without the 6 kg payload
  (the layout of the paper's tables)."""

TERRAIN_EVALUATIONS = {
    "tracking_rough": ("tracking", {"terrains": ["rough"]}),
    "stairs": ("stairs", {"segments": 20}),
}
"""Added to STANDARD_EVALUATIONS for a controller trained on more than flat ground (its config's
``env.terrain_kinds``), or on request (``ppal export --evaluate --terrain``, to measure a flat
controller against the same grid), on ANYmal C:

- ``tracking_rough``: the paper's rough-terrain table (hilly ground at SR 0.3, 0 and 6 kg);
- ``stairs``: SR* over the paper's 5-step stair grid, 5 max heights x 5 tread lengths, 20 segments
  of 20 s per cell (100 per cell, 2 500 segments, would take up to 40 min on 2 cores for a controller
  that walks its 20 s, as 300 such segments take 4.5 min; 20 gives 95 % intervals about +-0.2 wide,
  enough to see where the grid fails)."""


def trained_on_terrain(destination) -> bool:
    """Whether the shipped controller's last stage drew terrain other than flat ground."""
    config = yaml.safe_load((Path(destination) / "config.yaml").read_text())
    return any(kind != "flat" for kind in config["env"].get("terrain_kinds", ["flat"]))


def evaluations_for(destination, terrain: bool | None = None) -> dict:
    """The evaluations ``--evaluate`` runs on `destination`: STANDARD_EVALUATIONS, plus
    TERRAIN_EVALUATIONS when `terrain` (None: when it was trained on terrain)."""
    terrain = trained_on_terrain(destination) if terrain is None else terrain
    return {**STANDARD_EVALUATIONS, **(TERRAIN_EVALUATIONS if terrain else {})}


def evaluate_shipped(destination, segments: int | None = None, seconds: float | None = None,
                     workers: int | None = None, progress: bool = False, terrain: bool | None = None,
                     only=None) -> dict:
    """Run :func:`evaluations_for` on destination/policy.pt into destination/evaluation/<name>/ and
    rewrite the README with their tables; `segments`/`seconds` shrink them (tests, quick looks).
    `only` (names of STANDARD_EVALUATIONS or TERRAIN_EVALUATIONS) runs just those and keeps the other
    reports, to redo a shipped controller's reports after the evaluation changed. Returns name -> rows."""
    from training.evaluation import evaluate, protocol_config, write_evaluation

    destination = Path(destination)
    if not (destination / "policy.pt").is_file():
        raise ValueError(f"destination: {destination} holds no policy.pt (ship one with ppal export first)")
    workers = (os.cpu_count() or 1) if workers is None else int(workers)
    if only is None:
        selected = evaluations_for(destination, terrain)
    else:
        known = {**STANDARD_EVALUATIONS, **TERRAIN_EVALUATIONS}
        unknown = [name for name in only if name not in known]
        if unknown or not only:
            raise ValueError(f"--only: expected names among {sorted(known)}, got {list(only)!r}")
        selected = {name: known[name] for name in only}
    out = {}
    for name, (protocol, overrides) in selected.items():
        fields = dict(overrides)
        if segments is not None:
            fields["segments"] = int(segments)
        if seconds is not None:
            fields["segment_seconds"] = float(seconds)
        evaluation = evaluate(protocol, destination / "policy.pt", None, protocol_config(protocol, **fields),
                              workers=workers, progress=progress)
        write_evaluation(evaluation, destination / "evaluation" / name)
        out[name] = evaluation.rows
    from training.export_readme import write_readme

    write_readme(destination)
    return out


def export_run(run_dir, destination, iteration: int | str | None = None, status: str | None = None,
               average: list[int] | None = None) -> dict:
    """Copy checkpoint `iteration` (default: the newest; 'best': the best policy-mean probe's, per
    checkpoints/best.json) of `run_dir` to `destination`, or with `average` the mean of the weights of
    those checkpoints (training/weight_average.py; the lineage is the newest member's); see the module
    docstring. Returns the training summary. Files are written atomically (tmp + rename); nothing in
    `run_dir` changes.
    """
    from systems.checkpoint import load_checkpoint
    from training.weight_average import averaged_run_payload

    run_dir, destination = Path(run_dir), Path(destination)
    checkpoint_dir = run_dir / "checkpoints"
    if not (run_dir / "config.yaml").is_file():
        raise ValueError(f"run_dir: {run_dir} is not a training run directory (no config.yaml)")
    available = checkpoint_iterations(checkpoint_dir, "model")
    if not available:
        raise ValueError(f"run_dir: no model_*.pt checkpoint in {checkpoint_dir}")
    if average is not None:
        if iteration is not None:
            raise ValueError("--average: names the checkpoints itself; leave out --iteration")
        payload, iteration = averaged_run_payload(checkpoint_dir, average)
    else:
        payload, iteration = _checkpoint_payload(run_dir, available, iteration)

    stages = lineage(run_dir, iteration)
    summary = summarize(stages, status, exported_start(stages))
    if average is not None:
        summary["weight_average"] = {"iterations": payload["extra"]["weight_average"]["iterations"]}
    destination.mkdir(parents=True, exist_ok=True)
    payload.setdefault("extra", {})["training"] = json.loads(json.dumps(summary))
    _atomic(destination / "policy.pt", lambda p: torch.save(payload, p))
    _atomic(destination / "config.yaml", lambda p: shutil.copyfile(run_dir / "config.yaml", p))
    _atomic(destination / "training.json", lambda p: Path(p).write_text(json.dumps(summary, indent=2) + "\n"))
    from training.training_curve import plot_training_curve

    plot_training_curve(stages, destination / "training_curve.png")
    # Reports of an earlier export describe other weights: gone, so the README cannot mix them up.
    shutil.rmtree(destination / "evaluation", ignore_errors=True)
    from training.export_readme import write_readme

    write_readme(destination)
    load_checkpoint(destination / "policy.pt")
    return summary


def _checkpoint_payload(run_dir: Path, available: list[int], iteration: int | str | None) -> tuple[dict, int]:
    """(the payload, the iteration) of export_run's one checkpoint: `iteration`, the newest for None, the
    best policy-mean probe's for 'best'; refused unless it is among `available` and loads."""
    from systems.checkpoint import load_checkpoint

    checkpoint_dir = run_dir / "checkpoints"
    if iteration == "best":
        best = read_best(checkpoint_dir)
        if best is None:
            raise ValueError(f"--iteration: best: {run_dir} has no checkpoints/best.json (runner.keep_best "
                             "with runner.mean_probe_every writes it)")
        iteration = best["iteration"]
    if iteration is None:
        iteration = available[-1]
    elif iteration not in available:
        raise ValueError(f"--iteration: {iteration} is not among the checkpoints of {run_dir}: {available}")
    source = checkpoint_file(checkpoint_dir, iteration)
    load_checkpoint(source)  # refuses a checkpoint that would not load later
    return torch.load(source, map_location="cpu", weights_only=True), iteration


def _atomic(path: Path, write) -> None:
    tmp = path.with_name(path.name + ".tmp")
    write(tmp)
    tmp.replace(path)
