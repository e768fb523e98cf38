"""Rollout storage for PPO: transitions of N environments over T steps, GAE, and mini-batches.

Tensors are (T, N, ...) in time order. ``observations`` is a dict of named
tensors (for our controllers ``actor``, ``critic`` and ``history``), so the
same storage serves the estimator-in-the-loop controller and a plain
actor-critic on a toy task.
"""

from __future__ import annotations

from collections.abc import Iterator

import torch


class RolloutStorage:
    def __init__(self, num_steps: int, num_envs: int, observation_sizes: dict[str, int], action_size: int):
        if num_steps < 1 or num_envs < 1:
            raise ValueError(f"rollout storage: num_steps and num_envs must be >= 1, got {num_steps}, {num_envs}")
        self.num_steps, self.num_envs, self.action_size = int(num_steps), int(num_envs), int(action_size)
        T, N = self.num_steps, self.num_envs
        self.observations = {k: torch.zeros(T, N, s) for k, s in observation_sizes.items()}
        self.actions = torch.zeros(T, N, action_size)
        self.rewards = torch.zeros(T, N)
        self.dones = torch.zeros(T, N)
        self.values = torch.zeros(T, N)
        self.log_probs = torch.zeros(T, N)
        self.action_mean = torch.zeros(T, N, action_size)
        self.action_std = torch.zeros(T, N, action_size)
        self.returns = torch.zeros(T, N)
        self.advantages = torch.zeros(T, N)
        self.step = 0

    def clear(self) -> None:
        self.step = 0

    @property
    def full(self) -> bool:
        return self.step == self.num_steps

    def add(self, observations: dict[str, torch.Tensor], actions, rewards, dones, values, log_probs,
            action_mean, action_std) -> None:
        """Append one step for all N environments."""
        if self.step >= self.num_steps:
            raise RuntimeError("rollout storage is full: call clear() after the update")
        t = self.step
        for k, v in observations.items():
            self.observations[k][t] = v
        self.actions[t], self.rewards[t], self.dones[t] = actions, rewards, dones
        self.values[t], self.log_probs[t] = values, log_probs
        self.action_mean[t], self.action_std[t] = action_mean, action_std
        self.step += 1

    def compute_returns(self, last_values: torch.Tensor, gamma: float, lam: float) -> None:
        """Generalised advantage estimation (Schulman et al. 2016), backwards in time.

        With d_t = 1 if the episode ended at step t (its next observation is the
        first of a new episode):

            delta_t = r_t + gamma * (1 - d_t) * V(s_{t+1}) - V(s_t)
            A_t     = delta_t + gamma * lam * (1 - d_t) * A_{t+1}
            R_t     = A_t + V(s_t)          (the value target)

        V(s_T) is ``last_values``. Time-outs are not failures: the caller has
        already added gamma * V(s_final) to r_t at a time-out (bootstrapping
        the value of the state the episode was cut in), so d_t = 1 there only
        stops the recursion from running into the next episode.
        """
        advantage = torch.zeros(self.num_envs)
        for t in reversed(range(self.num_steps)):
            next_values = last_values if t == self.num_steps - 1 else self.values[t + 1]
            not_done = 1.0 - self.dones[t]
            delta = self.rewards[t] + gamma * not_done * next_values - self.values[t]
            advantage = delta + gamma * lam * not_done * advantage
            self.advantages[t] = advantage
        self.returns = self.advantages + self.values

    def mini_batches(self, num_mini_batches: int, num_epochs: int, generator: torch.Generator | None = None,
                     with_next: bool = False) -> Iterator[dict[str, torch.Tensor]]:
        """`num_epochs` passes over a random permutation of all T*N samples, in `num_mini_batches` pieces.

        With `with_next`, each sample also carries the observation of its environment's next step
        (``next/obs/<name>``) and ``next_valid``: 1 where that step is in the same episode and in this
        rollout, 0 after the episode ended (``dones``) and at the rollout's last step, whose next
        observation is not stored (PPO's action-smoothness term reads these pairs).
        """
        total = self.num_steps * self.num_envs
        if not 1 <= num_mini_batches <= total:
            raise ValueError(f"num_mini_batches: must be in [1, {total}] (T*N samples), got {num_mini_batches}")
        flat = {
            "actions": self.actions.flatten(0, 1), "values": self.values.flatten(0, 1),
            "returns": self.returns.flatten(0, 1), "advantages": self.advantages.flatten(0, 1),
            "log_probs": self.log_probs.flatten(0, 1), "action_mean": self.action_mean.flatten(0, 1),
            "action_std": self.action_std.flatten(0, 1),
        }
        for k, v in self.observations.items():
            flat[f"obs/{k}"] = v.flatten(0, 1)
        if with_next:
            # Step t's successor is t + 1 in the same column; the last row points at itself, masked.
            following = torch.cat([torch.arange(1, self.num_steps), torch.tensor([self.num_steps - 1])])
            for k, v in self.observations.items():
                flat[f"next/obs/{k}"] = v[following].flatten(0, 1)
            valid = 1.0 - self.dones
            valid[-1] = 0.0
            flat["next_valid"] = valid.flatten(0, 1)
        size = total // num_mini_batches
        for _ in range(num_epochs):
            order = torch.randperm(total, generator=generator)
            for i in range(num_mini_batches):
                index = order[i * size:(i + 1) * size]
                yield {k: v[index] for k, v in flat.items()}
