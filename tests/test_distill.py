"""DAgger distillation (training/distill.py): real networks, real vectorised Drake rollouts, real files."""

import dataclasses
import json

import pytest
import torch

from diagrams.cli import main
from systems.checkpoint import load_checkpoint, save_checkpoint
from systems.networks import NetworkConfig, make_networks
from systems.policy import actor_observation_layout
from training.config import config_to_dict, named_config, save_config
from training.distill import DistillConfig, distill, with_estimates
from training.export import lineage

SMALL = DistillConfig(rounds=2, num_envs=4, steps_per_env=15, epochs=2, mini_batch_size=16)


def _config():
    c = named_config("smoke")
    env = dataclasses.replace(c.env, robots=["a1"], terrain_kinds=["flat"], episode_length_s=0.2)
    return dataclasses.replace(c, env=env)


def _teacher_run(tmp_path):
    """A teacher checkpoint inside a run directory, as training leaves one."""
    run = tmp_path / "teacher_run"
    (run / "checkpoints").mkdir(parents=True)
    config = _config()
    save_config(config, run / "config.yaml")
    (run / "metrics.jsonl").write_text("".join(json.dumps({"iteration": i, "time/iteration_s": 1.0}) + "\n"
                                               for i in (1, 2, 3)))
    networks = make_networks("moral_plus", 3, NetworkConfig(action_std=0.2))
    return save_checkpoint(run / "checkpoints" / "model_000003.pt", networks, config_to_dict(config)), networks


def test_distill_writes_a_run_the_export_lineage_follows(tmp_path):
    teacher_path, teacher = _teacher_run(tmp_path)
    row = distill(teacher_path, _config(), tmp_path / "student", SMALL, log=lambda m: None)
    run = tmp_path / "student"
    rows = [json.loads(line) for line in (run / "metrics.jsonl").read_text().splitlines()]
    assert [r["iteration"] for r in rows] == [1, 2] and rows[-1] == row
    assert rows[0]["distill/behaviour"] == "teacher" and rows[1]["distill/behaviour"] == "student"
    assert rows[0]["distill/action_rmse"] == 0.0  # the student starts as the teacher's copy
    assert rows[1]["distill/samples"] == 2 * 4 * 15  # DAgger aggregates the rounds
    student, _, extra = load_checkpoint(run / "checkpoints" / "model_000002.pt", "moral_plus")
    assert extra["distilled_from"] == str(teacher_path)
    s, t = student.state_dict(), teacher.state_dict()
    assert all(torch.equal(s[k], t[k]) for k in t if ".critic." in k or "normalizer" in k)  # kept
    assert not torch.equal(s["estimator.mlp.layers.0.weight"], t["estimator.mlp.layers.0.weight"])
    assert not torch.equal(s["actor_critic.actor.mlp.layers.0.weight"], t["actor_critic.actor.mlp.layers.0.weight"])
    # ppal export follows it back to the teacher's run.
    assert [st.run_dir.name for st in lineage(run, 2)] == ["teacher_run", "student"]
    assert lineage(run, 2)[-1].config["name"] == "smoke_distill"
    with pytest.raises(ValueError, match="run_dir: .* already holds a run"):
        distill(teacher_path, _config(), run, SMALL, log=lambda m: None)


def test_distill_fits_the_estimator_to_the_true_velocity(tmp_path):
    """The fitted estimator is closer to v and o_m than the random teacher's, on the data it saw."""
    teacher_path, teacher = _teacher_run(tmp_path)
    config = dataclasses.replace(SMALL, rounds=1, epochs=30, steps_per_env=25)
    row = distill(teacher_path, _config(), tmp_path / "student", config, log=lambda m: None)
    # The fit's last-pass loss (the paper's v + o_m regression) against the random teacher's on a rollout.
    assert row["distill/estimator_loss"] < 0.5 * _teacher_loss(teacher)


def _teacher_loss(teacher):
    """The teacher estimator's regression loss on a fresh rollout of the same environment."""
    from training.controller_policy import ControllerPolicy
    from training.distill import _snapshot
    from training.vector_worker import VectorRolloutWorker
    from training.worker import RolloutRequest, WorkerSpec

    config = _config()
    worker = VectorRolloutWorker(WorkerSpec(config_to_dict(config), 0, 4, seed=0))
    weights = {k: v.numpy() for k, v in teacher.state_dict().items()}
    r = worker.collect(RolloutRequest(1, 25, weights, _snapshot(config, 0)))
    obs = {k: torch.from_numpy(getattr(r, k)).flatten(0, 1) for k in ("actor", "critic", "history")}
    with torch.no_grad():
        return float(ControllerPolicy(teacher).auxiliary_loss(obs))


def test_with_estimates_replaces_only_the_estimate_slices():
    layout = actor_observation_layout("moral_plus")
    actor, estimate = torch.zeros(2, 77), torch.arange(20.0).expand(2, 20)
    out = with_estimates(actor, estimate, "moral_plus")
    assert torch.equal(out[:, layout["velocity_estimate"]], estimate[:, :3])
    assert torch.equal(out[:, layout["morphology_estimate"]], estimate[:, 3:])
    assert torch.count_nonzero(out) == 2 * 19 and torch.count_nonzero(actor) == 0  # 0.0 is one of them; input kept


@pytest.mark.parametrize("field, value", [("rounds", 0), ("num_envs", 1.5), ("learning_rate", 1.0), ("seed", -1)])
def test_distill_config_errors_name_the_field(field, value):
    with pytest.raises(ValueError, match=f"distill.{field}: must be"):
        dataclasses.replace(DistillConfig(), **{field: value})


def test_ppal_distill_cli(tmp_path, capsys):
    teacher_path, _ = _teacher_run(tmp_path)
    code = main(["distill", str(teacher_path), "--run-dir", str(tmp_path / "s"), "--rounds", "1", "--envs", "2",
                 "--steps", "10", "--epochs", "1", "--json"])
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    assert out["run_dir"] == str(tmp_path / "s") and out["last_round"]["iteration"] == 1
    assert (tmp_path / "s" / "distill.yaml").is_file() and (tmp_path / "s" / "checkpoints" / "model_000001.pt").is_file()
