"""Evaluation protocols end to end on tiny configurations, with a controller that holds the nominal pose."""

import csv
import dataclasses
import json

import numpy as np
import pytest
import torch

from diagrams.cli import main
from models.reference_robots import reference_robot
from systems.checkpoint import save_checkpoint
from systems.networks import make_networks
from systems.velocity_command_source import CommandRanges, draw_command
from training.evaluation import (
    SegmentRecipe,
    SuccessCriterion,
    add_payload,
    build_recipes,
    evaluate,
    judge_tracking,
    protocol_config,
    run_recipes,
    segment_seed,
    write_evaluation,
)

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
TINY = dict(segments=2, segment_seconds=2.0, resample_period=1.0, criterion=SuccessCriterion(settle_time=0.5))


@pytest.fixture(scope="module")
def hold_pose(tmp_path_factory):
    """A checkpoint whose actor outputs a = 0 always: q_des = q^n, the robot holds its nominal pose."""
    networks = make_networks("moral_blind", seed=0)
    with torch.no_grad():
        last = networks.actor.mlp.linear_layers()[-1]
        last.weight.zero_()
        last.bias.zero_()
    return save_checkpoint(tmp_path_factory.mktemp("ckpt") / "hold.pt", networks, config={"note": "hold pose"})


def _png(path):
    with open(path, "rb") as f:
        return f.read(8) == PNG_MAGIC


def test_success_protocol_hold_pose_fails_moving_commands(hold_pose, tmp_path):
    config = protocol_config("success", zero_fraction=0.0, **TINY)
    ev = evaluate("success", hold_pose, ["a1"], config, workers=1, progress=False)
    assert ev.variant == "moral_blind" and len(ev.segments) == 2
    limit_speed = config.criterion.linear_abs / (1 - config.criterion.linear_rel)
    limit_turn = config.criterion.yaw_abs / (1 - config.criterion.yaw_rel)
    for s in ev.segments:
        first = draw_command(CommandRanges(zero_fraction=0.0), s.seed, 0)
        assert s.commands[0] == pytest.approx(first.tolist())  # the segment's own seeded command stream
        # Standing still under these commands must fail the tracking part (not by falling).
        assert np.linalg.norm(first[:2]) > limit_speed or abs(first[2]) > limit_turn
        assert not s.success and s.failure == "" and s.tracking_failure.startswith("tracking:")
    row = ev.rows[0]
    assert row["robot"] == "a1" and row["sr"] == 0.0 and row["falls"] == 0 and row["tracking_failures"] == 2
    assert 0 <= row["sr_low"] <= row["sr"] <= row["sr_high"] <= 1
    assert row["rmse_v_x"] > 0.1  # it did not follow
    # Standing still, its error is the command itself: constant per interval, so the settled RMSE is
    # nearly all offset, with almost no ripple about it.
    assert 0 < row["settled_samples"] < row["samples"]
    assert row["rmse_offset_v_x"] <= row["rmse_settled_v_x"] + 1e-12
    assert row["rmse_offset_v_x"] == pytest.approx(row["rmse_settled_v_x"], rel=0.05)

    paths = write_evaluation(ev, tmp_path)
    doc = json.loads((tmp_path / "results.json").read_text())
    assert doc["protocol"] == "success" and doc["variant"] == "moral_blind" and doc["schema_version"] == 1
    assert doc["group_keys"] == ["robot"] and len(doc["segments"]) == 2
    assert doc["config"]["segments"] == 2 and doc["config"]["criterion"]["settle_time"] == 0.5
    with open(paths["csv"]) as f:
        rows = list(csv.DictReader(f))
    assert rows[0]["robot"] == "a1" and float(rows[0]["sr"]) == 0.0
    assert all(_png(p) for p in paths["plots"])
    report = (tmp_path / "report.md").read_text()
    assert "# PPAL-Drake evaluation: `success`" in report and "![success.png](success.png)" in report
    assert "tracking:" in report  # the failed segments are listed
    assert "## Tracking RMSE without the step responses" in report and "settled v_x" in report
    assert "rmse_settled_v_x" in rows[0]


def test_standing_under_zero_command_succeeds(hold_pose):
    config = protocol_config("success", zero_fraction=1.0, **TINY)
    ev = evaluate("success", hold_pose, ["a1", "anymal_c"], config, workers=1, progress=False)
    assert [r["robot"] for r in ev.rows] == ["a1", "anymal_c"]
    assert all(r["sr"] == 1.0 and r["segments"] == 2 for r in ev.rows)
    assert all(s.commands == [[0.0, 0.0, 0.0]] for s in ev.segments)
    assert all(r["rmse_v_yaw"] < 0.05 for r in ev.rows)


def test_sweep_protocol(hold_pose, tmp_path):
    config = protocol_config("sweep", segments=1, segment_seconds=1.5, zero_fraction=1.0,
                             added_mass_fractions=[0.0, 0.5], push_speeds=[0.0, 4.0], frictions=[0.3, 1.0],
                             push_period=1.0)
    ev = evaluate("sweep", hold_pose, ["a1"], config, workers=1, progress=False)
    table = {(r["parameter"], r["value"]): r for r in ev.rows}
    assert set(table) == {("mass", 0.0), ("mass", 0.5), ("push", 0.0), ("push", 4.0), ("friction", 0.3),
                          ("friction", 1.0)}
    for key in (("mass", 0.0), ("mass", 0.5), ("push", 0.0), ("friction", 0.3), ("friction", 1.0)):
        assert table[key]["sr"] == 1.0, key
    assert table[("push", 4.0)]["sr"] == 0.0  # a 4 m/s kick knocks over a robot that only holds its pose
    paths = write_evaluation(ev, tmp_path)
    assert sorted(p.rsplit("/", 1)[1] for p in paths["plots"]) == ["sweep_friction.png", "sweep_mass.png",
                                                                   "sweep_push.png"]
    assert all(_png(p) for p in paths["plots"])


def test_stairs_protocol(hold_pose, tmp_path):
    config = protocol_config("stairs", segments=1, segment_seconds=1.0, zero_fraction=1.0,
                             max_heights=[0.1, 0.2], step_sizes=[0.3])
    ev = evaluate("stairs", hold_pose, None, config, workers=1, progress=False)  # default robot: ANYmal C
    assert [(r["robot"], r["max_height"], r["step_size"]) for r in ev.rows] == [
        ("anymal_c", 0.1, 0.3), ("anymal_c", 0.2, 0.3)]
    assert all(r["sr"] == 1.0 for r in ev.rows)  # standing still on the top platform
    paths = write_evaluation(ev, tmp_path)
    assert [p.rsplit("/", 1)[1] for p in paths["plots"]] == ["stairs_anymal_c.png"] and _png(paths["plots"][0])
    recipe = build_recipes("stairs", config, str(hold_pose), ["anymal_c"])[1]
    assert recipe.terrain == "stairs" and recipe.terrain_params["num_steps"] == 5.0
    assert recipe.terrain_params["max_height"] == 0.2


def test_tracking_protocol(hold_pose, tmp_path):
    config = protocol_config("tracking", segments=1, segment_seconds=1.0, zero_fraction=1.0, rough_sr=0.1)
    ev = evaluate("tracking", hold_pose, ["anymal_c"], config, workers=1, progress=False)
    keys = [(r["terrain"], r["payload"]) for r in ev.rows]
    assert keys == [("flat", 0.0), ("flat", 6.0), ("rough", 0.0), ("rough", 6.0)]
    for r in ev.rows:
        for name in ("v_x", "v_y", "v_yaw", "e_x", "e_y", "e_z"):
            assert np.isfinite(r[f"rmse_{name}"]) and r[f"rmse_{name}"] >= 0
        assert r["rmse_v_x"] < 0.1 and r["samples"] == 50
    paths = write_evaluation(ev, tmp_path)
    names = sorted(p.rsplit("/", 1)[1] for p in paths["plots"])
    assert names == ["tracking_payload_0kg.png", "tracking_payload_6kg.png"]
    report = (tmp_path / "report.md").read_text()
    assert "## RMSE, payload 6 kg" in report and "| robot | terrain | v_x | v_y | v_θ | e_x | e_y | e_z |" in report


def test_payload_moves_mass_and_com_up():
    m = reference_robot("anymal_c")
    p = add_payload(m, 6.0, 0.15)
    assert p.base_mass == pytest.approx(m.base_mass + 6.0)
    expected_z = (m.base_mass * m.base_com[2] + 6.0 * 0.15) / (m.base_mass + 6.0)
    assert p.base_com[2] == pytest.approx(expected_z) and p.base_com[2] > m.base_com[2]
    assert p.base_inertia[0] > 0 and p.base_inertia[1] > 0


def test_pool_results_equal_serial_results(hold_pose):
    config = protocol_config("success", segments=2, segment_seconds=1.0, resample_period=1.0,
                             criterion={"settle_time": 0.5})
    recipes = build_recipes("success", config, str(hold_pose), ["a1"])
    serial = run_recipes(recipes, workers=1, progress=False)
    pooled = run_recipes(recipes, workers=2, progress=False)
    # Bit-identical (json spells NaN the same on both sides; == on NaN would not).
    assert json.dumps([dataclasses.asdict(r) for r in serial]) == json.dumps([dataclasses.asdict(r) for r in pooled])
    assert segment_seed(0, 0) != segment_seed(0, 1) and segment_seed(0, 1) == segment_seed(0, 1)


def test_settled_error_sums_split_step_response_offset_and_ripple():
    from training.evaluation.segment import settled_error_sums

    t = np.arange(0.02, 8.0001, 0.02)  # two 4 s intervals, sampled as a segment samples them
    since = t - np.floor((t - 1e-9) / 4.0) * 4.0
    step = np.where(since < 1.0, 0.8 * np.exp(-since / 0.2), 0.0)  # the response to each new command
    offset = np.where(t <= 4.0, 0.1, -0.2)  # a constant error per interval
    ripple = 0.05 * np.sin(2 * np.pi * 2.0 * t)  # a 2 Hz sway, whole periods over each settled 3 s
    errors = np.column_stack([step + offset + ripple, offset, ripple])
    n, settled, offsets = settled_error_sums(t, errors, 4.0, 1.0)
    settled_mask = since >= 1.0 - 1e-9
    assert n == int(settled_mask.sum()) == 2 * 151
    for i, name in enumerate(("v_x", "v_y", "v_yaw")):
        assert settled[name] == pytest.approx(float(np.sum(errors[settled_mask, i] ** 2)))
    assert offsets["v_y"] == pytest.approx(settled["v_y"])  # a pure offset is all offset
    assert offsets["v_yaw"] == pytest.approx(0.0, abs=1e-4 * settled["v_yaw"])  # a pure ripple is none
    # offset + ripple: the squares add up, as sum e^2 = sum n mean^2 + sum (e - mean)^2 says.
    assert settled["v_x"] == pytest.approx(offsets["v_x"] + settled["v_yaw"], rel=1e-3)
    assert np.sum(errors[:, 0] ** 2) > 1.5 * settled["v_x"]  # the step responses are left out


def test_judge_tracking_on_known_samples():
    criterion = SuccessCriterion(settle_time=1.0)
    t = np.arange(0.02, 4.0001, 0.02)
    cmd = np.tile([0.6, 0.0, 0.0], (t.size, 1))
    following = cmd + np.array([0.05, 0.0, 0.0])
    verdict, intervals = judge_tracking(t, cmd, following, 4.0, criterion)
    assert verdict == "" and len(intervals) == 1 and intervals[0]["passed"]
    verdict, _ = judge_tracking(t, cmd, np.zeros_like(cmd), 4.0, criterion)  # 0.6 > 0.2 + 0.5 * 0.6
    assert verdict.startswith("tracking: planar velocity error 0.600 > 0.500")


@pytest.mark.parametrize("field, value", [("settle_time", -1.0), ("linear_rel", 1.0), ("yaw_abs", float("nan"))])
def test_bad_criterion_names_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        SuccessCriterion(**{field: value})


@pytest.mark.parametrize("protocol, field, value", [
    ("success", "range_fraction", 1.5), ("success", "segments", 0), ("sweep", "frictions", [5.0]),
    ("sweep", "parameters", ["gravity"]), ("stairs", "max_heights", [2.0]), ("tracking", "terrains", ["ice"]),
])
def test_bad_protocol_config_names_the_field(protocol, field, value):
    with pytest.raises(ValueError, match=field):
        protocol_config(protocol, **{field: value})


def test_bad_recipe_names_the_field():
    with pytest.raises(ValueError, match="terrain"):
        SegmentRecipe(checkpoint="x", robot="a1", seed=0, terrain="lava", time_step=0.005)
    with pytest.raises(ValueError, match="time_step"):  # a recipe carries the resolved step
        SegmentRecipe(checkpoint="x", robot="a1", seed=0)


def test_cli_evaluate_json(hold_pose, tmp_path, capsys):
    out = tmp_path / "eval"
    code = main(["evaluate", "--checkpoint", str(hold_pose), "--protocol", "success", "--robots", "a1",
                 "--out", str(out), "--segments", "1", "--seconds", "1", "--workers", "1", "--time-step", "0.0025",
                 "--json"])
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    assert result["protocol"] == "success" and result["segments"] == 1 and result["rows"][0]["robot"] == "a1"
    assert (out / "report.md").exists() and (out / "results.json").exists() and (out / "success.png").exists()
    assert json.loads((out / "results.json").read_text())["config"]["time_step"] == 0.0025


def test_cli_evaluate_runs_at_the_step_the_checkpoint_trained_at(hold_pose, tmp_path, capsys):
    """Without --time-step, the checkpoint's env.simulation.time_step; with it, the flag's; a checkpoint
    whose config records none (hold_pose), SegmentSettings' 5 ms."""
    from systems.checkpoint import checkpoint_time_step, load_checkpoint

    networks, _, _ = load_checkpoint(hold_pose)
    fine = save_checkpoint(tmp_path / "fine.pt", networks, config={"env": {"simulation": {"time_step": 0.002}}})
    assert checkpoint_time_step(fine) == 0.002 and checkpoint_time_step(hold_pose) is None
    for checkpoint, extra, expected in ((fine, [], 0.002), (fine, ["--time-step", "0.005"], 0.005),
                                        (hold_pose, [], 0.005)):
        out = tmp_path / f"eval_{expected}_{len(extra)}"
        assert main(["evaluate", "--checkpoint", str(checkpoint), "--protocol", "success", "--robots", "a1",
                     "--out", str(out), "--segments", "1", "--seconds", "0.2", "--workers", "1", "--json",
                     *extra]) == 0
        capsys.readouterr()
        assert json.loads((out / "results.json").read_text())["config"]["time_step"] == expected
        assert f"at a {1000 * expected:g} ms physics step" in (out / "report.md").read_text()
    # Python callers of evaluate() and build_recipes() get the same default as the command.
    config = protocol_config("success", segments=1, segment_seconds=0.2)
    assert config.time_step is None
    assert evaluate("success", fine, ["a1"], config, progress=False).config.time_step == 0.002
    assert {r.time_step for r in build_recipes("success", config, str(hold_pose), ["a1"])} == {0.005}


def test_a_morphology_yaml_file_is_evaluated_like_a_reference_robot(hold_pose, tmp_path, capsys):
    """--robots takes a user's robot file (here A1 with a 4 kg heavier base): its recipes build that
    morphology, it meets the reference's command streams, and its row is labelled by the file."""
    import dataclasses

    from models.reference_robots import reference_robot
    from training.evaluation.segment import recipe_morphology

    a1 = reference_robot("a1")
    path = tmp_path / "heavy_a1.yaml"
    dataclasses.replace(a1, name="heavy_a1", base_mass=a1.base_mass + 4.0).save_yaml(path)
    config = protocol_config("success", segments=1, segment_seconds=0.5, zero_fraction=1.0, time_step=0.005)
    recipes = build_recipes("success", config, str(hold_pose), ["a1", str(path)])
    assert [r.robot for r in recipes] == ["a1", str(path)] and recipes[0].seed == recipes[1].seed
    assert recipe_morphology(recipes[1]).base_mass == pytest.approx(a1.base_mass + 4.0)
    out = tmp_path / "eval"
    assert main(["evaluate", "--checkpoint", str(hold_pose), "--protocol", "success", "--robots", f"a1,{path}",
                 "--out", str(out), "--segments", "1", "--seconds", "0.5", "--workers", "1", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    assert [r["robot"] for r in rows] == ["a1", str(path)] and all(r["segments"] == 1 for r in rows)
    assert main(["evaluate", "--checkpoint", str(hold_pose), "--protocol", "success", "--robots",
                 str(tmp_path / "missing.yaml"), "--out", str(out), "--segments", "1", "--workers", "1"]) == 2
    assert "robot: no such morphology file" in capsys.readouterr().err


@pytest.mark.parametrize("extra, message", [
    (["--range-fraction", "1.5"], "range_fraction"), (["--stair-heights", "0.1"], "--stair-heights"),
    (["--robots", "spot"], "unknown robot"), (["--workers", "0"], "--workers"),
    (["--time-step", "-0.001"], "time_step"),
    (["--protocol", "sweep", "--push-speeds", "0,fast"], "--push-speeds: expected comma-separated numbers"),
])
def test_cli_evaluate_bad_input_exits_2(hold_pose, tmp_path, capsys, extra, message):
    code = main(["evaluate", "--checkpoint", str(hold_pose), "--protocol", "success", "--out", str(tmp_path),
                 "--segments", "1", "--seconds", "0.5", "--workers", "1", *extra])
    assert code == 2 and message in capsys.readouterr().err


def test_wilson_interval_contains_the_rate_and_ends_at_0_and_1():
    """At 0 and n successes the interval ends at 0 and 1 exactly (rounding left 1 - 1e-16 at 100 of 100,
    and the SR* plot's error bar went negative)."""
    from training.evaluation.metrics import wilson_interval

    for n in range(1, 201):
        assert wilson_interval(0, n)[0] == 0.0 and wilson_interval(n, n)[1] == 1.0
        for k in range(n + 1):
            low, high = wilson_interval(k, n)
            assert 0.0 <= low <= k / n <= high <= 1.0


def test_success_plot_of_perfect_and_zero_rates(tmp_path):
    from training.evaluation.metrics import wilson_interval
    from training.evaluation.plots import plot_success

    rows = [{"robot": robot, "sr": k / 100, "sr_low": wilson_interval(k, 100)[0],
             "sr_high": wilson_interval(k, 100)[1]} for robot, k in (("a1", 100), ("laikago", 0), ("anymal_c", 37))]
    (path,) = plot_success(rows, tmp_path, "SR*")
    assert path.read_bytes().startswith(PNG_MAGIC)
