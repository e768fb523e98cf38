import json
import subprocess
import sys
from pathlib import Path

import pytest


def ppal(*args, check=True):
    proc = subprocess.run([sys.executable, "-m", "diagrams.cli", *args], capture_output=True, text=True, timeout=300)
    if check:
        assert proc.returncode == 0, proc.stderr
    return proc


def test_simulate_json_from_subprocess():
    out = ppal("simulate", "--robot", "a1", "--seconds", "1", "--standing", "--json").stdout
    result = json.loads(out)  # one JSON object, nothing else on stdout
    assert result["robot"] == "a1" and result["fell"] is False
    assert result["simulated_seconds"] == pytest.approx(1.0)
    assert result["real_time_factor"] > 0 and result["wall_seconds"] > 0
    assert abs(result["final_base_height"] - result["nominal_base_height"]) < 0.05
    # Standing still: the lowest point is the final height give or take the settling, upright.
    assert result["nominal_base_height"] / 2 < result["min_base_height"] <= result["final_base_height"] + 1e-9
    assert 0 <= result["max_tilt_deg"] < 5
    # Standing on its four feet: each foot's bottom rests on the ground, to the contact's millimetres.
    feet = result["foot_heights"]
    assert feet["legs"] == ["LF", "RF", "LH", "RH"] and feet["samples"] == 100  # every 10 ms to 1 s
    assert all(abs(h) < 3e-3 for h in feet["max"] + feet["median"]), feet
    assert feet["fraction_above_0.02"] == 0.0
    # ... and never leaves it: no swings.
    assert feet["swings"]["sample_period"] == pytest.approx(0.01)
    assert feet["swings"]["per_second"] == [0.0] * 4 and feet["swings"]["median_duration"] == [None] * 4
    assert "joint_targets" not in feet  # the standing PD's targets are a fixed input, not a controller's


def test_simulate_html_replay(tmp_path):
    html = tmp_path / "replay.html"
    result = json.loads(ppal("simulate", "--seconds", "0.5", "--standing", "--html", str(html), "--json").stdout)
    text = html.read_text()
    assert result["html"] == str(html)
    assert text.lstrip().lower().startswith("<!doctype html") or "<html" in text[:500].lower()
    assert len(text) > 100_000 and "a1" in text  # self-contained: the viewer's JavaScript is inlined


def test_simulate_without_arguments_runs_the_default_demo():
    """No arguments: the shipped MorAL+ checkpoint through the demo commands, with tracking RMSE and falls
    (without a shipped checkpoint: the standing PD, and a note on stderr saying why)."""
    from diagrams.default_controller import shipped_checkpoint

    proc = ppal("simulate", "--json")
    result = json.loads(proc.stdout)
    if not shipped_checkpoint("moral_plus").exists():
        assert result["controller"] == "standing_pd" and "no shipped" in proc.stderr
        return
    assert result["controller"] == f"moral_plus:{shipped_checkpoint('moral_plus')}"
    assert result["robot"] == "a1" and result["commands"] == "demo"
    assert result["simulated_seconds"] == pytest.approx(16.0)
    phases = result["tracking"]["phases"]
    assert [p["name"] for p in phases] == ["stand", "forward", "lateral", "turn", "stop"]
    assert phases[1]["command"] == [0.6, 0.0, 0.0]
    for row in [result["tracking"], *phases]:
        assert all(row[f"rmse_{a}"] >= 0 for a in ("v_x", "v_y", "v_yaw"))
    # The shipped controller walks the demo (deterministic: the policy mean, seed 0): it moves forward
    # and turns at more than half the commanded rates, and stays up.
    forward, turn = phases[1], phases[3]
    assert result["falls"] == 0
    assert forward["mean_velocity"][0] > 0.5 * forward["command"][0]
    assert turn["mean_velocity"][2] > 0.5 * turn["command"][2]
    # Walking, the feet leave the ground (their heights are reported per phase as the tracking is).
    walk = result["foot_heights"]["phases"][1]
    assert walk["name"] == "forward" and max(walk["max"]) > 0.005
    swings = walk["swings"]
    assert all(n > 0 for n in swings["per_second"]), swings
    assert all(0 < d < 4.0 for d in swings["median_duration"]) and all(a > 0 for a in swings["median_apex"])
    # ... and the joint targets move: per leg, their rms change per update and where their power lies.
    targets = walk["joint_targets"]
    assert all(r > 0 for r in targets["rms_change"]) and all(0 < f <= 50 for f in targets["dominant_hz"])
    assert all(0 <= x <= 1 for x in targets["fraction_above_hz"]), targets


def test_simulate_standing_refuses_a_controller():
    proc = ppal("simulate", "--standing", "--variant", "moral_plus", check=False)
    assert proc.returncode == 2 and "--standing: holds the pose with the joint PD" in proc.stderr


def test_simulate_sampled_robot():
    result = json.loads(ppal("simulate", "--robot", "anymal_c", "--sample", "1", "--seed", "3",
                             "--seconds", "0.5", "--json").stdout)
    assert result["robot"] == "anymal_c_s3_1" and result["sample"] == 1


def test_unknown_robot_is_a_clear_error():
    proc = ppal("simulate", "--robot", "spot", check=False)
    assert proc.returncode == 2
    assert "known robots: a1, aliengo, anymal_b, anymal_c, laikago" in proc.stderr
    assert proc.stdout == ""


def test_robots_json():
    robots = {r["name"]: r for r in json.loads(ppal("robots", "--json").stdout)["robots"]}
    assert set(robots) == {"a1", "aliengo", "anymal_b", "anymal_c", "laikago"}
    assert robots["laikago"]["role"] == "test"
    assert len(robots["a1"]["descriptor"]) == 17
    assert set(robots["a1"]["nominal_foot_positions"]) == {"LF", "RF", "LH", "RH"}
    assert len(robots["a1"]["scan_grid"]) == 108 and len(robots["a1"]["scan_grid"][0]) == 2


def test_robots_save_yaml_writes_loadable_reference_morphologies(tmp_path):
    from models.morphology import Morphology
    from models.reference_robots import reference_robot

    robots = json.loads(ppal("robots", "--save-yaml", str(tmp_path), "--json").stdout)["robots"]
    assert {Path(r["yaml"]).name for r in robots} == {f"{n}.yaml" for n in ("a1", "aliengo", "anymal_b", "anymal_c", "laikago")}
    assert Morphology.load_yaml(tmp_path / "laikago.yaml") == reference_robot("laikago")


def test_every_subcommand_has_help_and_json():
    for command in ("robots", "simulate"):
        text = ppal(command, "--help").stdout
        assert "--json" in text


def test_default_demo_loads_the_shipped_checkpoint(tmp_path, monkeypatch, capsys):
    """The shipped-checkpoint path of `ppal simulate` with no arguments, whatever the repository ships:
    a checkpoint put where the default rule looks is loaded, the demo commands run, and --json reports
    per-phase tracking RMSE and falls."""
    import diagrams.default_controller as default_controller
    from diagrams.cli import main
    from systems.checkpoint import save_checkpoint
    from systems.networks import make_networks

    shipped = tmp_path / "moral_plus" / "policy.pt"
    shipped.parent.mkdir()
    save_checkpoint(shipped, make_networks("moral_plus", 3), config={})
    monkeypatch.setattr(default_controller, "shipped_checkpoint",
                        lambda variant: tmp_path / variant / "policy.pt")
    assert main(["simulate", "--seconds", "5.5", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["controller"] == f"moral_plus:{shipped}" and result["commands"] == "demo"
    phases = result["tracking"]["phases"]
    assert [p["name"] for p in phases] == ["stand", "forward", "lateral", "turn", "stop"]
    # Checks every 0.05 s from 0.05 to 5.5 s; a phase owns [start, end).
    assert [p["samples"] for p in phases] == [19, 80, 11, 0, 0]
    assert result["falls"] == int(result["fell"])
    assert phases[1]["rmse_v_x"] is not None and phases[3]["rmse_v_x"] is None and phases[3]["mean_velocity"] is None


def test_simulate_runs_at_the_step_the_checkpoint_trained_at(tmp_path, capsys):
    """`ppal simulate --checkpoint`: the physics step its config records (a gait can depend on it,
    benchmarks/time_step_convergence.py), unless --time-step says otherwise; --json reports the step."""
    from diagrams.cli import main
    from systems.checkpoint import save_checkpoint
    from systems.networks import make_networks

    checkpoint = save_checkpoint(tmp_path / "fine.pt", make_networks("moral_blind", 0),
                                 config={"env": {"simulation": {"time_step": 0.002}}})
    for extra, expected in (([], 0.002), (["--time-step", "0.0025"], 0.0025)):
        assert main(["simulate", "--checkpoint", str(checkpoint), "--seconds", "0.2", "--json", *extra]) == 0
        result = json.loads(capsys.readouterr().out)
        assert result["time_step"] == expected and result["simulated_seconds"] == pytest.approx(0.2)
    assert main(["simulate", "--standing", "--seconds", "0.1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["time_step"] == 0.005
