"""Proximal Policy Optimisation (Schulman et al. 2017) the way rsl_rl does it: act / process_env_step / compute_returns / update.

The algorithm only talks to a *policy* object with four methods, so the same
code trains the controller networks (estimator in the loop, see
``training/controller_policy.py``) and the small :class:`MlpActorCritic` of the
tests:

- ``distribution(obs) -> torch.distributions.Normal`` (diagonal, per action dim)
- ``value(obs) -> (B,)``
- ``auxiliary_loss(obs) -> scalar or None`` (the estimator regression for our controllers)
- ``auxiliary_parameters()``: the parameters only the auxiliary loss trains (the estimator; none
  for a policy without one)
- ``update_normalizers(obs)``, and ``parameters()``

``obs`` is a dict of named (B, ...) tensors. Loss (the paper's):
``beta * auxiliary + (1 - beta) * (surrogate + value_coef * value_loss - entropy_coef * entropy)``;
without an auxiliary loss, just the bracket. ``estimator_training`` says how the gradients of that one
loss reach the estimator (PPOConfig's field docstring).

Two ways to fill the storage:
- step by step (``act`` then ``process_env_step``), for environments living in this process;
- a whole rollout at once (``add_rollout``), for rollouts that process-pool workers
  collected with the Policy LeafSystem: the behaviour log-probabilities and values
  are recomputed here from the stored observations and actions, with the very weights
  the workers ran.
"""


import math
from dataclasses import dataclass

import torch
from torch import nn

from training.storage import RolloutStorage


@dataclass(kw_only=True)
class PPOConfig:
    """PPO hyper-parameters; defaults are the paper's (appendix table) and rsl_rl's where the paper is silent."""

    gamma: float = 0.997
    """Discount factor, in (0, 1]."""
    lam: float = 0.95
    """GAE lambda, in [0, 1]."""
    num_learning_epochs: int = 4
    """Passes over the rollout per update."""
    num_mini_batches: int = 6
    """Mini-batches per epoch."""
    clip_param: float = 0.2
    """PPO ratio clip epsilon (rsl_rl)."""
    value_loss_coef: float = 0.5
    """Weight of the value loss."""
    entropy_coef: float = 0.0
    """Weight of the entropy bonus (0 in the paper)."""
    use_clipped_value_loss: bool = True
    """Clip the value change like the ratio (rsl_rl)."""
    learning_rate: float = 1e-3
    """Initial Adam learning rate."""
    schedule: str = "adaptive"
    """'adaptive' (KL-driven, the paper's) or 'fixed'."""
    desired_kl: float = 0.01
    """Target KL for the adaptive schedule: lr / 1.5 above 2x, lr * 1.5 below 0.5x."""
    min_learning_rate: float = 1e-5
    """Lower clamp of the adaptive learning rate."""
    max_learning_rate: float = 1e-2
    """Upper clamp of the adaptive learning rate."""
    max_grad_norm: float = 1.0
    """Global gradient-norm clip."""
    estimator_beta: float = 0.04
    """beta of beta * (MSE(v, v*) + MSE(o_m, o_m*)) + (1 - beta) * loss_pi."""
    estimator_training: str = "separate"
    """How that loss trains the estimator. 'separate': the actor reads the estimates the rollout
    executed (no policy gradient into the estimator), and the estimator's own Adam steps at the fixed
    estimator_learning_rate on the regression term alone. 'joint': one Adam at the KL-adapted learning
    rate, and the policy loss flows through re-computed estimates into the estimator too (the MorAL+
    stages 1-10 trained so; with a KL-limited rate of 2e-5 the estimator hardly regressed: v* erred by
    0.2-0.4 m/s, about the speeds' own spread, docs/training.md)."""
    estimator_learning_rate: float = 1e-4
    """Adam learning rate of the estimator under estimator_training 'separate', in (0, 1). A fresh
    estimator's outputs travel from about 0 to their targets (base masses up to 26 kg), and the actor's
    normaliser, fitted to the earlier outputs, turns a fast move into inputs of hundreds of standard
    deviations: at 1e-3 a fresh run's update overflowed in its second iteration. From a trained
    estimator 1e-3 is safe (MorAL+ stage 12)."""

    estimator_reads_command: bool = True
    """Whether the estimator reads the velocity command in o^H (the paper's o^h carries it). False
    (ours) holds its first-layer weights on those entries at zero from the start of the run
    (training/controller_policy.py), so v* is the proprioception's alone and cannot run ahead of the
    robot after a command jump. Tried on MorAL+ (moral_plus_1ms_nocmd): it tracked worse."""

    action_smoothness_coef: float = 0.0
    """Weight of a temporal smoothness loss on the policy mean (ours, not the paper's; 0 = off, the
    paper's loss): coef x the mean, over consecutive steps of one episode in the rollout, of
    mean_j (mu_j(s_{t+1}) - mu_j(s_t))^2 in action units (CAPS' temporal term, Mysore et al. 2021,
    squared). Unlike the reward's action-smoothness terms, which price the executed actions and so
    mostly the exploration noise, it prices the mean's own step-to-step change and reaches it by its
    exact gradient (docs/training.md, the vibrating gait)."""

    critic_warmup_learning_rate: float = 1e-3
    """Adam learning rate of the critic-only updates of runner.critic_warmup_iterations (the actor does
    not move then, so the KL rule has nothing to measure); in (0, 1)."""

    def __post_init__(self):
        checks = {
            "gamma": (0 < self.gamma <= 1, "(0, 1]"), "lam": (0 <= self.lam <= 1, "[0, 1]"),
            "num_learning_epochs": (self.num_learning_epochs >= 1, ">= 1"),
            "num_mini_batches": (self.num_mini_batches >= 1, ">= 1"),
            "clip_param": (0 < self.clip_param < 1, "(0, 1)"),
            "value_loss_coef": (self.value_loss_coef >= 0, ">= 0"), "entropy_coef": (self.entropy_coef >= 0, ">= 0"),
            "learning_rate": (0 < self.learning_rate < 1, "(0, 1)"), "desired_kl": (self.desired_kl > 0, "> 0"),
            "min_learning_rate": (0 < self.min_learning_rate <= self.learning_rate, "(0, learning_rate]"),
            "max_learning_rate": (self.learning_rate <= self.max_learning_rate < 1, "[learning_rate, 1)"),
            "max_grad_norm": (self.max_grad_norm > 0, "> 0"), "estimator_beta": (0 <= self.estimator_beta <= 1, "[0, 1]"),
            "estimator_learning_rate": (0 < self.estimator_learning_rate < 1, "(0, 1)"),
            "action_smoothness_coef": (self.action_smoothness_coef >= 0, ">= 0"),
            "critic_warmup_learning_rate": (0 < self.critic_warmup_learning_rate < 1, "(0, 1)"),
        }
        for name, (ok, allowed) in checks.items():
            value = getattr(self, name)
            if not (ok and math.isfinite(float(value))):
                raise ValueError(f"ppo.{name}: must be {allowed}, got {value!r}")
        if self.schedule not in ("adaptive", "fixed"):
            raise ValueError(f"ppo.schedule: must be 'adaptive' or 'fixed', got {self.schedule!r}")
        if self.estimator_training not in ("separate", "joint"):
            raise ValueError(f"ppo.estimator_training: must be 'separate' or 'joint', got {self.estimator_training!r}")
        if type(self.estimator_reads_command) is not bool:  # as env.terminate_on_posture
            raise ValueError(f"ppo.estimator_reads_command: must be true or false, got {self.estimator_reads_command!r}")


class PPO:
    def __init__(self, policy, config: PPOConfig | None = None, seed: int = 0):
        self.policy = policy
        self.config = PPOConfig() if config is None else config
        self.learning_rate = self.config.learning_rate
        policy_mode = getattr(policy, "estimator_training", self.config.estimator_training)
        if policy_mode != self.config.estimator_training:
            raise ValueError(f"ppo.estimator_training is {self.config.estimator_training!r} but the policy's "
                             f"actor reads its estimates the {policy_mode!r} way")
        # 'separate': the estimator's parameters get their own optimiser at a fixed rate; the KL rule
        # below then only sets the actor-critic's.
        auxiliary = list(policy.auxiliary_parameters()) if self.config.estimator_training == "separate" else []
        ids = {id(p) for p in auxiliary}
        self._main_parameters = [p for p in self.policy.parameters() if id(p) not in ids]
        self._auxiliary_parameters = auxiliary
        self.optimizer = torch.optim.Adam(self._main_parameters, lr=self.learning_rate)
        self.estimator_optimizer = (torch.optim.Adam(auxiliary, lr=self.config.estimator_learning_rate)
                                    if auxiliary else None)
        self.generator = torch.Generator().manual_seed(int(seed))  # action noise and mini-batch order
        self.storage: RolloutStorage | None = None
        self._pending: dict | None = None

    def init_storage(self, num_steps: int, num_envs: int, observation_sizes: dict[str, int], action_size: int):
        self.storage = RolloutStorage(num_steps, num_envs, observation_sizes, action_size)

    # --- filling the storage ---------------------------------------------------------------------
    @torch.no_grad()
    def act(self, observations: dict[str, torch.Tensor]) -> torch.Tensor:
        """Sample actions for the current observations (and remember what the update needs)."""
        distribution = self.policy.distribution(observations)
        actions = distribution.mean + distribution.stddev * torch.randn(
            distribution.mean.shape, generator=self.generator)
        self._pending = {
            "observations": {k: v.clone() for k, v in observations.items()}, "actions": actions,
            "values": self.policy.value(observations), "log_probs": distribution.log_prob(actions).sum(-1),
            "action_mean": distribution.mean, "action_std": distribution.stddev.expand_as(distribution.mean)}
        return actions

    @torch.no_grad()
    def process_env_step(self, rewards, dones, timeouts=None, final_observations=None) -> None:
        """Record the step's outcome. At a time-out the value of the state the episode was cut in is
        bootstrapped into the reward (time limits are not failures): V(final_observations) if given,
        else the value of the observation the action was taken in (rsl_rl's approximation)."""
        p = self._pending
        if p is None:
            raise RuntimeError("process_env_step() without act()")
        rewards = torch.as_tensor(rewards, dtype=torch.float32).clone()
        dones = torch.as_tensor(dones, dtype=torch.float32)
        if timeouts is not None:
            timeouts = torch.as_tensor(timeouts, dtype=torch.float32)
            bootstrap = p["values"] if final_observations is None else self.policy.value(final_observations)
            rewards += self.config.gamma * bootstrap * timeouts
        self.storage.add(p["observations"], p["actions"], rewards, dones, p["values"], p["log_probs"],
                         p["action_mean"], p["action_std"])
        self.policy.update_normalizers(p["observations"])
        self._pending = None

    @torch.no_grad()
    def add_rollout(self, observations: dict[str, torch.Tensor], actions: torch.Tensor, rewards: torch.Tensor,
                    dones: torch.Tensor, timeout_bootstrap_observations: dict[str, torch.Tensor] | None = None,
                    timeout_index: torch.Tensor | None = None) -> None:
        """Fill the whole storage from a collected (T, N) rollout.

        ``timeout_index`` (M, 2) lists the (t, n) steps that ended in a time-out and
        ``timeout_bootstrap_observations`` the (M, ...) observations the episodes were cut
        in; gamma * V(those) is added to the rewards there.
        """
        s = self.storage
        T, N = actions.shape[:2]
        if (T, N) != (s.num_steps, s.num_envs):
            raise ValueError(f"rollout is {T} x {N}, the storage holds {s.num_steps} x {s.num_envs}")
        flat = {k: v.flatten(0, 1) for k, v in observations.items()}
        distribution = self.policy.distribution(flat)
        a = actions.flatten(0, 1)
        rewards = rewards.clone().float()
        if timeout_index is not None and len(timeout_index):
            values = self.policy.value(timeout_bootstrap_observations)
            rewards[timeout_index[:, 0], timeout_index[:, 1]] += self.config.gamma * values
        s.observations = {k: v.clone().float() for k, v in observations.items()}
        s.actions, s.rewards, s.dones = actions.clone().float(), rewards, dones.clone().float()
        s.values = self.policy.value(flat).reshape(T, N)
        s.log_probs = distribution.log_prob(a).sum(-1).reshape(T, N)
        s.action_mean = distribution.mean.reshape(T, N, -1)
        s.action_std = distribution.stddev.expand_as(distribution.mean).reshape(T, N, -1)
        s.step = T

    @torch.no_grad()
    def compute_returns(self, last_observations: dict[str, torch.Tensor]) -> None:
        self.storage.compute_returns(self.policy.value(last_observations), self.config.gamma, self.config.lam)

    # --- the update --------------------------------------------------------------------------------
    def update(self, critic_only: bool = False) -> dict[str, float]:
        """PPO epochs over the storage; returns the mean losses, KL and the learning rate; clears the storage.

        `critic_only`: fit the value function (and the estimator, whose loss is its own) without moving
        the actor: no surrogate or smoothness term in the loss, so the actor's parameters get no
        gradient, and no KL-driven learning-rate change (the KL stays about 0, which would otherwise
        raise the rate every mini-batch). A critic that starts fresh under a trained actor
        (runner.init_fresh_critic) first learns the actor's values this way, so its first, arbitrary
        advantages do not steer the actor (runner.critic_warmup_iterations). It steps at
        critic_warmup_learning_rate, on the unclipped value loss: the clip keeps values within
        clip_param of the rollout's per update, a trust region for a critic tracking a moving policy
        that would hold a fresh critic's values to 0.2 of their start per iteration."""
        c, s = self.config, self.storage
        for group in self.optimizer.param_groups:
            group["lr"] = c.critic_warmup_learning_rate if critic_only else self.learning_rate
        if not s.full:
            raise RuntimeError(f"update() with a storage holding {s.step} of {s.num_steps} steps")
        smooth = c.action_smoothness_coef > 0 and not critic_only
        sums = {"surrogate": 0.0, "value": 0.0, "entropy": 0.0, "estimator": 0.0, "kl": 0.0}
        if smooth:
            sums["action_smoothness"] = 0.0
        count = 0
        for batch in s.mini_batches(c.num_mini_batches, c.num_learning_epochs, self.generator, with_next=smooth):
            obs = {k[4:]: v for k, v in batch.items() if k.startswith("obs/")}
            distribution = self.policy.distribution(obs)
            mean, std = distribution.mean, distribution.stddev.expand_as(distribution.mean)
            with torch.no_grad():
                kl = _gaussian_kl(batch["action_mean"], batch["action_std"], mean, std).mean()
            if c.schedule == "adaptive" and not critic_only:
                # rsl_rl's rule: keep the policy change per update near desired_kl.
                if kl > 2.0 * c.desired_kl:
                    self.learning_rate = max(c.min_learning_rate, self.learning_rate / 1.5)
                elif 0.0 < kl < 0.5 * c.desired_kl:
                    self.learning_rate = min(c.max_learning_rate, self.learning_rate * 1.5)
                for group in self.optimizer.param_groups:
                    group["lr"] = self.learning_rate

            advantages = batch["advantages"]
            advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
            log_prob = distribution.log_prob(batch["actions"]).sum(-1)
            ratio = torch.exp(log_prob - batch["log_probs"])
            surrogate = -torch.min(ratio * advantages,
                                   ratio.clamp(1.0 - c.clip_param, 1.0 + c.clip_param) * advantages).mean()
            value = self.policy.value(obs)
            if c.use_clipped_value_loss and not critic_only:
                clipped = batch["values"] + (value - batch["values"]).clamp(-c.clip_param, c.clip_param)
                value_loss = torch.max((value - batch["returns"]).pow(2), (clipped - batch["returns"]).pow(2)).mean()
            else:
                value_loss = (value - batch["returns"]).pow(2).mean()
            entropy = distribution.entropy().sum(-1).mean()
            loss_pi = c.value_loss_coef * value_loss
            if not critic_only:
                loss_pi = loss_pi + surrogate - c.entropy_coef * entropy
            if smooth:
                smoothness = self._mean_smoothness(batch, mean)
                loss_pi = loss_pi + c.action_smoothness_coef * smoothness
                sums["action_smoothness"] += smoothness.item()
            auxiliary = self.policy.auxiliary_loss(obs)
            loss = loss_pi if auxiliary is None else c.estimator_beta * auxiliary + (1 - c.estimator_beta) * loss_pi

            self.optimizer.zero_grad()
            if self.estimator_optimizer is not None:
                self.estimator_optimizer.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(self._main_parameters, c.max_grad_norm)
            self.optimizer.step()
            if self.estimator_optimizer is not None:
                nn.utils.clip_grad_norm_(self._auxiliary_parameters, c.max_grad_norm)
                self.estimator_optimizer.step()

            sums["surrogate"] += surrogate.item()
            sums["value"] += value_loss.item()
            sums["entropy"] += entropy.item()
            sums["estimator"] += 0.0 if auxiliary is None else auxiliary.item()
            sums["kl"] += float(kl)
            count += 1
        s.clear()
        out = {f"loss/{k}" if k != "kl" else "policy/kl": v / count for k, v in sums.items()}
        out["policy/learning_rate"] = self.learning_rate
        return out

    def _mean_smoothness(self, batch: dict[str, torch.Tensor], mean: torch.Tensor) -> torch.Tensor:
        """Mean over the batch's valid (s_t, s_{t+1}) pairs of mean_j (mu_j(s_{t+1}) - mu_j(s_t))^2."""
        following = {k[9:]: v for k, v in batch.items() if k.startswith("next/obs/")}
        change = (self.policy.distribution(following).mean - mean).pow(2).mean(-1)
        valid = batch["next_valid"]
        return (change * valid).sum() / valid.sum().clamp(min=1.0)

    def state_dict(self) -> dict:
        state = {"optimizer": self.optimizer.state_dict(), "learning_rate": self.learning_rate,
                 "generator": self.generator.get_state()}
        if self.estimator_optimizer is not None:
            state["estimator_optimizer"] = self.estimator_optimizer.state_dict()
        return state

    def load_state_dict(self, state: dict) -> None:
        if ("estimator_optimizer" in state) != (self.estimator_optimizer is not None):
            saved = "separate" if "estimator_optimizer" in state else "joint"
            raise ValueError(f"ppo.estimator_training: the saved optimiser state is of a '{saved}' run, this run "
                             f"is '{self.config.estimator_training}'; resume with the run's own setting")
        self.optimizer.load_state_dict(state["optimizer"])
        if self.estimator_optimizer is not None:
            self.estimator_optimizer.load_state_dict(state["estimator_optimizer"])
        self.learning_rate = float(state["learning_rate"])
        for group in self.optimizer.param_groups:
            group["lr"] = self.learning_rate
        self.generator.set_state(state["generator"])


def _gaussian_kl(mean_old, std_old, mean_new, std_new) -> torch.Tensor:
    """KL(old || new) of diagonal Gaussians, summed over action dimensions."""
    return torch.sum(torch.log(std_new / std_old)
                     + (std_old.pow(2) + (mean_old - mean_new).pow(2)) / (2.0 * std_new.pow(2)) - 0.5, dim=-1)


class MlpActorCritic(nn.Module):
    """A plain Gaussian actor-critic on one observation (``obs['policy']``), for small tasks and tests."""

    def __init__(self, observation_size: int, action_size: int, hidden=(64, 64), action_std: float = 1.0,
                 seed: int = 0):
        super().__init__()
        torch_state = torch.random.get_rng_state()
        torch.manual_seed(seed)  # initialise from `seed`, then give the global RNG back untouched
        try:
            def mlp(out: int) -> nn.Sequential:
                layers, size = [], observation_size
                for h in hidden:
                    layers += [nn.Linear(size, h), nn.Tanh()]
                    size = h
                return nn.Sequential(*layers, nn.Linear(size, out))
            self.actor, self.critic = mlp(action_size), mlp(1)
        finally:
            torch.random.set_rng_state(torch_state)
        self.log_std = nn.Parameter(torch.full((action_size,), math.log(action_std)))

    def distribution(self, obs) -> torch.distributions.Normal:
        return torch.distributions.Normal(self.actor(obs["policy"]), self.log_std.exp())

    def value(self, obs) -> torch.Tensor:
        return self.critic(obs["policy"]).squeeze(-1)

    def auxiliary_loss(self, obs):
        return None

    def auxiliary_parameters(self):
        return []

    def update_normalizers(self, obs) -> None:
        pass
