"""ppo.estimator_reads_command false: the estimator's weights on the command entries of o^H stay at
exactly zero through real PPO updates, a resume and a distillation, so v* ignores the command."""

import dataclasses

import pytest
import torch

from diagrams.cli import main
from systems.checkpoint import load_checkpoint
from training.config import named_config
from training.controller_policy import HISTORY_COMMAND_COLUMNS
from training.distill import DistillConfig, distill
from training.ppo import PPOConfig
from training.runner import Runner

FIRST_LAYER = "estimator.mlp.layers.0.weight"


def _config(reads_command=True, **runner):
    c = named_config("smoke")
    env = dataclasses.replace(c.env, robots=["a1"], terrain_kinds=["flat"], episode_length_s=0.1)
    return dataclasses.replace(c, env=env, runner=dataclasses.replace(c.runner, **runner),
                               ppo=dataclasses.replace(c.ppo, estimator_reads_command=reads_command))


def _train(config, run_dir):
    with Runner(config, run_dir, log=lambda m: None) as runner:
        runner.train()
    return run_dir / "checkpoints"


def _first_layer(path):
    networks, _, _ = load_checkpoint(path)
    return networks, networks.state_dict()[FIRST_LAYER]


def test_an_estimator_that_does_not_read_the_command_keeps_those_weights_at_zero(tmp_path):
    # A default stage: its estimator reads the command, and training moves those weights.
    a = _train(_config(iterations=2, checkpoint_every=1), tmp_path / "a")
    _, w1 = _first_layer(a / "model_000001.pt")
    _, w2 = _first_layer(a / "model_000002.pt")
    assert w2[:, HISTORY_COMMAND_COLUMNS].abs().min() > 0
    assert not torch.equal(w1[:, HISTORY_COMMAND_COLUMNS], w2[:, HISTORY_COMMAND_COLUMNS])
    # A stage from it that does not read the command: zeroed at the start, and real updates keep them 0.
    b = _train(_config(reads_command=False, iterations=2, checkpoint_every=1,
                       init_checkpoint=str(a / "model_000002.pt")), tmp_path / "b")
    networks, wb = _first_layer(b / "model_000002.pt")
    assert torch.count_nonzero(wb[:, HISTORY_COMMAND_COLUMNS]) == 0
    others = [c for c in range(wb.shape[1]) if c not in HISTORY_COMMAND_COLUMNS]
    assert not torch.equal(wb[:, others], w2[:, others])  # the rest of the estimator trained
    # So its estimates do not move with the command the history holds.
    history = torch.randn(8, wb.shape[1])
    shifted = history.clone()
    shifted[:, HISTORY_COMMAND_COLUMNS] += 0.7
    with torch.no_grad():
        estimate = lambda h: networks.estimator(networks.estimator_normalizer(h))
        assert torch.equal(estimate(history), estimate(shifted))
    # A resume keeps the run's setting (its config.yaml) and the zeros.
    assert main(["train", "--resume", str(tmp_path / "b"), "--iterations", "3", "--json"]) == 0
    _, wb3 = _first_layer(b / "model_000003.pt")
    assert torch.count_nonzero(wb3[:, HISTORY_COMMAND_COLUMNS]) == 0 and not torch.equal(wb3, wb)


def test_a_distilled_student_learns_its_estimator_without_the_command(tmp_path):
    _train(_config(iterations=1), tmp_path / "teacher")
    teacher_path = tmp_path / "teacher" / "checkpoints" / "model_000001.pt"
    small = DistillConfig(rounds=1, num_envs=4, steps_per_env=15, epochs=2, mini_batch_size=16)
    distill(teacher_path, _config(reads_command=False), tmp_path / "student", small, log=lambda m: None)
    _, teacher = _first_layer(teacher_path)
    _, student = _first_layer(tmp_path / "student" / "checkpoints" / "model_000001.pt")
    assert teacher[:, HISTORY_COMMAND_COLUMNS].abs().min() > 0
    assert torch.count_nonzero(student[:, HISTORY_COMMAND_COLUMNS]) == 0
    others = [c for c in range(student.shape[1]) if c not in HISTORY_COMMAND_COLUMNS]
    assert not torch.equal(student[:, others], teacher[:, others])


def test_estimator_reads_command_must_be_a_bool():
    with pytest.raises(ValueError, match="ppo.estimator_reads_command: must be true or false, got 'no'"):
        PPOConfig(estimator_reads_command="no")
