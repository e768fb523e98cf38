"""The shipped controllers side by side, in the layout of the paper's results (``ppal compare``).

Reads what ``ppal export --evaluate`` left in each ``checkpoints/<variant>/evaluation/<name>/results.json``
(training/export.py STANDARD_EVALUATIONS and TERRAIN_EVALUATIONS) and writes one Markdown page:

- command tracking and velocity estimation on ANYmal C, flat and rough ground, without and with the
  6 kg payload: the paper's two hardware tables, here in simulation, with the paper's hardware numbers
  beside them for reference (they come from 5 min of operator commands, ours from commands that jump
  every 4 s, so they are not measured alike);
- SR* on flat ground for A1, Laikago (unseen) and ANYmal C at 80 % and 100 % of the command ranges
  (the paper's robustness figure);
- the 5-step stair grid (the paper's stair figure), SR* per max height over the five treads.

Nothing is re-run: every number is read from the reports. A row is only compared with another when both
evaluations ran with the same protocol settings; where they did not, the page says which settings differ.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from training.evaluation.plots import RMSE_COLUMNS
from training.export import STANDARD_EVALUATIONS, TERRAIN_EVALUATIONS, _atomic
from training.export_readme import _robot_label

VARIANT_LABELS = {"moral": "MorAL", "moral_blind": "MorAL_blind", "moral_plus": "MorAL+", "ppal": "PPAL"}
"""How the paper names each variant."""

PAPER_HARDWARE = {
    # (variant, terrain, payload kg) -> (v_x, v_y, v_theta, e_x, e_y, e_z): the paper's Tables
    # tab:results:pal_and_moral_combined (0 kg) and _weighted (6 kg), hardware ANYmal, 5 min each.
    ("moral_blind", "flat", 0.0): (0.0987, 0.0955, 0.2548, 0.1118, 0.1276, 0.0702),
    ("moral_plus", "flat", 0.0): (0.0864, 0.0909, 0.2051, 0.0914, 0.1202, 0.0579),
    ("ppal", "flat", 0.0): (0.1605, 0.1167, 0.2975, 0.1251, 0.1213, 0.0708),
    ("moral_blind", "rough", 0.0): (0.0983, 0.0854, 0.2734, 0.0951, 0.0937, 0.0755),
    ("moral_plus", "rough", 0.0): (0.0908, 0.0757, 0.2401, 0.0806, 0.0912, 0.0620),
    ("ppal", "rough", 0.0): (0.1376, 0.0762, 0.2745, 0.0830, 0.0847, 0.0690),
    ("moral_blind", "flat", 6.0): (0.1046, 0.0840, 0.2488, 0.1289, 0.1438, 0.0738),
    ("moral_plus", "flat", 6.0): (0.0889, 0.0981, 0.2470, 0.1187, 0.1240, 0.0644),
    ("ppal", "flat", 6.0): (0.1654, 0.1191, 0.2973, 0.1146, 0.1083, 0.0598),
    ("moral_blind", "rough", 6.0): (0.1098, 0.0912, 0.2626, 0.1300, 0.0971, 0.0739),
    ("moral_plus", "rough", 6.0): (0.1090, 0.0985, 0.2874, 0.1070, 0.0883, 0.0647),
}
"""The paper's hardware RMSEs (m/s, rad/s), shown beside ours for reference; PPAL was not run with the payload
on rough ground."""

EVALUATIONS = (*STANDARD_EVALUATIONS, *TERRAIN_EVALUATIONS)
"""The reports ``ppal export --evaluate`` writes, which the page reads."""


@dataclass
class ShippedResults:
    """One shipped controller's evaluation reports."""

    directory: Path
    variant: str
    samples: int | None
    """Training samples of its whole lineage (training.json), None if it has no training record."""
    terrains: list[str] | None
    """The terrain kinds its last training stage drew (training.json), None if unknown."""
    results: dict[str, dict]
    """evaluation name -> results.json content, for the reports it has."""

    @property
    def label(self) -> str:
        """The paper's name of the variant; a directory named other than the variant adds its suffix
        (``checkpoints/moral_plus_terrain`` -> "MorAL+ terrain"), so two controllers of one variant
        stay apart on the page."""
        name = VARIANT_LABELS.get(self.variant, self.variant)
        directory = self.directory.name
        if directory == self.variant:
            return name
        return f"{name} {directory.removeprefix(self.variant + '_').replace('_', ' ')}"


def load_shipped(directory) -> ShippedResults:
    """The reports of one exported controller directory (``checkpoints/<variant>/``)."""
    directory = Path(directory)
    evaluation = directory / "evaluation"
    results = {n: json.loads((evaluation / n / "results.json").read_text())
               for n in EVALUATIONS if (evaluation / n / "results.json").is_file()}
    if not results:
        raise ValueError(f"controllers: {directory} has no evaluation reports (evaluation/<name>/results.json "
                         f"for any of {EVALUATIONS}); run `ppal export RUN_DIR --evaluate` first")
    variants = {r["variant"] for r in results.values()}
    if len(variants) != 1:
        raise ValueError(f"controllers: {directory}'s reports are of several variants {sorted(variants)}")
    record = directory / "training.json"
    samples = terrains = None
    if record.is_file():
        training = json.loads(record.read_text())
        samples = training.get("lineage_samples", training.get("total_samples"))
        stages = training.get("stages") or [{}]
        terrains = (stages[-1].get("settings") or {}).get("terrain_kinds")
    return ShippedResults(directory, variants.pop(), samples, terrains, results)


def _fmt(x, digits=3) -> str:
    return "–" if x is None else f"{x:.{digits}f}"


def _sr(row) -> str:
    return f"{row['sr']:.2f} [{row['sr_low']:.2f}, {row['sr_high']:.2f}]"


# Settings that belong to the controller, not the protocol: each controller is evaluated at the physics step
# it trained at (a gait can depend on it), which the page's header states per controller (_steps_note).
CONTROLLER_SETTINGS = ("time_step",)


def _settings_note(controllers: list[ShippedResults], name: str) -> list[str]:
    """A line naming the protocol settings that differ between the controllers' `name` reports, if any."""
    configs = [c.results[name]["config"] for c in controllers if name in c.results]
    keys = sorted({k for cfg in configs for k in cfg if k not in CONTROLLER_SETTINGS
                   and any(cfg.get(k) != o.get(k) for o in configs)})
    return [f"**Not comparable as they stand:** the `{name}` reports differ in {', '.join(keys)}.", ""] if keys else []


def _tracking_tables(controllers: list[ShippedResults]) -> list[str]:
    lines = []
    for payload, title in ((0.0, "without payload"), (6.0, "with the 6 kg payload")):
        lines += [f"### ANYmal C, {title}", "",
                  ("| controller | terrain | SR* [95 % CI] | falls | v_x | v_y | v_θ | e_x | e_y | e_z | "
                  "paper, hardware: v_x / v_y / v_θ / e_x / e_y / e_z |"),
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for terrain in ("flat", "rough"):
            for c in controllers:
                rows = [r for r in c.results.get(f"tracking_{terrain}", {}).get("rows", [])
                        if r["terrain"] == terrain and r["payload"] == payload]
                paper = PAPER_HARDWARE.get((c.variant, terrain, payload))
                paper_text = " / ".join(f"{x:.3f}" for x in paper) if paper else "–"
                if not rows:
                    lines.append(f"| {c.label} | {terrain} | not evaluated | | | | | | | | {paper_text} |")
                    continue
                r = rows[0]
                lines.append(f"| {c.label} | {terrain} | {_sr(r)} | {r['falls']}/{r['segments']} | "
                             + " | ".join(_fmt(r.get(k)) for k in RMSE_COLUMNS) + f" | {paper_text} |")
        lines.append("")
    return lines + _settings_note(controllers, "tracking_flat") + _settings_note(controllers, "tracking_rough")


def _success_table(controllers: list[ShippedResults]) -> list[str]:
    robots = []
    for c in controllers:
        for name in ("success_80", "success"):
            robots += [r["robot"] for r in c.results.get(name, {}).get("rows", []) if r["robot"] not in robots]
    head = " | ".join(f"{_robot_label(r)}: SR*, falls, v_x" for r in robots)
    lines = [f"| controller | command ranges | {head} |", "|---|---|" + "---|" * len(robots)]
    for name, ranges in (("success_80", "80 %"), ("success", "100 %")):
        for c in controllers:
            by_robot = {r["robot"]: r for r in c.results.get(name, {}).get("rows", [])}
            cells = [f"{_sr(by_robot[r])}, {by_robot[r]['falls']}/{by_robot[r]['segments']}, "
                     f"{_fmt(by_robot[r]['rmse_v_x'])}" if r in by_robot else "not evaluated" for r in robots]
            lines.append(f"| {c.label} | {ranges} | " + " | ".join(cells) + " |")
    return lines + [""] + _settings_note(controllers, "success_80") + _settings_note(controllers, "success")


def _pooled_sr(rows) -> str:
    """SR* (falls / segments) of stair-grid cells taken together."""
    successes, segments, falls = (sum(r[k] for r in rows) for k in ("successes", "segments", "falls"))
    return f"{successes / segments:.2f} ({falls}/{segments})"


def _stairs_table(controllers: list[ShippedResults]) -> list[str]:
    heights = sorted({r["max_height"] for c in controllers for r in c.results.get("stairs", {}).get("rows", [])})
    if not heights:
        return ["No controller has a stair-grid report.", ""]
    lines = ["| controller | all cells: SR*, falls | " + " | ".join(f"{h:g} m" for h in heights) + " |",
             "|---|---|" + "---|" * len(heights)]
    for c in controllers:
        rows = c.results.get("stairs", {}).get("rows", [])
        if not rows:
            lines.append(f"| {c.label} | not evaluated |" + " |" * len(heights))
            continue
        lines.append(f"| {c.label} | {_pooled_sr(rows)} | "
                     + " | ".join(_pooled_sr([r for r in rows if r["max_height"] == h]) for h in heights) + " |")
    return lines + [""] + _settings_note(controllers, "stairs")


def _steps_note(controller: ShippedResults) -> str:
    """The physics step(s) its reports were simulated at: a gait can depend on it."""
    steps = sorted({r["config"]["time_step"] for r in controller.results.values()})
    return (", evaluated at a " + " / ".join(f"{1000 * x:g}" for x in steps) + " ms physics step") if steps else ""


def _step_paragraph(controllers: list[ShippedResults]) -> list[str]:
    """Where the controllers were evaluated at different physics steps, a paragraph saying so (and why)."""
    steps = {r["config"]["time_step"] for c in controllers for r in c.results.values()}
    if len(steps) < 2:
        return []
    return [("Each controller is evaluated at the physics step it trained at (its checkpoint's config records "
             "it), so the rows compare controllers each in its own simulation; a gait can depend on the step "
             "(docs/training.md), which is why none is run at another's."), ""]


def comparison_markdown(controllers: list[ShippedResults]) -> str:
    """The comparison page for `controllers` (in the order given)."""
    sources = [f"- {c.label}: `{c.directory.as_posix()}`"
               + (f", {c.samples / 1e6:.1f} M training samples" if c.samples is not None else "")
               + (f", last trained on {', '.join(c.terrains)}" if c.terrains else "")
               + _steps_note(c) for c in controllers]
    lines = ["# The shipped controllers compared, in the layout of the paper's results", "",
             ("Generated by `ppal compare` (training/evaluation/compare.py) from the controllers' "
             "`evaluation/*/results.json`, which `ppal export --evaluate` wrote with fixed protocol settings "
             "(training/export.py); nothing here is re-run or edited. RMSE in m/s (v_x, v_y, e_*) and rad/s (v_θ) "
             "over every sample, commands jumping every 4 s included; SR* and the success criterion: "
             "docs/evaluation.md."), "", *sources, "", *_step_paragraph(controllers),
             "## Command tracking and velocity estimation (the paper's hardware tables, here in simulation)", "",
             ("15 segments of 20 s per row, full command ranges; rough ground is hills at SR 0.3. The paper's "
             "numbers are ANYmal hardware under 5 min of operator commands, so they are a reference, not the "
             "same measurement."), ""]
    lines += _tracking_tables(controllers)
    lines += ["## SR* on flat ground (the paper's robustness figure)", "",
              ("100 segments of 20 s per cell on the nominal robots, random commands over 80 % or all of the "
              "training ranges; 95 % Wilson intervals; v_x is the tracking RMSE of the same segments."), ""]
    lines += _success_table(controllers)
    lines += ["## The 5-step stair grid (the paper's stair figure), ANYmal C", "",
              ("SR* (falls / segments) over the five tread lengths (0.1-0.5 m) of each max height; a max height "
              "of 0.1 m is 2 cm steps."), ""]
    lines += _stairs_table(controllers)
    return "\n".join(lines)


def write_comparison(controllers: list[ShippedResults], out) -> Path:
    """Write the comparison page of the loaded `controllers` to `out` (tmp + rename)."""
    if not controllers:
        raise ValueError("controllers: give at least one exported controller directory")
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    text = comparison_markdown(controllers) + "\n"
    _atomic(out, lambda tmp: Path(tmp).write_text(text))
    return out
