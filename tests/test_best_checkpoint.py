"""runner.keep_best: the best policy-mean probe's checkpoint survives pruning, resumes and ships."""

from __future__ import annotations

import dataclasses
import json

import pytest

from diagrams.cli import main
from training.best_checkpoint import BestProbe, probe_score, read_best
from training.checkpoint_files import checkpoint_file, checkpoint_iterations
from training.config import named_config
from training.runner import Runner


def _probe(planar, yaw, falls):
    return {"policy_mean/planar_speed_ratio": planar, "policy_mean/yaw_rate_ratio": yaw,
            "policy_mean/falls_per_env": falls}


def test_probe_score_rewards_tracking_and_charges_falls():
    assert probe_score(_probe(1.0, 1.0, 0.0)) == 1.0
    assert probe_score(_probe(0.0, 0.0, 0.0)) == 0.0
    assert probe_score(_probe(0.8, 0.6, 0.0)) == pytest.approx(0.7)
    assert probe_score(_probe(1.2, 1.0, 0.0)) == pytest.approx(0.9)  # overshoot costs like undershoot
    assert probe_score(_probe(0.8, 0.6, 0.5)) == pytest.approx(0.35)
    assert probe_score(_probe(-0.5, 3.0, 0.0)) == 0.0  # walking backwards or spinning: no credit, no debt
    assert probe_score({"policy_mean/falls_per_env": 0.0, "policy_mean/planar_speed_ratio": 0.5}) == 0.5
    assert probe_score({"loss/value": 1.0}) is None  # not a probe iteration
    assert probe_score(_probe(float("nan"), 1.0, 0.0)) is None


@pytest.fixture(scope="module")
def probed_run(tmp_path_factory):
    c = named_config("smoke")
    env = dataclasses.replace(c.env, robots=["a1"], terrain_kinds=["flat"])
    runner = dataclasses.replace(c.runner, num_envs=2, steps_per_env=8, workers=1, iterations=5, tensorboard=False,
                                 checkpoint_every=100, keep_checkpoints=1, mean_probe_every=1, mean_probe_envs=2,
                                 mean_probe_seconds=0.3)
    run_dir = tmp_path_factory.mktemp("runs") / "probed"
    with Runner(dataclasses.replace(c, name="probed", env=env, runner=runner), run_dir, log=lambda m: None) as r:
        r.train()
    return run_dir


def test_the_best_probe_is_checkpointed_and_spared_by_pruning(probed_run):
    metrics = [json.loads(line) for line in (probed_run / "metrics.jsonl").read_text().splitlines()]
    scores = [(m["policy_mean/score"], m["iteration"]) for m in metrics]
    assert [i for _, i in scores] == [1, 2, 3, 4, 5]
    assert all(s == probe_score(m) and 0 <= s <= 1 for (s, _), m in zip(scores, metrics, strict=True))
    best = read_best(probed_run / "checkpoints")
    first_of_max = max(scores, key=lambda si: (si[0], -si[1]))
    assert (best["score"], best["iteration"]) == first_of_max
    assert best["probe"]["policy_mean/score"] == best["score"]
    # keep_checkpoints 1 keeps the newest pair; the best pair stays beside it.
    kept = sorted({best["iteration"], 5})
    assert checkpoint_iterations(probed_run / "checkpoints", "model") == kept
    assert checkpoint_iterations(probed_run / "checkpoints", "state") == kept


def test_export_ships_the_best_iteration(probed_run, tmp_path, capsys):
    best = read_best(probed_run / "checkpoints")["iteration"]
    assert main(["export", str(probed_run), "--iteration", "best", "--to", str(tmp_path / "out"), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["stages"][-1]["last_iteration"] == best
    with pytest.raises(SystemExit):
        main(["export", str(probed_run), "--iteration", "newest", "--to", str(tmp_path / "x")])
    assert "must be an integer or 'best', got 'newest'" in capsys.readouterr().err
    (tmp_path / "bare" / "checkpoints").mkdir(parents=True)
    (tmp_path / "bare" / "config.yaml").write_text((probed_run / "config.yaml").read_text())
    for i in (1, 2):
        for prefix in ("model", "state"):
            checkpoint_file(tmp_path / "bare" / "checkpoints", i, prefix).write_bytes(
                checkpoint_file(probed_run / "checkpoints", 5, prefix).read_bytes())
    assert main(["export", str(tmp_path / "bare"), "--iteration", "best", "--to", str(tmp_path / "y")]) == 2
    assert "has no checkpoints/best.json" in capsys.readouterr().err


def test_a_resume_forgets_a_best_it_will_redo_or_whose_files_are_gone(tmp_path):
    directory = tmp_path / "checkpoints"
    directory.mkdir()
    best = BestProbe(directory)
    best.take(5, _probe(0.9, 0.9, 0.0))
    best.record(_probe(0.9, 0.9, 0.0))
    for prefix in ("model", "state"):
        checkpoint_file(directory, 5, prefix).write_bytes(b"pair")
    again = BestProbe(directory)
    again.restore(resumed_iteration=4)  # a crash after the best: the resume redoes iteration 5
    assert again.iteration is None and not again.beats({}) and again.beats(_probe(0.0, 0.0, 0.0))
    again.restore(resumed_iteration=7)
    assert again.iteration == 5 and again.score == pytest.approx(0.9)
    assert not again.beats(_probe(0.8, 0.8, 0.0)) and again.beats(_probe(0.95, 0.95, 0.0))
    checkpoint_file(directory, 5, "state").unlink()
    gone = BestProbe(directory)
    gone.restore(resumed_iteration=7)
    assert gone.iteration is None
