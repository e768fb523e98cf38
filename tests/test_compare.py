"""`ppal compare`: the shipped controllers' committed evaluation reports side by side, in the paper's layout."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from diagrams.cli import main
from training.evaluation.compare import PAPER_HARDWARE, comparison_markdown, load_shipped

CHECKPOINTS = Path(__file__).resolve().parents[1] / "checkpoints"
SHIPPED = [CHECKPOINTS / v for v in ("moral_blind", "moral_plus") if (CHECKPOINTS / v / "evaluation").is_dir()]


def _row(results, **match):
    return next(r for r in results["rows"] if all(r[k] == v for k, v in match.items()))


@pytest.mark.skipif(len(SHIPPED) < 2, reason="needs the shipped moral_blind and moral_plus reports")
def test_the_page_carries_the_reports_numbers(tmp_path):
    controllers = [load_shipped(d) for d in SHIPPED]
    page = comparison_markdown(controllers)
    blind, plus = controllers
    # Each tracking row is the report's, to the digits shown, with the paper's hardware row beside it.
    r = _row(plus.results["tracking_flat"], payload=0.0)
    paper = " / ".join(f"{x:.3f}" for x in PAPER_HARDWARE[("moral_plus", "flat", 0.0)])
    line = next(ln for ln in page.splitlines() if ln.startswith("| MorAL+ | flat |"))
    assert f"| {r['rmse_v_x']:.3f} | {r['rmse_v_y']:.3f} | {r['rmse_v_yaw']:.3f} |" in line and line.endswith(
        f"| {paper} |")
    # SR* on flat ground: the unseen Laikago is marked, falls out of the segments.
    a1 = _row(blind.results["success_80"], robot="a1")
    assert "laikago (unseen)" in page
    assert any(ln.startswith("| MorAL_blind | 80 % |") and f"{a1['falls']}/{a1['segments']}" in ln
               for ln in page.splitlines())
    # The stair grid: all cells pooled, successes over segments.
    rows = blind.results["stairs"]["rows"]
    pooled = sum(r["successes"] for r in rows) / sum(r["segments"] for r in rows)
    assert f"| MorAL_blind | {pooled:.2f} ({sum(r['falls'] for r in rows)}/{sum(r['segments'] for r in rows)}) |" in page
    assert "Not comparable" not in page
    # The CLI writes the same page.
    out = tmp_path / "comparison.md"
    assert main(["compare", *map(str, SHIPPED), "--out", str(out), "--json"]) == 0
    assert out.read_text() == page + "\n"


@pytest.mark.skipif(len(SHIPPED) < 2, reason="needs the shipped moral_blind and moral_plus reports")
def test_reports_run_with_other_settings_are_flagged_and_missing_ones_shown(tmp_path):
    for d in SHIPPED:
        shutil.copytree(d / "evaluation", tmp_path / d.name / "evaluation")
    changed = tmp_path / SHIPPED[1].name / "evaluation" / "success" / "results.json"
    data = json.loads(changed.read_text())
    data["config"]["segments"] = 7
    changed.write_text(json.dumps(data))
    shutil.rmtree(tmp_path / SHIPPED[1].name / "evaluation" / "stairs")
    page = comparison_markdown([load_shipped(tmp_path / d.name) for d in SHIPPED])
    assert "**Not comparable as they stand:** the `success` reports differ in segments." in page
    assert "| MorAL+ | not evaluated |" in page
    # A controller evaluated at another physics step is its own setting: said once, not flagged per table.
    for name in ("success_80", "tracking_flat"):
        path = tmp_path / SHIPPED[0].name / "evaluation" / name / "results.json"
        data = json.loads(path.read_text())
        data["config"]["time_step"] = 0.0025
        path.write_text(json.dumps(data))
    page = comparison_markdown([load_shipped(tmp_path / d.name) for d in SHIPPED])
    assert "differ in time_step" not in page and "evaluated at the physics step it trained at" in page
    assert "evaluated at a 2.5 / 5 ms physics step" in page


def test_bad_directories_are_refused_with_the_field_named(tmp_path, capsys):
    with pytest.raises(ValueError, match=r"controllers: .* has no evaluation reports"):
        load_shipped(tmp_path)
    assert main(["compare", str(tmp_path)]) == 2
    assert "controllers:" in capsys.readouterr().err


def test_the_committed_comparison_page_matches_the_committed_reports(monkeypatch):
    """docs/comparison.md is `ppal compare --out docs/comparison.md` of the shipped controllers as committed:
    re-exporting a controller without regenerating the page fails here."""
    from training.commands.compare import default_controllers

    root = CHECKPOINTS.parent
    monkeypatch.chdir(root)
    page = root / "docs" / "comparison.md"
    assert page.read_text() == comparison_markdown([load_shipped(d) for d in default_controllers()]) + "\n"


@pytest.mark.skipif(len(SHIPPED) < 2, reason="needs the shipped moral_blind and moral_plus reports")
def test_a_variants_terrain_and_pose_controllers_are_listed_after_its_flat_one_under_their_own_labels(tmp_path, monkeypatch):
    """checkpoints/<variant>_terrain/ and <variant>_pose/ ship beside checkpoints/<variant>/: the default page
    lists them, flat first, and tells them apart; a directory of another suffix is not picked up."""
    from diagrams import default_controller
    from training.commands.compare import default_controllers

    for name, source in (("moral_plus", SHIPPED[1]), ("moral_plus_pose", SHIPPED[1]), ("moral_plus_terrain", SHIPPED[1]),
                         ("moral_blind_terrain", SHIPPED[0]), ("moral_plus_other", SHIPPED[1])):
        shutil.copytree(source / "evaluation", tmp_path / name / "evaluation")
    monkeypatch.setattr(default_controller, "CHECKPOINTS_DIR", tmp_path)
    found = default_controllers()
    assert [d.name for d in found] == ["moral_blind_terrain", "moral_plus", "moral_plus_terrain", "moral_plus_pose"]
    page = comparison_markdown([load_shipped(d) for d in found])
    assert "| MorAL+ | flat |" in page and "| MorAL+ terrain | flat |" in page and "| MorAL+ pose | flat |" in page
    assert "| MorAL_blind terrain | flat |" in page
    assert load_shipped(tmp_path / "moral_plus_other").label == "MorAL+ other"
