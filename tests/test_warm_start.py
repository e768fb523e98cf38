"""Runs started from another variant's checkpoint (training/warm_start.py): PPAL from a blind actor
(runner.init_widen_actor), MorAL_blind from MorAL+'s actor with a fresh critic (runner.init_fresh_critic)."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
import torch

from models.reference_robots import reference_robot
from models.terrain.factory import make_terrain
from systems.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from systems.networks import make_networks
from training.config import named_config
from training.env import World
from training.metrics import network_stats
from training.runner import Runner
from training.vector_env import VectorEnv
from training.warm_start import (
    can_widen,
    copy_actor_and_estimator,
    shares_actor,
    shares_networks,
    widen_actor_for_heightmap,
)

SCAN = slice(60, 168)  # Hn in PPAL's o^a: after v* (3), o^h (45), q^n (12); o_m* (17) follows


def _trained_looking(variant: str, seed: int = 1):
    """Networks whose normalisers have seen data, so copying statistics is actually tested."""
    networks = make_networks(variant, seed)
    g = torch.Generator().manual_seed(seed)
    networks.train()
    for normalizer in (networks.estimator_normalizer, networks.actor_normalizer, networks.critic_normalizer):
        normalizer.update(3.0 * torch.randn(64, normalizer.size, generator=g) + torch.randn(normalizer.size, generator=g))
    return networks


def _blind_part(ppal_observation: torch.Tensor) -> torch.Tensor:
    return torch.cat([ppal_observation[:, :SCAN.start], ppal_observation[:, SCAN.stop:]], dim=1)


@pytest.mark.parametrize("source", ["moral_plus", "moral"])
def test_the_widened_actor_acts_as_the_blind_one_whatever_the_scan(source):
    blind = _trained_looking(source)
    ppal = widen_actor_for_heightmap(blind, "ppal")
    assert ppal.variant_name == "ppal" and ppal.actor.mlp.input_size == 185 and ppal.training
    observation = torch.randn(32, 185, generator=torch.Generator().manual_seed(2)) * 2.0
    torch.testing.assert_close(ppal.actor_mean(observation), blind.actor_mean(_blind_part(observation)))
    # The scan changes nothing yet ...
    other_scan = observation.clone()
    other_scan[:, SCAN] += 0.5
    torch.testing.assert_close(ppal.actor_mean(other_scan), ppal.actor_mean(observation))
    # ... but its weights get gradients, so PPO can learn to use it.
    ppal.actor(ppal.actor_normalizer(observation)).square().sum().backward()
    first = ppal.actor.mlp.linear_layers()[0]
    assert first.weight.grad[:, SCAN].abs().sum() > 0
    # Estimator and critic are the source's; the scan's normaliser starts from the critic's H statistics.
    for name in ("estimator", "estimator_normalizer", "critic_normalizer"):
        for key, value in getattr(blind, name).state_dict().items():
            assert torch.equal(getattr(ppal, name).state_dict()[key], value), (name, key)
    for key, value in blind.critic.state_dict().items():
        assert torch.equal(ppal.critic.state_dict()[key], value), key
    critic_scan = blind.critic_normalizer
    assert torch.equal(ppal.actor_normalizer.mean[SCAN], critic_scan.mean[-108:])
    assert torch.equal(ppal.actor_normalizer.std[SCAN], critic_scan.std[-108:])
    assert int(ppal.actor_normalizer.count) == int(blind.actor_normalizer.count) == 64


@pytest.mark.parametrize(("source", "target"), [("moral_blind", "ppal"), ("ppal", "ppal"), ("moral_plus", "moral")])
def test_widening_is_refused_where_it_does_not_apply(source, target):
    assert not can_widen(source, target)
    with pytest.raises(ValueError, match="runner.init_widen_actor.*moral_plus -> ppal"):
        widen_actor_for_heightmap(make_networks(source, 0), target)


def _ppal_run_config(**runner):
    c = named_config("smoke")
    env = dataclasses.replace(c.env, variant="ppal", robots=["a1"], terrain_kinds=["flat", "stairs"])
    r = dataclasses.replace(c.runner, num_envs=2, steps_per_env=8, workers=1, iterations=1, tensorboard=False,
                            action_std=0.2, **runner)
    return dataclasses.replace(c, name="ppal_from_blind", env=env, runner=r)


def test_a_ppal_run_starts_from_a_moral_plus_checkpoint_and_trains(tmp_path):
    blind = _trained_looking("moral_plus")
    path = save_checkpoint(tmp_path / "moral_plus.pt", blind, config={})
    # Without the option, another variant's checkpoint is refused, as before.
    with pytest.raises(CheckpointError, match="'moral_plus' but 'ppal'"):
        Runner(_ppal_run_config(init_checkpoint=str(path)), tmp_path / "refused", log=lambda m: None)
    with pytest.raises(ValueError, match="runner.init_widen_actor: needs runner.init_checkpoint"):
        _ppal_run_config(init_widen_actor=True)

    config = _ppal_run_config(init_checkpoint=str(path), init_widen_actor=True)
    messages = []
    with Runner(config, tmp_path / "run", log=messages.append) as runner:
        observation = torch.randn(8, 185, generator=torch.Generator().manual_seed(3))
        torch.testing.assert_close(runner.networks.actor_mean(observation), blind.actor_mean(_blind_part(observation)))
        assert torch.allclose(runner.networks.actor.std, torch.full((12,), 0.2))
        assert any("actor widened" in m for m in messages)
        start = network_stats(runner.networks, "ppal")
        runner.train()
    trained, _, _ = load_checkpoint(tmp_path / "run" / "checkpoints" / "model_000001.pt", "ppal")
    first = trained.actor.mlp.linear_layers()[0]
    assert first.weight[:, SCAN].abs().sum() > 0  # one PPO update already moved the scan's weights
    # The metrics say so: the scan's weights start at 0 and the run logs their growth.
    assert start["policy/scan_weight_rms"] == 0 and start["policy/other_weight_rms"] > 0.01
    logged = [json.loads(line) for line in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    assert logged[-1]["policy/scan_weight_rms"] == pytest.approx(first.weight[:, SCAN].pow(2).mean().sqrt().item())
    assert 0 < logged[-1]["policy/scan_weight_rms"] < logged[-1]["policy/other_weight_rms"]
    assert "policy/scan_weight_rms" not in network_stats(blind, "moral_plus")


def test_the_widened_controller_rolls_out_exactly_as_the_blind_one_on_stairs():
    """The training rollout path (the vector env's numpy copies of the networks, the noisy scan in the
    actor input, the seeded action noise) gives the same actions, to float32 rounding: the wider dot
    products sum in another order (with the committed MorAL+ checkpoint they came out bit for bit)."""
    blind = _trained_looking("moral_plus")
    blind.eval()
    ppal = widen_actor_for_heightmap(blind, "ppal")
    ppal.eval()
    smoke = named_config("smoke")
    actions = []
    for networks, variant in ((blind, "moral_plus"), (ppal, "ppal")):
        world = World("anymal_c", 0, reference_robot("anymal_c"), "stairs", 0, make_terrain("stairs", 0.5, 3))
        env = VectorEnv(smoke.env, smoke.rewards, networks, variant, 1)
        env.build([world])
        env.reset(0, 11)
        env.refresh()
        actions.append(np.array([env.step().action[0] for _ in range(10)]))
    assert np.abs(actions[0]).max() > 0
    np.testing.assert_allclose(actions[1], actions[0], rtol=0, atol=1e-5)


def test_moral_and_moral_plus_start_each_others_runs_as_they_are(tmp_path):
    """The same networks (MorAL trains on A1, MorAL+ on the four references): no option needed, and the
    run's networks are the checkpoint's to the last weight; other variants are still refused."""
    assert shares_networks("moral", "moral_plus") and shares_networks("moral_plus", "moral")
    assert not shares_networks("moral_blind", "moral_plus") and not shares_networks("moral_plus", "ppal")
    source = _trained_looking("moral")
    path = save_checkpoint(tmp_path / "moral.pt", source, config={})
    config = _ppal_run_config(init_checkpoint=str(path))
    config = dataclasses.replace(config, env=dataclasses.replace(config.env, variant="moral_plus"))
    messages = []
    with Runner(config, tmp_path / "run", log=messages.append) as runner:
        for key, value in source.state_dict().items():
            if not key.endswith("actor.std"):  # the std is the run's runner.action_std
                assert torch.equal(runner.networks.state_dict()[key], value), key
        assert any("moral networks start this moral_plus run" in m for m in messages)
        runner.train()
    assert load_checkpoint(tmp_path / "run" / "checkpoints" / "model_000001.pt", "moral_plus")[0].variant_name == "moral_plus"
    blind = save_checkpoint(tmp_path / "blind.pt", _trained_looking("moral_blind"), config={})
    config = dataclasses.replace(config, runner=dataclasses.replace(config.runner, init_checkpoint=str(blind)))
    with pytest.raises(CheckpointError, match="'moral_blind' but 'moral_plus'"):
        Runner(config, tmp_path / "refused", log=lambda m: None)


def _state(module) -> dict[str, torch.Tensor]:
    return {k: v.detach().clone() for k, v in module.state_dict().items()}


def test_a_fresh_critic_run_keeps_the_actor_through_its_warmup_then_trains_it(tmp_path):
    """runner.init_fresh_critic: a moral_blind run takes a moral_plus checkpoint's actor, estimator and
    their normalisers, keeps its own seeded critic; during runner.critic_warmup_iterations the actor
    does not move (to the last bit) while the critic fits, and after it PPO trains the actor."""
    assert shares_actor("moral_plus", "moral_blind") and not shares_actor("moral_plus", "ppal")
    source = _trained_looking("moral_plus")
    path = save_checkpoint(tmp_path / "moral_plus.pt", source, config={})
    base = _ppal_run_config(init_checkpoint=str(path), init_fresh_critic=True, critic_warmup_iterations=1)
    config = dataclasses.replace(base, env=dataclasses.replace(base.env, variant="moral_blind"),
                                 runner=dataclasses.replace(base.runner, iterations=2))
    fresh = make_networks("moral_blind", config.runner.seed)
    messages = []
    with Runner(config, tmp_path / "run", log=messages.append) as runner:
        for name in ("actor", "estimator", "actor_normalizer", "estimator_normalizer"):
            for key, value in getattr(source, name).state_dict().items():
                if key != "std":  # the std is the run's runner.action_std
                    assert torch.equal(getattr(runner.networks, name).state_dict()[key], value), (name, key)
        for key, value in fresh.critic.state_dict().items():  # the run's own seeded critic, not the source's
            assert torch.equal(runner.networks.critic.state_dict()[key], value), key
        assert runner.networks.critic.mlp.input_size == 113
        assert any("its critic is fresh" in m for m in messages)
        actor, critic = _state(runner.networks.actor), _state(runner.networks.critic)
        first = runner.iterate()
        assert first["policy/critic_only"] == 1.0
        assert first["policy/learning_rate"] == config.ppo.learning_rate  # the KL rule waits for the actor
        for key, value in actor.items():
            assert torch.equal(runner.networks.actor.state_dict()[key], value), key
        assert any(not torch.equal(runner.networks.critic.state_dict()[k], v) for k, v in critic.items())
        second = runner.iterate()
        assert second["policy/critic_only"] == 0.0
        assert any(not torch.equal(runner.networks.actor.state_dict()[k], v) for k, v in actor.items())


def test_fresh_critic_settings_are_checked():
    with pytest.raises(ValueError, match="runner.init_fresh_critic: needs runner.init_checkpoint"):
        _ppal_run_config(init_fresh_critic=True)
    with pytest.raises(ValueError, match="runner.init_fresh_critic: cannot be combined with runner.init_widen_actor"):
        _ppal_run_config(init_checkpoint="x.pt", init_fresh_critic=True, init_widen_actor=True)
    with pytest.raises(ValueError, match=r"runner.critic_warmup_iterations: must be an integer >= 0, got -1"):
        _ppal_run_config(critic_warmup_iterations=-1)
    with pytest.raises(ValueError, match="runner.init_fresh_critic: 'ppal' actors read another input than "
                                         "'moral_blind' actors.*moral_plus -> moral_blind"):
        copy_actor_and_estimator(make_networks("ppal", 0), make_networks("moral_blind", 0))
