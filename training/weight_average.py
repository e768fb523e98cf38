"""One controller from the mean of the weights of several checkpoints of a run (``ppal export --average``).

Late in a PPO run, at a small learning rate, successive checkpoints wander about one basin of weights,
and how well any single one tracks moves from checkpoint to checkpoint by more than the trend (of the
MorAL+ run ``moral_plus_1ms_desync``, iterations 275 and 300 probed ANYmal C's settled v_x RMSE at
0.125 and 0.095 m/s). Averaging the weights of such checkpoints (stochastic weight averaging, Izmailov
et al. 2018; for deep RL, Nikishin et al. 2018, "Improving stability in deep reinforcement learning
with weight averaging") lands nearer the middle of the basin; what it measured here: docs/training.md,
"Averaged weights".

What is averaged: every network parameter (estimator, actor, critic, the action std). What is not: the
observation normalisers are the newest checkpoint's, the statistics the newest weights were trained
with (after millions of samples they barely move between checkpoints, and a mean of variances is not
the variance of anything); config and ``extra`` are the newest's too, with ``extra.weight_average``
naming the members. The checkpoints must be of one variant with one set of layer sizes, so that each
tensor is the same parameter in every member.
"""

from __future__ import annotations

from pathlib import Path

import torch

from systems.checkpoint import CheckpointError, load_checkpoint
from training.checkpoint_files import checkpoint_file, checkpoint_iterations

NORMALISER_PREFIXES = ("estimator_normalizer.", "actor_normalizer.", "critic_normalizer.")
"""State-dict entries taken from the newest member rather than averaged (see the module docstring)."""

ACTION_STD_KEY = "actor_critic.actor.std"


def average_checkpoints(paths) -> dict:
    """The payload of a checkpoint whose parameters are the element-wise mean of `paths`' (each loaded
    and checked by :func:`systems.checkpoint.load_checkpoint`), the last of `paths` being the newest;
    see the module docstring for what is not averaged."""
    paths = [Path(p) for p in paths]
    if len(paths) < 2:
        raise ValueError(f"average: needs at least 2 checkpoints, got {len(paths)}")
    payloads = []
    for path in paths:
        load_checkpoint(path)  # refuses a malformed checkpoint or one whose tensors do not fit its variant
        payloads.append(torch.load(path, map_location="cpu", weights_only=True))
    newest = payloads[-1]
    for path, payload in zip(paths, payloads):
        for key in ("variant", "layer_sizes", "network_config"):
            if payload.get(key) != newest.get(key):
                raise CheckpointError(f"average: {path} has {key} {payload.get(key)!r}, {paths[-1]} has "
                                      f"{newest.get(key)!r}; only checkpoints of one network can be averaged")
    state = {}
    for key, value in newest["state_dict"].items():
        if key.startswith(NORMALISER_PREFIXES) or not torch.is_floating_point(value):
            state[key] = value.clone()
        else:  # accumulate in float64 so the mean of N float32 tensors rounds once
            total = sum(p["state_dict"][key].to(torch.float64) for p in payloads)
            state[key] = (total / len(payloads)).to(value.dtype)
    out = {**newest, "state_dict": state, "extra": {**newest.get("extra", {}), "weight_average": {
        "members": [p.as_posix() for p in paths], "normalisers_from": paths[-1].as_posix()}}}
    if ACTION_STD_KEY in state:
        out["action_std"] = state[ACTION_STD_KEY].tolist()
    return out


def averaged_run_payload(checkpoint_dir, iterations) -> tuple[dict, int]:
    """(the averaged payload, the newest member's iteration) of a run's model checkpoints `iterations`,
    with an error naming ``--average`` where one is missing or listed twice."""
    checkpoint_dir = Path(checkpoint_dir)
    iterations = [int(i) for i in iterations]
    if len(set(iterations)) != len(iterations) or len(iterations) < 2:
        raise ValueError(f"--average: needs at least 2 different iterations, got {iterations}")
    available = checkpoint_iterations(checkpoint_dir, "model")
    missing = [i for i in iterations if i not in available]
    if missing:
        raise ValueError(f"--average: {missing} not among the checkpoints of {checkpoint_dir.parent}: {available} "
                         "(runner.keep_checkpoints sets how many a run keeps, runner.keep_models_every which it keeps besides)")
    iterations = sorted(iterations)
    payload = average_checkpoints([checkpoint_file(checkpoint_dir, i) for i in iterations])
    payload["extra"]["weight_average"]["iterations"] = iterations
    return payload, iterations[-1]
