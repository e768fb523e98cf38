"""The controller's torch networks, defined once for the LeafSystems and for PPO.

Sizes follow the paper (appendix "Hyperparameter choices for PPO") and
``systems/variants.py``:

- estimator: o^H (270) -> [512, 256, 64] -> v* (3) + o_m* (17)
- actor: o^a (185 PPAL, 77 blind) -> [512, 256, 128] -> action mean (12)
- critic: o^v (221 perceptive, 113 blind) -> [512, 256, 128] -> value (1)

All hidden layers use leaky ReLU. Each network reads its input through an
:class:`EmpiricalNormalizer` (running mean/variance, as rsl_rl does it). The
action distribution is a diagonal Gaussian around the actor mean with a std
that is fixed unless ``NetworkConfig.learn_action_std`` is set.

Initialisation is deterministic: :func:`make_networks` draws every weight from
``torch.Generator`` objects seeded from its ``seed`` (one independent stream per
network), so the same seed gives the same networks on any machine and the
global torch RNG is never touched.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from systems.variants import ACTION_SIZE, ESTIMATOR_OUTPUT_SIZE, HISTORY_OBS_SIZE, VELOCITY_SIZE
from systems.variants import variant as lookup_variant

ESTIMATOR_HIDDEN = (512, 256, 64)
ACTOR_HIDDEN = (512, 256, 128)
CRITIC_HIDDEN = (512, 256, 128)
LEAKY_RELU_SLOPE = 0.01  # torch's default negative slope
MIN_ACTION_STD = 0.01
"""Floor of a learned action std: the raw parameter is free and PPO can push it to 0 or below, where
the Gaussian is undefined (rsl_rl's ``init_noise_std`` parameter has the same failure)."""


@dataclass(frozen=True)
class NetworkConfig:
    """What about the networks is a choice rather than fixed by the paper."""

    action_std: float = 1.0
    """Initial (and, unless learned, fixed) std of every action dimension; rsl_rl's init_noise_std."""
    learn_action_std: bool = False
    """Make the action std a trainable parameter instead of a constant."""
    normalizer_epsilon: float = 1e-2
    """Added to the running std before dividing (rsl_rl's default)."""
    normalizer_clip: float | None = None
    """Clip normalised inputs to +-clip; None: no clipping."""


class MLP(nn.Module):
    """Linear layers with `activation` between them and none after the last."""

    def __init__(self, input_size: int, hidden_sizes, output_size: int, activation=nn.LeakyReLU,
                 generator: torch.Generator | None = None):
        super().__init__()
        self.sizes = (int(input_size), *(int(h) for h in hidden_sizes), int(output_size))
        layers: list[nn.Module] = []
        for i, (fan_in, fan_out) in enumerate(zip(self.sizes[:-1], self.sizes[1:])):
            # skip_init: torch's own init would consume the global RNG; we draw from `generator`.
            linear = torch.nn.utils.skip_init(nn.Linear, fan_in, fan_out)
            _init_linear(linear, generator)
            layers.append(linear)
            if i < len(self.sizes) - 2:
                layers.append(activation())
        self.layers = nn.Sequential(*layers)

    @property
    def input_size(self) -> int:
        return self.sizes[0]

    @property
    def output_size(self) -> int:
        return self.sizes[-1]

    def linear_layers(self) -> list[nn.Linear]:
        return [m for m in self.layers if isinstance(m, nn.Linear)]

    def activations(self) -> list[nn.Module]:
        return [m for m in self.layers if not isinstance(m, nn.Linear)]

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.layers(x)


def _init_linear(linear: nn.Linear, generator: torch.Generator | None) -> None:
    """torch's default nn.Linear init (U(+-1/sqrt(fan_in)) for weight and bias) from `generator`."""
    bound = 1.0 / math.sqrt(linear.in_features)
    with torch.no_grad():
        linear.weight.uniform_(-bound, bound, generator=generator)
        linear.bias.uniform_(-bound, bound, generator=generator)


def _leaky_relu():
    return nn.LeakyReLU(LEAKY_RELU_SLOPE)


class EmpiricalNormalizer(nn.Module):
    """Running mean/variance normaliser, as rsl_rl's ``EmpiricalNormalization``.

    ``update(x)`` folds a batch (N, size) into the statistics with the parallel
    (Chan et al.) formula, population variance, so after any sequence of batches
    ``mean``/``var`` equal numpy's over all rows seen. It does nothing in eval
    mode (``eval()`` freezes) or once ``until`` samples have been seen.
    ``forward(x)`` only normalises: ``(x - mean) / (std + epsilon)``, clipped to
    +-clip when a clip is set.
    """

    def __init__(self, size: int, epsilon: float = 1e-2, clip: float | None = None, until: int | None = None):
        super().__init__()
        self.size = int(size)
        self.epsilon = float(epsilon)
        self.clip = None if clip is None else float(clip)
        self.until = until
        self.register_buffer("mean", torch.zeros(self.size))
        self.register_buffer("var", torch.ones(self.size))
        self.register_buffer("std", torch.ones(self.size))
        self.register_buffer("count", torch.tensor(0, dtype=torch.long))

    @torch.no_grad()
    def update(self, x: torch.Tensor) -> None:
        if not self.training or (self.until is not None and int(self.count) >= self.until):
            return
        x = x.reshape(-1, self.size).to(self.mean.dtype)
        batch = x.shape[0]
        if batch == 0:
            return
        self.count += batch
        rate = batch / int(self.count)
        batch_mean = x.mean(dim=0)
        batch_var = x.var(dim=0, unbiased=False)
        delta = batch_mean - self.mean
        self.mean += rate * delta
        self.var += rate * (batch_var - self.var + delta * (batch_mean - self.mean))
        self.std.copy_(torch.sqrt(self.var))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        y = (x - self.mean) / (self.std + self.epsilon)
        if self.clip is not None:
            y = y.clamp(-self.clip, self.clip)
        return y


class Estimator(nn.Module):
    """o^H (270) -> [v* (3), o_m* (17)]."""

    def __init__(self, generator: torch.Generator | None = None):
        super().__init__()
        self.mlp = MLP(HISTORY_OBS_SIZE, ESTIMATOR_HIDDEN, ESTIMATOR_OUTPUT_SIZE, _leaky_relu, generator)

    def forward(self, history: torch.Tensor) -> torch.Tensor:
        return self.mlp(history)

    @staticmethod
    def split(output: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(velocity estimate v*, morphology estimate o_m*) of a forward() output."""
        return output[..., :VELOCITY_SIZE], output[..., VELOCITY_SIZE:]


class Actor(nn.Module):
    """Gaussian policy: mean = MLP(o^a), std a (by default non-trainable) 12-vector."""

    def __init__(self, input_size: int, action_std: float = 1.0, learn_action_std: bool = False,
                 generator: torch.Generator | None = None):
        super().__init__()
        if not action_std > 0:
            raise ValueError(f"action_std must be > 0, got {action_std}")
        self.mlp = MLP(input_size, ACTOR_HIDDEN, ACTION_SIZE, _leaky_relu, generator)
        # A Parameter either way, so a learned and a fixed std save and load alike.
        self.std = nn.Parameter(torch.full((ACTION_SIZE,), float(action_std)), requires_grad=learn_action_std)

    def forward(self, observation: torch.Tensor) -> torch.Tensor:
        """The action mean (what evaluation and deployment execute)."""
        return self.mlp(observation)

    def noise_std(self) -> torch.Tensor:
        """(12,) the std actually used: the parameter, floored at MIN_ACTION_STD."""
        return self.std.clamp(min=MIN_ACTION_STD)

    def distribution(self, observation: torch.Tensor) -> torch.distributions.Normal:
        mean = self.mlp(observation)
        return torch.distributions.Normal(mean, self.noise_std().expand_as(mean))


class Critic(nn.Module):
    """Value function: o^v -> V (1)."""

    def __init__(self, input_size: int, generator: torch.Generator | None = None):
        super().__init__()
        self.mlp = MLP(input_size, CRITIC_HIDDEN, 1, _leaky_relu, generator)

    def forward(self, observation: torch.Tensor) -> torch.Tensor:
        return self.mlp(observation)


class ActorCritic(nn.Module):
    """The actor and critic PPO optimises together."""

    def __init__(self, actor: Actor, critic: Critic):
        super().__init__()
        self.actor = actor
        self.critic = critic

    def act(self, actor_observation: torch.Tensor, generator: torch.Generator | None = None) -> torch.Tensor:
        """A sample mean + std * eps, eps ~ N(0, I) drawn from `generator`."""
        mean = self.actor(actor_observation)
        eps = torch.randn(mean.shape, generator=generator, dtype=mean.dtype, device=mean.device)
        return mean + self.actor.noise_std() * eps

    def log_prob(self, actor_observation: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        return self.actor.distribution(actor_observation).log_prob(action).sum(dim=-1)

    def entropy(self, actor_observation: torch.Tensor) -> torch.Tensor:
        return self.actor.distribution(actor_observation).entropy().sum(dim=-1)

    def evaluate(self, critic_observation: torch.Tensor) -> torch.Tensor:
        return self.critic(critic_observation)


class ControllerNetworks(nn.Module):
    """Estimator, actor, critic and the normalisers of their inputs, for one variant.

    Normalisers: ``estimator_normalizer`` (o^H), ``actor_normalizer`` (o^a),
    ``critic_normalizer`` (o^v). ``variant_name`` and ``config`` say how the
    networks were built (a checkpoint stores both).
    """

    def __init__(self, variant_name: str, estimator: Estimator, actor_critic: ActorCritic,
                 estimator_normalizer: EmpiricalNormalizer, actor_normalizer: EmpiricalNormalizer,
                 critic_normalizer: EmpiricalNormalizer, config: NetworkConfig):
        super().__init__()
        self.variant_name = variant_name
        self.config = config
        self.estimator = estimator
        self.actor_critic = actor_critic
        self.estimator_normalizer = estimator_normalizer
        self.actor_normalizer = actor_normalizer
        self.critic_normalizer = critic_normalizer

    @property
    def actor(self) -> Actor:
        return self.actor_critic.actor

    @property
    def critic(self) -> Critic:
        return self.actor_critic.critic

    def layer_sizes(self) -> dict[str, list[int]]:
        """Every layer size, input first and output last, per network."""
        return {"estimator": list(self.estimator.mlp.sizes), "actor": list(self.actor.mlp.sizes),
                "critic": list(self.critic.mlp.sizes)}

    @torch.no_grad()
    def estimate(self, history: torch.Tensor) -> torch.Tensor:
        """Normalised estimator forward pass: o^H -> [v*, o_m*]."""
        return self.estimator(self.estimator_normalizer(history))

    @torch.no_grad()
    def actor_mean(self, actor_observation: torch.Tensor) -> torch.Tensor:
        """Normalised actor forward pass: o^a -> action mean."""
        return self.actor(self.actor_normalizer(actor_observation))


def expected_layer_sizes(variant_name: str) -> dict[str, list[int]]:
    """The layer sizes `variant_name` implies (what :meth:`ControllerNetworks.layer_sizes` must equal)."""
    v = lookup_variant(variant_name)
    return {"estimator": [HISTORY_OBS_SIZE, *ESTIMATOR_HIDDEN, ESTIMATOR_OUTPUT_SIZE],
            "actor": [v.actor_obs_size, *ACTOR_HIDDEN, ACTION_SIZE],
            "critic": [v.critic_obs_size, *CRITIC_HIDDEN, 1]}


def _generator(seed: int, stream: int) -> torch.Generator:
    # Independent streams per network: resizing the critic must not change the actor's weights.
    state = np.random.SeedSequence([seed, stream]).generate_state(2, dtype=np.uint32)
    return torch.Generator().manual_seed(int(state[0]) << 32 | int(state[1]))


def make_networks(variant_name: str, seed: int, config: NetworkConfig = NetworkConfig()) -> ControllerNetworks:
    """Freshly initialised networks for `variant_name`, identical for identical (variant, seed, config)."""
    if not (isinstance(seed, (int, np.integer)) and seed >= 0):
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    v = lookup_variant(variant_name)
    seed = int(seed)

    def normalizer(size: int) -> EmpiricalNormalizer:
        return EmpiricalNormalizer(size, config.normalizer_epsilon, config.normalizer_clip)

    actor = Actor(v.actor_obs_size, config.action_std, config.learn_action_std, _generator(seed, 1))
    critic = Critic(v.critic_obs_size, _generator(seed, 2))
    return ControllerNetworks(
        v.name, Estimator(_generator(seed, 0)), ActorCritic(actor, critic),
        normalizer(HISTORY_OBS_SIZE), normalizer(v.actor_obs_size), normalizer(v.critic_obs_size), config)
