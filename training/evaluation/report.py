"""Writing an evaluation: results.json, results.csv, segments.csv, PNG plots and report.md."""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import os
from pathlib import Path

from diagrams.commands.output import to_plain
from training.evaluation.plots import RMSE_COLUMNS, RMSE_HEADERS, plot_rows
from training.evaluation.protocols import GROUP_KEYS

SCHEMA_VERSION = 1
# Command-tracking RMSEs over the settled samples only (>= the criterion's settle_time into each command
# interval) and the part of them a constant offset per interval explains (evaluation/segment.py).
SETTLED_COLUMNS = ("rmse_settled_v_x", "rmse_settled_v_y", "rmse_settled_v_yaw",
                   "rmse_offset_v_x", "rmse_offset_v_y", "rmse_offset_v_yaw")
SETTLED_HEADERS = ("settled v_x", "settled v_y", "settled v_θ", "offset v_x", "offset v_y", "offset v_θ")
ROW_COLUMNS = ("segments", "successes", "sr", "sr_low", "sr_high", "falls", "tracking_failures",
               "simulated_seconds", "samples", *RMSE_COLUMNS, "settled_samples", *SETTLED_COLUMNS)


def _write_text(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    tmp.write_text(text)
    tmp.replace(path)


def _fmt(v) -> str:
    if isinstance(v, float):
        return "–" if not math.isfinite(v) else f"{v:.4g}" if abs(v) < 1e4 else f"{v:.3e}"
    return str(v)


def markdown_table(rows, columns, headers=None) -> str:
    headers = headers or columns
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(_fmt(r.get(c)) for c in columns) + " |" for r in rows]
    return "\n".join(lines)


def write_evaluation(evaluation, out_dir) -> dict:
    """Write every output of `evaluation` (training.evaluation.run.Evaluation) to `out_dir`; their paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    protocol, rows = evaluation.protocol, evaluation.rows
    keys = GROUP_KEYS[protocol]
    title = f"{evaluation.variant} {protocol}"
    plots = plot_rows(protocol, rows, out, title)
    paths = {"json": out / "results.json", "csv": out / "results.csv", "segments_csv": out / "segments.csv",
             "report": out / "report.md", "plots": plots}

    with open(paths["csv"], "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow([*keys, *ROW_COLUMNS])
        for r in rows:
            writer.writerow([r[k] for k in keys] + [r[c] for c in ROW_COLUMNS])
    label_keys = list(dict.fromkeys(k for s in evaluation.segments for k in s.labels))
    with open(paths["segments_csv"], "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow([*label_keys, "seed", "success", "failure", "failure_time", "tracking_failure",
                         "simulated_seconds", "samples"])
        for s in evaluation.segments:
            writer.writerow([s.labels.get(k) for k in label_keys] + [s.seed, s.success, s.failure, s.failure_time,
                                                                    s.tracking_failure, s.simulated_seconds, s.samples])
    document = {
        "schema_version": SCHEMA_VERSION, "protocol": protocol, "variant": evaluation.variant,
        "checkpoint": str(evaluation.checkpoint), "robots": list(evaluation.robots),
        "config": dataclasses.asdict(evaluation.config), "group_keys": list(keys), "rows": rows,
        "segments": [dataclasses.asdict(s) for s in evaluation.segments],
        "plots": [p.name for p in plots], "report": paths["report"].name,
    }
    _write_text(paths["json"], json.dumps(to_plain(document), indent=1) + "\n")
    _write_text(paths["report"], markdown_report(evaluation, [p.name for p in plots]))
    return {k: ([str(p) for p in v] if isinstance(v, list) else str(v)) for k, v in paths.items()}


def markdown_report(evaluation, plot_names) -> str:
    protocol, rows, c = evaluation.protocol, evaluation.rows, evaluation.config
    keys = list(GROUP_KEYS[protocol])
    crit = c.criterion
    lines = [
        f"# PPAL-Drake evaluation: `{protocol}`", "",
        f"- checkpoint: `{evaluation.checkpoint}` (variant `{evaluation.variant}`)",
        f"- robots: {', '.join(evaluation.robots)}",
        f"- {c.segments} segment(s) of {c.segment_seconds:g} s per condition; commands resampled every "
        f"{c.resample_period:g} s over {100 * c.range_fraction:g} % of the training ranges "
        f"({100 * c.zero_fraction:g} % zero commands); scan noise U({c.heightmap_noise[0]:g}, "
        f"{c.heightmap_noise[1]:g}) m; base seed {c.seed}",
        f"- success: no fall / non-foot contact / self-collision / tilt > 30°, and per command interval "
        f"(after {crit.settle_time:g} s) mean planar error ≤ {crit.linear_abs:g} + {crit.linear_rel:g}·|v_cmd| m/s, "
        f"mean yaw-rate error ≤ {crit.yaw_abs:g} + {crit.yaw_rel:g}·|ω_cmd| rad/s"
        + ("" if crit.require_tracking else " (tracking not required)"),
        f"- {len(evaluation.segments)} segments, {sum(s.simulated_seconds for s in evaluation.segments):.1f} s "
        f"simulated at a {1000 * c.time_step:g} ms physics step; SR* intervals are 95 % Wilson intervals", "",
    ]
    if protocol == "tracking":
        for payload in dict.fromkeys(r["payload"] for r in rows):
            mine = [r for r in rows if r["payload"] == payload]
            lines += [f"## RMSE, payload {payload:g} kg", "",
                      markdown_table(mine, ["robot", "terrain", *RMSE_COLUMNS, "falls", "sr"],
                                     ["robot", "terrain", *RMSE_HEADERS, "falls", "SR*"]), ""]
    else:
        lines += ["## SR*", "", markdown_table(rows, [*keys, "sr", "sr_low", "sr_high", "segments", "falls",
                                                       "tracking_failures"],
                                                [*keys, "SR*", "low", "high", "segments", "falls",
                                                 "tracking failures"]), ""]
    lines += ["## Tracking RMSE without the step responses", "",
              (f"Over the samples {crit.settle_time:g} s or more into each command interval (v_x, v_y m/s, "
               "v_θ rad/s; beside them the RMSE of all samples). *offset* is the part a constant error per "
               "interval explains (the RMS of the interval means); the rest of the settled RMSE is ripple "
               "about it, e.g. the gait's sway."), "",
              markdown_table(rows, [*keys, "rmse_v_x", "rmse_v_y", "rmse_v_yaw", *SETTLED_COLUMNS],
                             [*keys, "v_x", "v_y", "v_θ", *SETTLED_HEADERS]), ""]
    lines += ["## Plots", ""] + [f"![{name}]({name})" for name in plot_names] + [""]
    failures = [s for s in evaluation.segments if not s.success][:10]
    if failures:
        lines += ["## First failed segments", ""]
        for s in failures:
            where = ", ".join(f"{k}={v}" for k, v in s.labels.items())
            why = s.failure and f"{s.failure} at {s.failure_time:.2f} s" or s.tracking_failure
            lines.append(f"- {where}: {why}")
        lines.append("")
    return "\n".join(lines)
