"""The controller networks seen by PPO: the estimator in the actor's loop, and its regression loss.

Observations of a rollout (all unnormalised, as the LeafSystems produced them):

- ``actor``: o^a the Policy executed, [v*, o^h, q^n, (Hn), o_m*] (systems/policy.py);
- ``critic``: o^v, [v, o^h, q^n, o_m, contacts, mu, foot z, k_PD, (H)] (systems/privileged_observation.py);
- ``history``: o^H, the estimator's input.

Two ways to train the estimator (``ppo.estimator_training``):

- ``separate`` (the default): the actor reads o^a as stored, with the v* and o_m* the
  rollout executed, so no policy gradient reaches the estimator; the auxiliary loss
  alone trains it, with its own optimiser (training/ppo.py).
- ``joint``: during the update the v* and o_m* slices of o^a are recomputed by the
  current estimator from o^H, so the policy loss trains the estimator too; at the
  first epoch they equal what the worker executed (same weights), so the PPO ratio
  starts at 1.

The auxiliary loss is MSE(v, v*) + MSE(o_m, o_m*) with the targets read from o^v.

``ppo.estimator_reads_command`` false (ours; the paper's o^h carries the command) holds the
estimator's first-layer weights on the command entries of o^H at zero
(:func:`stop_estimator_reading_command`), so v* and o_m* are functions of the proprioception alone.
Why: trained on rollouts where v mostly follows the command, an estimator that reads it leans on it
(dv*_x/dcmd_x about 0.6 for the shipped MorAL+ on A1), and after a command jump its v* runs ahead of
v (65 % of the jump after 0.05 s against v's 31 %), so the actor sees a third of the error it has to
close (docs/training.md, "The estimator reads the command", where a stage with it tracked worse).
"""

from __future__ import annotations

import torch
from torch import nn

from systems.networks import ControllerNetworks
from systems.observation_history import OBS_COMMAND
from systems.policy import actor_observation_layout
from systems.variants import DESCRIPTOR_SIZE, HISTORY_LENGTH, PROPRIO_OBS_SIZE, VELOCITY_SIZE

NUM_JOINTS = 12
# Where the estimator's targets sit in o^v: v (3), o^h (45), q^n (12), o_m (17), ...
CRITIC_VELOCITY = slice(0, VELOCITY_SIZE)
CRITIC_DESCRIPTOR_START = VELOCITY_SIZE + PROPRIO_OBS_SIZE + NUM_JOINTS
CRITIC_DESCRIPTOR = slice(CRITIC_DESCRIPTOR_START, CRITIC_DESCRIPTOR_START + DESCRIPTOR_SIZE)
# The entries of o^H (newest frame first) that hold the velocity command: 3 per frame.
HISTORY_COMMAND_COLUMNS = [frame * PROPRIO_OBS_SIZE + c for frame in range(HISTORY_LENGTH)
                           for c in range(OBS_COMMAND.start, OBS_COMMAND.stop)]


def stop_estimator_reading_command(networks: ControllerNetworks) -> None:
    """Zero the estimator's first-layer weights on HISTORY_COMMAND_COLUMNS and, once per weight tensor,
    mask their gradients, so no optimiser moves them again (Adam moves a weight whose gradient has
    always been 0 by exactly 0). Call it after loading weights into `networks`; it is idempotent."""
    weight = networks.estimator.mlp.linear_layers()[0].weight
    with torch.no_grad():
        weight[:, HISTORY_COMMAND_COLUMNS] = 0.0
    if not getattr(weight, "command_gradient_masked", False):
        mask = torch.ones_like(weight)
        mask[:, HISTORY_COMMAND_COLUMNS] = 0.0
        weight.register_hook(lambda grad: grad * mask.to(grad.device))
        weight.command_gradient_masked = True


def with_estimates(actor_obs: torch.Tensor, estimate: torch.Tensor, variant: str) -> torch.Tensor:
    """o^a with its v* and o_m* slices replaced by `estimate` ([v*, o_m*], the estimator's output);
    differentiable in `estimate`."""
    layout = actor_observation_layout(variant)
    out = actor_obs.clone()
    out[:, layout["velocity_estimate"]] = estimate[:, :VELOCITY_SIZE]
    out[:, layout["morphology_estimate"]] = estimate[:, VELOCITY_SIZE:]
    return out


class ControllerPolicy(nn.Module):
    def __init__(self, networks: ControllerNetworks, estimator_training: str = "separate"):
        super().__init__()
        if estimator_training not in ("separate", "joint"):
            raise ValueError(f"estimator_training: must be 'separate' or 'joint', got {estimator_training!r}")
        self.networks = networks
        self.estimator_training = estimator_training

    def _estimate(self, obs) -> torch.Tensor:
        n = self.networks
        return n.estimator(n.estimator_normalizer(obs["history"]))

    def distribution(self, obs) -> torch.distributions.Normal:
        n = self.networks
        actor_input = obs["actor"] if self.estimator_training == "separate" else with_estimates(
            obs["actor"], self._estimate(obs), n.variant_name)
        mean = n.actor(n.actor_normalizer(actor_input))
        return torch.distributions.Normal(mean, n.actor.noise_std().expand_as(mean))

    def value(self, obs) -> torch.Tensor:
        n = self.networks
        return n.critic(n.critic_normalizer(obs["critic"])).squeeze(-1)

    def auxiliary_loss(self, obs) -> torch.Tensor:
        estimate = self._estimate(obs)
        critic = obs["critic"]
        return (nn.functional.mse_loss(estimate[:, :VELOCITY_SIZE], critic[:, CRITIC_VELOCITY])
                + nn.functional.mse_loss(estimate[:, VELOCITY_SIZE:], critic[:, CRITIC_DESCRIPTOR]))

    def auxiliary_parameters(self):
        return self.networks.estimator.parameters()

    def update_normalizers(self, obs) -> None:
        n = self.networks
        n.estimator_normalizer.update(obs["history"])
        n.actor_normalizer.update(obs["actor"])
        n.critic_normalizer.update(obs["critic"])

    def parameters(self, recurse: bool = True):
        # Normalisers hold buffers, not parameters: the optimiser sees estimator, actor and critic.
        return self.networks.parameters(recurse)
