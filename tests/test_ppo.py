"""PPO core: GAE against a hand-computed example, time-out bootstrapping, and real learning on a numpy task."""

import numpy as np
import pytest
import torch

from training.ppo import PPO, MlpActorCritic, PPOConfig
from training.storage import RolloutStorage


def test_gae_matches_hand_computed_example_with_a_time_out():
    # T = 3, one env; the episode is cut by a time-out after step 1 and the caller has already
    # added gamma * V(s_final) = 0.9 * 4.0 to r_1 (2 -> 5.6).
    s = RolloutStorage(3, 1, {"policy": 1}, 1)
    s.rewards[:, 0] = torch.tensor([1.0, 5.6, 3.0])
    s.values[:, 0] = torch.tensor([0.5, 1.0, 1.5])
    s.dones[:, 0] = torch.tensor([0.0, 1.0, 0.0])
    s.step = 3
    s.compute_returns(torch.tensor([2.0]), gamma=0.9, lam=0.8)
    # t=2: delta = 3 + 0.9*2 - 1.5 = 3.3;  t=1 (done): delta = 5.6 - 1.0 = 4.6
    # t=0: delta = 1 + 0.9*1.0 - 0.5 = 1.4; A_0 = 1.4 + 0.9*0.8*4.6 = 4.712
    assert torch.allclose(s.advantages[:, 0], torch.tensor([4.712, 4.6, 3.3]))
    assert torch.allclose(s.returns[:, 0], torch.tensor([5.212, 5.6, 4.8]))


class _ValueIsFirstObservation(MlpActorCritic):
    """A policy whose value is known exactly: V(obs) = obs[0]."""

    def value(self, obs):
        return obs["policy"][:, 0]


def test_time_out_bootstraps_the_value_of_the_final_state():
    ppo = PPO(_ValueIsFirstObservation(1, 1), PPOConfig(gamma=0.9))
    ppo.init_storage(1, 2, {"policy": 1}, 1)
    ppo.act({"policy": torch.tensor([[0.5], [0.5]])})
    ppo.process_env_step(torch.tensor([1.0, 1.0]), dones=torch.tensor([1.0, 1.0]), timeouts=torch.tensor([1.0, 0.0]),
                         final_observations={"policy": torch.tensor([[4.0], [7.0]])})
    # env 0 timed out: r += 0.9 * V(final) = 3.6; env 1 failed: no bootstrap.
    assert torch.allclose(ppo.storage.rewards[0], torch.tensor([4.6, 1.0]))


def test_config_errors_name_the_field():
    with pytest.raises(ValueError, match="ppo.gamma"):
        PPOConfig(gamma=1.5)
    with pytest.raises(ValueError, match="ppo.schedule"):
        PPOConfig(schedule="cosine")


class PointMass:
    """x' = x + 0.1 u in 2-D, reward -|x'|^2, 40-step episodes ending in a time-out; numpy, batched, seeded."""

    def __init__(self, num_envs: int, seed: int):
        self.rng = np.random.default_rng(seed)
        self.x = self.rng.uniform(-1, 1, (num_envs, 2))
        self.t = np.zeros(num_envs, int)

    def step(self, u: np.ndarray):
        self.x = self.x + 0.1 * np.clip(u, -3, 3)
        reward = -np.sum(self.x**2, axis=1)
        self.t += 1
        timeout = self.t >= 40
        final = self.x.copy()
        self.x[timeout] = self.rng.uniform(-1, 1, (int(timeout.sum()), 2))
        self.t[timeout] = 0
        return reward, timeout, final


def _greedy_return(policy, seed=123) -> float:
    env = PointMass(64, seed)
    total = np.zeros(64)
    for _ in range(40):
        with torch.no_grad():
            u = policy.distribution({"policy": torch.tensor(env.x, dtype=torch.float32)}).mean.numpy()
        r, _, _ = env.step(u)
        total += r
    return float(total.mean())


def test_ppo_learns_a_point_mass_task():
    torch.manual_seed(0)
    policy = MlpActorCritic(2, 2, hidden=(32, 32), action_std=1.0, seed=0)
    ppo = PPO(policy, PPOConfig(gamma=0.95, lam=0.95, learning_rate=3e-3, num_mini_batches=4, max_learning_rate=1e-2),
              seed=0)
    env = PointMass(64, seed=0)
    ppo.init_storage(40, 64, {"policy": 2}, 2)
    before = _greedy_return(policy)
    for _ in range(40):
        for _ in range(40):
            obs = {"policy": torch.tensor(env.x, dtype=torch.float32)}
            actions = ppo.act(obs)
            reward, timeout, final = env.step(actions.numpy())
            ppo.process_env_step(torch.tensor(reward, dtype=torch.float32), torch.tensor(timeout, dtype=torch.float32),
                                 torch.tensor(timeout, dtype=torch.float32),
                                 {"policy": torch.tensor(final, dtype=torch.float32)})
        ppo.compute_returns({"policy": torch.tensor(env.x, dtype=torch.float32)})
        stats = ppo.update()
    after = _greedy_return(policy)
    # Doing nothing scores about -40 * 2/3 = -26.7; driving x to 0 at full speed about -4.
    assert before < -15
    assert after > -8, (before, after)
    assert np.isfinite(stats["policy/kl"]) and stats["policy/learning_rate"] > 0


def test_mini_batches_pair_each_step_with_its_episode_successor():
    # T = 3, N = 2; env 1's episode ends at step 0, so its pair (0 -> 1) crosses a reset.
    s = RolloutStorage(3, 2, {"policy": 1}, 1)
    s.observations["policy"][:, :, 0] = torch.tensor([[0.0, 10.0], [1.0, 11.0], [2.0, 12.0]])
    s.dones[0, 1] = 1.0
    s.step = 3
    (batch,) = s.mini_batches(1, 1, torch.Generator().manual_seed(0), with_next=True)
    pairs = {(float(o), float(n), float(v)) for o, n, v in
             zip(batch["obs/policy"][:, 0], batch["next/obs/policy"][:, 0], batch["next_valid"])}
    assert {(o, n) for o, n, v in pairs if v == 1.0} == {(0.0, 1.0), (1.0, 2.0), (11.0, 12.0)}
    assert {o for o, n, v in pairs if v == 0.0} == {10.0, 2.0, 12.0}  # reset, and the rollout's last step
    (plain,) = s.mini_batches(1, 1, torch.Generator().manual_seed(0))
    assert not any(k.startswith("next") for k in plain)


def _alternating_rollout(ppo: PPO, num_steps=16, num_envs=8):
    """Observations flip between +1 and -1 every step; rewards 0 (the surrogate only chases the critic's noise)."""
    ppo.init_storage(num_steps, num_envs, {"policy": 1}, 1)
    sign = 1.0
    for _ in range(num_steps):
        obs = {"policy": torch.full((num_envs, 1), sign)}
        ppo.act(obs)
        ppo.process_env_step(torch.zeros(num_envs), torch.zeros(num_envs))
        sign = -sign
    ppo.compute_returns({"policy": torch.full((num_envs, 1), sign)})


def _mean_gap(policy) -> float:
    with torch.no_grad():
        mean = policy.distribution({"policy": torch.tensor([[1.0], [-1.0]])}).mean
    return float((mean[0] - mean[1]).abs())


@pytest.mark.parametrize("coef", [0.0, 1.0])
def test_action_smoothness_loss_shrinks_the_mean_step_to_step_change(coef):
    policy = MlpActorCritic(1, 1, hidden=(16,), action_std=0.5, seed=3)
    with torch.no_grad():  # make the mean flip with the observation: a vibrating closed loop
        policy.actor[-1].weight.mul_(20.0)
    before = _mean_gap(policy)
    ppo = PPO(policy, PPOConfig(action_smoothness_coef=coef, learning_rate=1e-2, schedule="fixed",
                                max_learning_rate=1e-2, num_mini_batches=2), seed=0)
    for _ in range(10):
        _alternating_rollout(ppo)
        stats = ppo.update()
    after = _mean_gap(policy)
    assert before > 0.5
    if coef == 0.0:
        assert "loss/action_smoothness" not in stats
        assert after > 0.9 * before, (before, after)  # PPO alone leaves the flip in place
    else:
        assert stats["loss/action_smoothness"] >= 0.0
        assert after < 0.5 * before, (before, after)


def test_action_smoothness_coef_is_validated():
    with pytest.raises(ValueError, match="ppo.action_smoothness_coef"):
        PPOConfig(action_smoothness_coef=-0.1)
