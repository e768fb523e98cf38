"""`ppal export`: a training run (and the run it was initialised from) shipped as a checkpoint directory."""

from __future__ import annotations

import dataclasses
import json

import pytest
import torch
import yaml

from diagrams.cli import main
from systems.checkpoint import load_checkpoint
from training.config import named_config
from training.export import export_run, lineage
from training.runner import Runner


def _tiny(name, time_step=None, **runner):
    c = named_config("smoke")
    env = dataclasses.replace(c.env, robots=["a1"], terrain_kinds=["flat"])
    if time_step is not None:
        env = dataclasses.replace(env, simulation=dataclasses.replace(env.simulation, time_step=time_step))
    r = dataclasses.replace(c.runner, **{"num_envs": 2, "steps_per_env": 8, "workers": 1, "iterations": 2,
                                         "tensorboard": False, **runner})
    return dataclasses.replace(c, name=name, env=env, runner=r)


@pytest.fixture(scope="module")
def two_stage_run(tmp_path_factory):
    """Stage 1: 2 iterations; stage 2: 3 iterations at a 2.5 ms physics step started from stage 1's
    iteration-1 checkpoint."""
    root = tmp_path_factory.mktemp("runs")
    with Runner(_tiny("stage_one"), root / "one", log=lambda m: None) as runner:
        runner.train()
    init = str(root / "one" / "checkpoints" / "model_000001.pt")
    with Runner(_tiny("stage_two", time_step=0.0025, iterations=3, init_checkpoint=init, mean_probe_every=2, mean_probe_envs=1,
                      mean_probe_seconds=0.1), root / "two", log=lambda m: None) as runner:
        runner.train()
    return root


def test_export_writes_a_loadable_policy_with_its_training_record(two_stage_run, tmp_path):
    destination = tmp_path / "checkpoints" / "moral_plus"
    summary = export_run(two_stage_run / "two", destination)
    assert sorted(p.name for p in destination.iterdir()) == [
        "README.md", "config.yaml", "policy.pt", "training.json", "training_curve.png"]
    networks, config, extra = load_checkpoint(destination / "policy.pt", expected_variant="moral_plus")
    assert config["name"] == "stage_two"
    # The weights are the run's newest checkpoint, unchanged.
    newest, _, _ = load_checkpoint(two_stage_run / "two" / "checkpoints" / "model_000003.pt")
    for name, value in newest.state_dict().items():
        assert torch.equal(networks.state_dict()[name], value), name
    # The lineage: stage 1 counted up to the checkpoint stage 2 started from (iteration 1 of 2).
    stages = extra["training"]["stages"]
    assert [s["config_name"] for s in stages] == ["stage_one", "stage_two"]
    assert [s["iterations"] for s in stages] == [1, 3]
    assert [s["samples"] for s in stages] == [16, 48] and summary["total_samples"] == 64
    assert all(s["wall_seconds"] > 0 for s in stages)
    assert all(s["settings"]["heightmap_noise"] == [0.02, 0.1] for s in stages)  # the paper's scan noise
    assert json.loads((destination / "training.json").read_text()) == extra["training"]
    assert (destination / "training_curve.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    readme = (destination / "README.md").read_text()
    assert "0.00 M samples" in readme and "| 2 | stage_two (moral_plus) | 3 |" in readme
    # Stage 2 probed its policy mean at iteration 2; the README shows that last probe, stage 1 has none.
    assert stages[0]["policy_mean"] is None and stages[1]["policy_mean"]["iteration"] == 2
    stage_two_row = next(line for line in readme.splitlines() if line.startswith("| 2 | stage_two"))
    assert stages[1]["probe_seconds"] > 0 and stage_two_row.endswith(" (2) |")
    assert "**Status:**" not in readme
    assert (destination / "config.yaml").read_text() == (two_stage_run / "two" / "config.yaml").read_text()


def test_lineage_stops_where_the_earlier_run_is_gone(two_stage_run, tmp_path):
    stages = lineage(two_stage_run / "two", 3)
    assert [s.run_dir.name for s in stages] == ["one", "two"] and stages[0].iteration == 1
    assert [s.run_dir.name for s in lineage(two_stage_run / "one", 2)] == ["one"]


def test_export_cli_and_its_errors(two_stage_run, tmp_path, capsys):
    assert main(["export", str(two_stage_run / "one"), "--iteration", "1", "--to", str(tmp_path / "out"),
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["destination"] == str(tmp_path / "out") and out["stages"][0]["last_iteration"] == 1
    assert main(["export", str(two_stage_run / "one"), "--iteration", "7", "--to", str(tmp_path / "x")]) == 2
    assert "--iteration: 7 is not among the checkpoints" in capsys.readouterr().err
    assert main(["export", str(tmp_path), "--to", str(tmp_path / "y")]) == 2
    assert "is not a training run directory (no config.yaml)" in capsys.readouterr().err


def test_export_with_the_standard_evaluations(two_stage_run, tmp_path, capsys):
    from training.export import STANDARD_EVALUATIONS

    destination = tmp_path / "shipped"
    assert main(["export", str(two_stage_run / "two"), "--to", str(destination), "--evaluate", "--segments", "1",
                 "--seconds", "0.3", "--workers", "1", "--status", "partial: a test run", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out["evaluation"]) == set(STANDARD_EVALUATIONS)
    readme = (destination / "README.md").read_text()
    for name in STANDARD_EVALUATIONS:
        results = json.loads((destination / "evaluation" / name / "results.json").read_text())
        assert results["checkpoint"] == str(destination / "policy.pt")
        assert f"### {name}:" in readme
        # Evaluated in the physics the controller trained in (stage two's 2.5 ms), not the 5 ms default.
        assert results["config"]["time_step"] == 0.0025
    assert json.loads((destination / "evaluation" / "success_80" / "results.json").read_text())[
        "config"]["range_fraction"] == 0.8
    assert "| laikago (unseen) |" in readme and "a 2.5 ms physics step" in readme
    # The exporter's verdict is at the top and survives the evaluations' rewrite of the README.
    assert "**Status:** partial: a test run" in readme.split("## How it was trained")[0]
    # 0.3 s segments never pass the 1 s settle time: no settled samples, so no settled table.
    assert "all samples / settled" not in readme
    # A new export replaces the weights, so the old reports go with them.
    assert main(["export", str(two_stage_run / "two"), "--to", str(destination)]) == 0
    assert not (destination / "evaluation").exists() and "## Evaluation" not in (destination / "README.md").read_text()
    assert main(["export", str(two_stage_run / "two"), "--to", str(destination), "--segments", "2"]) == 2
    assert "--segments/--seconds/--workers/--terrain: only with --evaluate" in capsys.readouterr().err


def test_terrain_evaluations_follow_the_training_terrain(two_stage_run, tmp_path, capsys):
    from training.export import STANDARD_EVALUATIONS, TERRAIN_EVALUATIONS, evaluations_for

    destination = tmp_path / "shipped"
    export_run(two_stage_run / "two", destination)
    # Trained on flat ground: the flat set, the terrain set only on request.
    assert evaluations_for(destination) == STANDARD_EVALUATIONS
    assert set(evaluations_for(destination, terrain=True)) == set(STANDARD_EVALUATIONS) | set(TERRAIN_EVALUATIONS)
    config = destination / "config.yaml"
    resolved = yaml.safe_load(config.read_text())
    resolved["env"]["terrain_kinds"] = ["flat", "stairs"]
    config.write_text(yaml.safe_dump(resolved))
    assert set(evaluations_for(destination)) == set(STANDARD_EVALUATIONS) | set(TERRAIN_EVALUATIONS)
    assert evaluations_for(destination, terrain=False) == STANDARD_EVALUATIONS
    # A 1-cell stair grid through the CLI: its grid table lands in the README.
    assert main(["export", str(two_stage_run / "two"), "--to", str(destination), "--evaluate", "--terrain",
                 "--segments", "1", "--seconds", "0.3", "--workers", "1", "--json"]) == 0
    assert set(json.loads(capsys.readouterr().out)["evaluation"]) == set(STANDARD_EVALUATIONS) | set(TERRAIN_EVALUATIONS)
    readme = (destination / "README.md").read_text()
    assert "### stairs: `stairs`" in readme and "### tracking_rough: `tracking`" in readme
    assert "| max height (m) ↓ tread (m) → | 0.1 | 0.2 | 0.3 | 0.4 | 0.5 |" in readme
    grid = readme.split("| max height (m)")[1].split("\n\n")[0].splitlines()
    assert len(grid) == 2 + 5 and all(line.count("(") == 5 for line in grid[2:])


def test_readme_splits_the_tracking_rmse():
    from training.export_readme import _settled_table

    row = {"robot": "a1", "rmse_v_x": 0.2, "rmse_v_y": 0.1, "rmse_v_yaw": 0.3, "rmse_settled_v_x": 0.08,
           "rmse_settled_v_y": 0.05, "rmse_settled_v_yaw": 0.2, "rmse_offset_v_x": 0.06, "rmse_offset_v_y": 0.01,
           "rmse_offset_v_yaw": 0.15}
    results = {"protocol": "success", "config": {"criterion": {"settle_time": 1.0}},
               "rows": [row, {**row, "robot": "laikago", "rmse_settled_v_x": None}]}
    lines = _settled_table(results)
    assert "1 s or more into each command interval" in lines[0]
    assert "| a1 | 0.200 / 0.080 / 0.060 | 0.100 / 0.050 / 0.010 | 0.300 / 0.200 / 0.150 |" in lines
    assert not any(line.startswith("| laikago") for line in lines)  # nothing settled: no row
    assert _settled_table({**results, "rows": results["rows"][1:]}) == []


def test_readme_names_each_stage_with_its_variant_and_how_it_started():
    from training.export_readme import _stage_name

    stage = {"config_name": "moral_blind_1ms_terrain", "settings": {"variant": "moral_blind", "init_fresh_critic": True}}
    assert _stage_name(stage) == "moral_blind_1ms_terrain (moral_blind; its actor and estimator, a fresh critic)"
    widened = {"config_name": "ppal_terrain", "settings": {"variant": "ppal", "init_widen_actor": True}}
    assert _stage_name(widened) == "ppal_terrain (ppal; its actor widened for the scan)"
    old = {"config_name": "moral_flat", "settings": {"variant": "moral"}}  # a record from before the options
    assert _stage_name(old) == "moral_flat (moral)"


def test_a_stage_started_from_an_exported_controller_carries_its_record(two_stage_run, tmp_path):
    """A run whose init_checkpoint is a shipped policy.pt: its lineage ends there, but the export keeps that
    controller's own training record and adds it to the lineage's totals."""
    shipped = tmp_path / "shipped"
    first = export_run(two_stage_run / "two", shipped)
    with Runner(_tiny("stage_three", init_checkpoint=str(shipped / "policy.pt")), tmp_path / "three",
                log=lambda m: None) as runner:
        runner.train()
    summary = export_run(tmp_path / "three", tmp_path / "out")
    assert [s["config_name"] for s in summary["stages"]] == ["stage_three"] and summary["total_samples"] == 32
    start = summary["started_from"]
    assert start["checkpoint"] == str(shipped / "policy.pt")
    assert start["training"]["stages"] == json.loads(json.dumps(first["stages"]))
    assert summary["lineage_samples"] == 32 + 64
    assert summary["lineage_wall_seconds"] == pytest.approx(
        summary["total_wall_seconds"] + first["total_wall_seconds"])
    readme = (tmp_path / "out" / "README.md").read_text()
    assert f"the first from `{shipped / 'policy.pt'}` (itself 0.00 M samples" in readme
    # Started from a run's checkpoint (stage two) or from scratch (stage one): no such record.
    assert "started_from" not in first and "started_from" not in export_run(two_stage_run / "one", tmp_path / "x")


def test_reevaluate_redoes_named_reports_of_a_shipped_controller(two_stage_run, tmp_path, capsys):
    destination = tmp_path / "shipped"
    quick = ["--segments", "1", "--seconds", "0.3", "--workers", "1"]
    assert main(["export", str(two_stage_run / "two"), "--to", str(destination), "--evaluate", "--only",
                 "success_80,tracking_flat", *quick, "--status", "kept", "--json"]) == 0
    assert set(json.loads(capsys.readouterr().out)["evaluation"]) == {"success_80", "tracking_flat"}
    assert sorted(p.name for p in (destination / "evaluation").iterdir()) == ["success_80", "tracking_flat"]
    weights = (destination / "policy.pt").read_bytes()
    kept = (destination / "evaluation" / "tracking_flat" / "results.json").read_text()
    old = (destination / "evaluation" / "success_80" / "results.json").stat().st_mtime_ns
    # In place: the named report is run again (a flat controller's stair grid too, when named), the
    # others and the weights stay, and the README shows all of them under the exporter's status.
    assert main(["export", "--reevaluate", str(destination), "--only", "success_80,stairs", *quick, "--json"]) == 0
    assert set(json.loads(capsys.readouterr().out)["evaluation"]) == {"success_80", "stairs"}
    assert (destination / "evaluation" / "success_80" / "results.json").stat().st_mtime_ns != old
    assert (destination / "evaluation" / "tracking_flat" / "results.json").read_text() == kept
    assert (destination / "policy.pt").read_bytes() == weights
    readme = (destination / "README.md").read_text()
    assert "**Status:** kept" in readme and "### stairs: `stairs`" in readme and "### tracking_flat:" in readme
    for argv, message in [
        (["export", "--reevaluate", str(destination), "--only", "stairs,nope"], "--only: expected names among"),
        (["export", "--reevaluate", str(tmp_path)], "holds no policy.pt"),
        (["export", str(two_stage_run / "two"), "--reevaluate", str(destination)], "--reevaluate: evaluates a shipped"),
        (["export", "--to", str(destination)], "run_dir: required"),
        (["export", str(two_stage_run / "two"), "--to", str(destination), "--only", "stairs"], "--only: only with"),
    ]:
        assert main(argv) == 2, argv
        assert message in capsys.readouterr().err, argv


def test_set_status_changes_the_verdict_and_keeps_weights_and_reports(two_stage_run, tmp_path, capsys):
    destination = tmp_path / "shipped"
    assert main(["export", str(two_stage_run / "two"), "--to", str(destination), "--evaluate", "--only",
                 "tracking_flat", "--segments", "1", "--seconds", "0.3", "--workers", "1", "--status", "first"]) == 0
    capsys.readouterr()
    report = (destination / "evaluation" / "tracking_flat" / "results.json").read_text()
    before, _, _ = load_checkpoint(destination / "policy.pt")
    assert main(["export", "--set-status", str(destination), "--status", "second, after more probes", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["status"] == "second, after more probes"
    networks, _, extra = load_checkpoint(destination / "policy.pt")
    for name, value in before.state_dict().items():
        assert torch.equal(networks.state_dict()[name], value), name
    assert extra["training"] == json.loads((destination / "training.json").read_text())
    assert extra["training"]["status"] == "second, after more probes"
    assert (destination / "evaluation" / "tracking_flat" / "results.json").read_text() == report
    readme = (destination / "README.md").read_text()
    assert "**Status:** second, after more probes" in readme and "first" not in readme.split("## How")[0]
    assert "### tracking_flat:" in readme
    assert main(["export", "--set-status", str(destination), "--status", ""]) == 0
    assert "**Status:**" not in (destination / "README.md").read_text()
    # A record edited by hand on one side only is refused, so the two never silently part.
    (destination / "training.json").write_text(json.dumps({**extra["training"], "variant": "x"}))
    for argv, message in [
        (["export", "--set-status", str(destination), "--status", "t"], "training record differs from training.json"),
        (["export", "--set-status", str(tmp_path), "--status", "t"], "holds no policy.pt"),
        (["export", "--set-status", str(destination)], "--set-status: needs --status TEXT"),
        (["export", str(two_stage_run / "two"), "--set-status", str(destination), "--status", "t"],
         "(got run_dir)"),
    ]:
        assert main(argv) == 2, argv
        assert message in capsys.readouterr().err, argv
