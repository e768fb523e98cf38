"""How PPO's update trains the estimator: 'separate' (the default) against 'joint' (MorAL+ stages 1-10).

Real controller networks and the real PPO update, on a synthetic rollout whose targets (v, o_m in o^v)
are a fixed function of o^H, so the regression has something to fit.
"""

import dataclasses

import pytest
import torch

from systems.networks import make_networks
from systems.policy import actor_observation_layout
from training.controller_policy import ControllerPolicy
from training.ppo import PPO, PPOConfig

T, N = 8, 32
VARIANT = "moral_blind"


def _rollout(seed=0):
    g = torch.Generator().manual_seed(seed)
    networks = make_networks(VARIANT, 0)
    history = torch.randn(T, N, 270, generator=g)
    critic = torch.randn(T, N, networks.critic.mlp.input_size, generator=g)
    critic[..., 0:3] = 0.5 * history[..., 0:3]  # v: a linear function of o^H
    critic[..., 60:77] = 0.1 * history[..., 3:20]  # o_m likewise
    actor = torch.randn(T, N, networks.actor.mlp.input_size, generator=g)
    return {"actor": actor, "critic": critic, "history": history}, torch.randn(T, N, 12, generator=g), \
        torch.randn(T, N, generator=g), torch.zeros(T, N)


def _trained(config: PPOConfig, updates=1):
    networks = make_networks(VARIANT, 0)
    policy = ControllerPolicy(networks, config.estimator_training)
    ppo = PPO(policy, config, seed=0)
    sizes = {"actor": networks.actor.mlp.input_size, "critic": networks.critic.mlp.input_size, "history": 270}
    before = {k: v.clone() for k, v in networks.state_dict().items()}
    losses = []
    for i in range(updates):
        obs, actions, rewards, dones = _rollout(seed=i)
        ppo.init_storage(T, N, sizes, 12)
        policy.update_normalizers({k: v.flatten(0, 1) for k, v in obs.items()})
        ppo.add_rollout(obs, actions, rewards, dones)
        ppo.compute_returns({k: v[-1] for k, v in obs.items()})
        losses.append(ppo.update()["loss/estimator"])
    return networks, before, ppo, losses


def _changed(networks, before, prefix):
    return any(not torch.equal(v, before[k]) for k, v in networks.state_dict().items()
               if k.startswith(prefix) and "normalizer" not in k)


def test_separate_training_keeps_the_policy_gradient_out_of_the_estimator():
    # beta = 0: the regression term weighs nothing, so only a policy gradient could move the estimator.
    networks, before, _, _ = _trained(PPOConfig(estimator_beta=0.0, estimator_training="separate"))
    assert _changed(networks, before, "actor_critic.actor.mlp")
    assert not _changed(networks, before, "estimator.")


def test_joint_training_lets_the_policy_gradient_into_the_estimator():
    networks, before, _, _ = _trained(PPOConfig(estimator_beta=0.0, estimator_training="joint"))
    assert _changed(networks, before, "actor_critic.actor.mlp") and _changed(networks, before, "estimator.")


def test_separate_training_reads_the_estimates_the_rollout_executed():
    """In 'separate' the actor's input is o^a as stored, whatever the estimator now says."""
    networks = make_networks(VARIANT, 0)
    obs, *_ = _rollout()
    flat = {k: v.flatten(0, 1) for k, v in obs.items()}
    layout = actor_observation_layout(VARIANT)
    separate, joint = ControllerPolicy(networks, "separate"), ControllerPolicy(networks, "joint")
    with torch.no_grad():
        expected = networks.actor(networks.actor_normalizer(flat["actor"]))
        estimate = networks.estimate(flat["history"])
        assert torch.equal(separate.distribution(flat).mean, expected)
        executed = flat["actor"].clone()
        executed[:, layout["velocity_estimate"]] = estimate[:, :3]
        executed[:, layout["morphology_estimate"]] = estimate[:, 3:]
        assert torch.allclose(joint.distribution(flat).mean, networks.actor(networks.actor_normalizer(executed)),
                              atol=1e-6)


def test_separate_estimator_rate_is_fixed_and_the_regression_fits():
    config = PPOConfig(estimator_training="separate", estimator_learning_rate=3e-3, learning_rate=1e-4)
    _, _, ppo, losses = _trained(config, updates=6)
    assert ppo.estimator_optimizer.param_groups[0]["lr"] == 3e-3  # the KL rule leaves it alone
    assert losses[-1] < 0.5 * losses[0]


def test_resuming_with_the_other_estimator_training_is_refused():
    _, _, ppo, _ = _trained(PPOConfig(estimator_training="joint"))
    state = ppo.state_dict()
    networks = make_networks(VARIANT, 0)
    other = PPO(ControllerPolicy(networks, "separate"), PPOConfig(estimator_training="separate"))
    with pytest.raises(ValueError, match="saved optimiser state is of a 'joint' run"):
        other.load_state_dict(state)
    _, _, separate, _ = _trained(PPOConfig())
    again = PPO(ControllerPolicy(make_networks(VARIANT, 0)), PPOConfig())
    again.load_state_dict(separate.state_dict())
    assert again.estimator_optimizer.state_dict()["state"].keys() == separate.estimator_optimizer.state_dict()[
        "state"].keys()


def test_a_policy_and_a_config_that_disagree_are_refused():
    with pytest.raises(ValueError, match="ppo.estimator_training is 'joint' but the policy"):
        PPO(ControllerPolicy(make_networks(VARIANT, 0), "separate"), PPOConfig(estimator_training="joint"))


@pytest.mark.parametrize("field, value, allowed", [("estimator_training", "both", "'separate' or 'joint'"),
                                                   ("estimator_learning_rate", 0.0, r"\(0, 1\)")])
def test_estimator_training_config_errors_name_the_field(field, value, allowed):
    with pytest.raises(ValueError, match=f"ppo.{field}: must be {allowed}"):
        dataclasses.replace(PPOConfig(), **{field: value})


def _fresh_separate_run(tmp_path, **ppo):
    from training.config import load_config
    from training.runner import Runner

    c = load_config("training/configs/moral_blind_flat.yaml")
    c = dataclasses.replace(c, runner=dataclasses.replace(c.runner, num_envs=32, progress=False),
                            ppo=dataclasses.replace(c.ppo, **ppo))
    with Runner(c, tmp_path / "run", log=lambda m: None) as runner:
        for _ in range(3):
            runner.iterate()
        return runner.networks


def test_a_fresh_run_with_the_estimator_trained_apart_stays_finite(tmp_path):
    """Regression: at estimator_learning_rate 1e-3 a fresh moral_blind_flat run's second update
    overflowed (the estimator's o_m* outran the actor's normaliser); the default must train."""
    networks = _fresh_separate_run(tmp_path)
    assert all(torch.isfinite(v).all() for v in networks.state_dict().values())
