"""The shipped controller's README.md, written from its training.json and evaluation/<name>/results.json.

Every export and every ``--evaluate`` rewrites it whole (training/export.py), so it never mixes the
reports of other weights in; the ``status`` line given to ``ppal export --status`` survives both.
"""

from __future__ import annotations

import json
from pathlib import Path

from training.evaluation.segment import ERROR_NAMES, TRACKING_NAMES
from training.export import PROBE_KEYS, STANDARD_EVALUATIONS, TERRAIN_EVALUATIONS, _atomic


def _robot_label(robot: str) -> str:
    return robot + (" (unseen)" if robot == "laikago" else "")


def _evaluation_section(destination: Path) -> list[str]:
    lines, shown = [], []
    for name in {**STANDARD_EVALUATIONS, **TERRAIN_EVALUATIONS}:
        path = destination / "evaluation" / name / "results.json"
        if not path.is_file():
            continue
        shown.append(name)
        results = json.loads(path.read_text())
        if results["protocol"] == "stairs":
            lines += _stairs_grid(name, results)
            continue
        c = results["config"]
        lines += [f"### {name}: `{results['protocol']}`", "",
                  (f"{c['segments']} segment(s) of {c['segment_seconds']:g} s per row, commands over "
                  f"{100 * c['range_fraction']:g} % of the training ranges, resampled every "
                  f"{c['resample_period']:g} s, a {1000 * c['time_step']:g} ms physics step; "
                  f"report: [evaluation/{name}/report.md](evaluation/{name}/report.md)"), "",
                  "| robot | " + ("terrain | payload kg | " if results["protocol"] == "tracking" else "")
                  + "SR* [95 % CI] | falls | v_x | v_y | v_θ | e_x | e_y | e_z |",
                  "|---|" + ("---|---|" if results["protocol"] == "tracking" else "") + "---|---|---|---|---|---|---|---|"]
        for r in results["rows"]:
            extra = f"{r['terrain']} | {r['payload']:g} | " if results["protocol"] == "tracking" else ""
            rmse = " | ".join("-" if r[f"rmse_{k}"] is None else f"{r[f'rmse_{k}']:.3f}" for k in ERROR_NAMES)
            lines.append(f"| {_robot_label(r['robot'])} | {extra}{r['sr']:.2f} [{r['sr_low']:.2f}, {r['sr_high']:.2f}] | "
                         f"{r['falls']}/{r['segments']} | {rmse} |")
        lines.append("")
        lines += _settled_table(results)
    if lines:
        lines = ["## Evaluation (`ppal export --evaluate`, training/export.py STANDARD_EVALUATIONS"
                 + (", TERRAIN_EVALUATIONS" if any(n in TERRAIN_EVALUATIONS for n in shown) else "")
                 + ")", "",
                 ("RMSE of command minus base velocity (v_x, v_y m/s; v_θ rad/s) and of the velocity estimate "
                 "(e_x, e_y, e_z m/s), over every sample of every segment; SR* and the success criterion are "
                 "defined in docs/evaluation.md."), ""] + lines
    return lines


def _stairs_grid(name: str, results: dict) -> list[str]:
    """SR* over the stair grid, max height down and tread across, one table per robot (the layout of
    the paper's stair figure); each cell SR* and falls out of its segments."""
    c = results["config"]
    lines = [f"### {name}: `stairs`", "",
             (f"{c['segments']} segment(s) of {c['segment_seconds']:g} s per cell, starting on the top platform "
              f"of a {c['num_steps']}-step stair, commands over {100 * c['range_fraction']:g} % of the training "
              f"ranges, resampled every {c['resample_period']:g} s; each cell SR* (falls / segments); report: "
              f"[evaluation/{name}/report.md](evaluation/{name}/report.md)"), ""]
    for robot in dict.fromkeys(r["robot"] for r in results["rows"]):
        rows = {(r["max_height"], r["step_size"]): r for r in results["rows"] if r["robot"] == robot}
        heights, treads = sorted({h for h, _ in rows}), sorted({t for _, t in rows})
        overall = sum(r["successes"] for r in rows.values()) / sum(r["segments"] for r in rows.values())
        lines += [f"{_robot_label(robot)}, all cells together: SR* {overall:.2f}", "",
                  "| max height (m) ↓ tread (m) → | " + " | ".join(f"{t:g}" for t in treads) + " |",
                  "|---|" + "---|" * len(treads)]
        for h in heights:
            cells = [f"{rows[h, t]['sr']:.2f} ({rows[h, t]['falls']}/{rows[h, t]['segments']})" if (h, t) in rows
                     else "-" for t in treads]
            lines.append(f"| {h:g} | " + " | ".join(cells) + " |")
        lines.append("")
    return lines


def _stage_name(stage: dict) -> str:
    """A lineage stage's config name with its variant, and how it entered another variant's networks."""
    st = stage["settings"]
    start = ("; its actor and estimator, a fresh critic" if st.get("init_fresh_critic")
             else "; its actor widened for the scan" if st.get("init_widen_actor") else "")
    return f"{stage['config_name']} ({st['variant']}{start})"


def _settled_table(results: dict) -> list[str]:
    """The tracking RMSEs split into step response, per-interval offset and ripple (evaluations from
    before the split have no settled columns: nothing)."""
    rows = [r for r in results["rows"] if r.get("rmse_settled_v_x") is not None]
    if not rows:
        return []
    settle = results["config"]["criterion"]["settle_time"]
    tracking = results["protocol"] == "tracking"
    lines = [(f"The same command-tracking RMSEs as all samples / settled (the samples {settle:g} s or more into "
              "each command interval, without the step response) / offset (the part of the settled RMSE a "
              "constant error per interval explains; the rest is ripple such as the gait's sway):"), "",
             "| robot | " + ("payload kg | " if tracking else "") + "v_x | v_y | v_θ |",
             "|---|" + ("---|" if tracking else "") + "---|---|---|"]
    for r in rows:
        cells = " | ".join(f"{r[f'rmse_{k}']:.3f} / {r[f'rmse_settled_{k}']:.3f} / {r[f'rmse_offset_{k}']:.3f}"
                           for k in TRACKING_NAMES)
        lines.append(f"| {_robot_label(r['robot'])} | " + (f"{r['payload']:g} | " if tracking else "") + f"{cells} |")
    return lines + [""]


def write_readme(destination) -> Path:
    """README.md from training.json and whatever evaluation/<name>/results.json exist."""
    destination = Path(destination)
    summary = json.loads((destination / "training.json").read_text())
    text = _readme(summary, destination) + "\n" + "\n".join(_evaluation_section(destination))
    path = destination / "README.md"
    _atomic(path, lambda p: Path(p).write_text(text.rstrip() + "\n"))
    return path


def set_status(destination, status: str | None) -> dict:
    """Replace the exporter's verdict of the controller shipped in `destination` (``ppal export --set-status``):
    in training.json, in policy.pt's training record and at the top of the README. The weights and the
    evaluation reports stay: a new verdict on the same weights, after more evidence, without the hour of
    an export with ``--evaluate``. Returns the updated training summary."""
    import torch

    from systems.checkpoint import load_checkpoint

    destination = Path(destination)
    for name in ("policy.pt", "training.json"):
        if not (destination / name).is_file():
            raise ValueError(f"destination: {destination} holds no {name} (ship one with ppal export first)")
    summary = json.loads((destination / "training.json").read_text())
    payload = torch.load(destination / "policy.pt", map_location="cpu", weights_only=True)
    record = payload.get("extra", {}).get("training")
    if record != summary:
        raise ValueError(f"destination: {destination}/policy.pt's training record differs from training.json; "
                         "export it again rather than edit one of them")
    summary["status"] = record["status"] = status or None
    _atomic(destination / "policy.pt", lambda p: torch.save(payload, p))
    _atomic(destination / "training.json", lambda p: Path(p).write_text(json.dumps(summary, indent=2) + "\n"))
    write_readme(destination)
    load_checkpoint(destination / "policy.pt")
    return summary


def _start_clause(summary: dict, hours) -> str:
    """", from <exported controller>, itself ...": the lineage before the first stage, when it began from an
    export (training/export.py exported_start), with the totals of the whole lineage."""
    start = summary.get("started_from")
    if not start:
        return ""
    # What came before the first stage: the lineage's totals less this export's own stages.
    samples = summary["lineage_samples"] - summary["total_samples"]
    seconds = summary["lineage_wall_seconds"] - summary["total_wall_seconds"]
    return (f", the first from `{start['checkpoint']}` (itself {samples / 1e6:.2f} M samples and {hours(seconds)}; "
            f"its record is `started_from` in training.json): {summary['lineage_samples'] / 1e6:.2f} M samples "
            f"and {hours(summary['lineage_wall_seconds'])} in all")


def _readme(summary: dict, destination: Path) -> str:
    def hours(s):
        return f"{s / 3600:.1f} h"

    from diagrams.default_controller import shipped_checkpoint

    shipped = (destination / "policy.pt").resolve() == shipped_checkpoint(summary["variant"]).resolve()
    where = (f"`ppal simulate` and `ppal deploy` load it by default for variant {summary['variant']}" if shipped
             else f"not loaded by default: `ppal export RUN_DIR` without `--to` ships a run to "
                  f"`checkpoints/{summary['variant']}/`, where `ppal simulate` and `ppal deploy` look")
    lines = [f"# {summary['variant']}: {'shipped' if shipped else 'exported'} controller", "",
             (f"`policy.pt` is read by `ppal simulate`, `ppal deploy` and `ppal evaluate` "
             f"(`--checkpoint {destination.as_posix()}/policy.pt`); {where}."), ""]
    if summary.get("status"):
        lines += [f"**Status:** {summary['status']}", ""]
    lines += ["## How it was trained", "", *_average_clause(summary),
             (f"{summary['total_samples'] / 1e6:.2f} M samples in {hours(summary['total_wall_seconds'])} of "
             f"training time, in {len(summary['stages'])} stage(s){_start_clause(summary, hours)}:"), "",
             ("| stage | config | iterations | samples | wall time | samples/s | envs x steps | workers | "
             "lin_vel/step (last 20) | episode s | terminated | policy mean: planar / yaw / falls (iteration) |"),
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for i, s in enumerate(summary["stages"], 1):
        f, st = s["final"], s["settings"]

        def num(x, fmt):
            return "-" if x is None else format(x, fmt)

        lines.append(f"| {i} | {_stage_name(s)} | {s['iterations']} | {s['samples'] / 1e6:.2f} M | "
                     f"{hours(s['wall_seconds'])} | {num(s['samples_per_s'], '.0f')} | "
                     f"{st['num_envs']} x {st['steps_per_env']} | {st['workers']} | "
                     f"{num(f['reward/lin_vel'], '.4f')} | {num(f['episode/length_s'], '.1f')} | "
                     f"{num(f['episode/terminated_fraction'], '.2f')} | {_probe_cell(s.get('policy_mean'))} |")
    m = summary["machine"]
    lines += ["", (f"Exported on {m['platform']}, {m['cpu_count']} CPU(s), GPU {m['gpu'] or 'none'}, drake {m['drake']}, "
              f"torch {m['torch']}. The maximum lin_vel reward per step is 0.03 (weight 3 x dt 0.01). "
              "Policy mean: the last probe of the stage (`runner.mean_probe_every`), the fractions of the "
              "commanded planar speed and yaw rate its action mean achieved without noise and its falls "
              "per environment; `-` where the stage ran without probes."), "",
              ("Resolved settings of the last stage: `config.yaml`; every stage: `training.json`; curves: "
              "`training_curve.png`. How to reproduce or extend it: docs/training.md."), ""]
    return "\n".join(lines)


def _average_clause(summary: dict) -> list[str]:
    """The lines saying the weights are a mean of checkpoints (`ppal export --average`), if they are."""
    average = summary.get("weight_average")
    if not average:
        return []
    its = average["iterations"]
    return [(f"The weights are the mean of the weights of iterations {', '.join(map(str, its))} of the last stage "
             f"(`ppal export --average`, training/weight_average.py; the observation normalisers are iteration "
             f"{its[-1]}'s); the training below counts up to iteration {its[-1]}."), ""]


def _probe_cell(probe: dict | None) -> str:
    if not probe:
        return "-"
    values = [probe.get(k.split("/", 1)[1]) for k in PROBE_KEYS]
    return " / ".join("-" if v is None else f"{v:.2f}" for v in values) + f" ({probe['iteration']})"
