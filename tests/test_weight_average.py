"""`ppal export --average`: a controller from the mean of the weights of a run's checkpoints."""

from __future__ import annotations

import dataclasses
import json

import pytest
import torch

from diagrams.cli import main
from systems.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from systems.networks import make_networks
from training.config import named_config
from training.export import export_run
from training.runner import Runner
from training.weight_average import average_checkpoints


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A 3-iteration run on A1 with a checkpoint every iteration (smoke keeps the newest 3)."""
    c = named_config("smoke")
    env = dataclasses.replace(c.env, robots=["a1"], terrain_kinds=["flat"])
    runner = dataclasses.replace(c.runner, num_envs=2, steps_per_env=8, workers=1, iterations=3, tensorboard=False)
    root = tmp_path_factory.mktemp("runs") / "average"
    with Runner(dataclasses.replace(c, name="average", env=env, runner=runner), root, log=lambda m: None) as r:
        r.train()
    return root


def _state(path):
    return torch.load(path, map_location="cpu", weights_only=True)["state_dict"]


def test_export_average_is_the_mean_of_the_parameters_with_the_newest_normalisers(run_dir, tmp_path):
    destination = tmp_path / "averaged"
    summary = export_run(run_dir, destination, average=[3, 1, 2])
    members = [_state(run_dir / "checkpoints" / f"model_00000{i}.pt") for i in (1, 2, 3)]
    averaged = _state(destination / "policy.pt")
    load_checkpoint(destination / "policy.pt", expected_variant="moral_plus")
    some_weights_moved = False
    for key, value in averaged.items():
        if "normalizer" in key:  # the newest member's statistics, as they are
            assert torch.equal(value, members[-1][key]), key
            continue
        mean = sum(m[key].to(torch.float64) for m in members) / 3
        assert torch.allclose(value.to(torch.float64), mean, atol=1e-7), key
        some_weights_moved |= not torch.equal(members[0][key], members[-1][key])
    assert some_weights_moved  # three iterations of PPO changed the actor: the mean is not any one member
    # The training record is the newest member's lineage, and says the weights are a mean.
    assert summary["weight_average"] == {"iterations": [1, 2, 3]}
    assert summary["stages"][-1]["last_iteration"] == 3
    extra = torch.load(destination / "policy.pt", map_location="cpu", weights_only=True)["extra"]
    assert extra["weight_average"]["iterations"] == [1, 2, 3] and extra["training"] == summary
    assert json.loads((destination / "training.json").read_text())["weight_average"] == {"iterations": [1, 2, 3]}
    assert "mean of the weights of iterations 1, 2, 3" in (destination / "README.md").read_text()
    # A plain export says nothing of the kind.
    plain = export_run(run_dir, tmp_path / "plain", iteration=3)
    assert "weight_average" not in plain
    assert "mean of the weights" not in (tmp_path / "plain" / "README.md").read_text()


@pytest.mark.parametrize("extra, message", [
    (["--average", "2"], "--average: needs at least 2 different iterations"),
    (["--average", "2,2"], "--average: needs at least 2 different iterations"),
    (["--average", "2,9"], "--average: [9] not among the checkpoints"),
    (["--average", "2,3", "--iteration", "3"], "--average: names the checkpoints itself"),
])
def test_export_average_bad_input_exits_2(run_dir, tmp_path, capsys, extra, message):
    assert main(["export", str(run_dir), "--to", str(tmp_path / "out"), *extra]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "out" / "policy.pt").exists()


def test_export_average_that_is_not_a_list_of_integers_is_a_usage_error(run_dir, tmp_path, capsys):
    with pytest.raises(SystemExit) as exit_info:  # argparse's own: the usage line, exit status 2
        main(["export", str(run_dir), "--to", str(tmp_path / "out"), "--average", "2,three"])
    assert exit_info.value.code == 2
    assert "--average: must be comma-separated integers, got '2,three'" in capsys.readouterr().err


def test_checkpoints_of_different_networks_are_not_averaged(run_dir, tmp_path):
    blind = save_checkpoint(tmp_path / "model_000009.pt", make_networks("moral_blind", seed=0), config={})
    with pytest.raises(CheckpointError, match="only checkpoints of one network can be averaged"):
        average_checkpoints([run_dir / "checkpoints" / "model_000003.pt", blind])
    with pytest.raises(ValueError, match="needs at least 2 checkpoints"):
        average_checkpoints([blind])
