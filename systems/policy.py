"""The actor as a Drake system: a discrete, zero-order-hold policy at the control rate."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import EventStatus, LeafSystem

from models.morphology import NUM_JOINTS
from systems.checkpoint import INFERENCE_DTYPE, NumpyMLP, NumpyNormalizer
from systems.networks import ControllerNetworks
from systems.variants import (
    ACTION_SCALE,
    ACTION_SIZE,
    DESCRIPTOR_SIZE,
    HEIGHTMAP_SIZE,
    PROPRIO_OBS_SIZE,
    VELOCITY_SIZE,
    Variant,
)
from systems.variants import variant as lookup_variant

_MAX_EXACT_INTEGER = 2**53  # the seed and counter live in float64 state: integers stay exact below this


def check_noise_correlation(rho, field: str = "noise_correlation") -> float:
    """`rho` as a float in [0, 1), or a ValueError naming `field`."""
    if isinstance(rho, bool) or not isinstance(rho, (int, float)) or not (0 <= rho < 1):
        raise ValueError(f"{field}: must be a number in [0, 1) (0 = white noise), got {rho!r}")
    return float(rho)


def correlated_noise(white: np.ndarray, previous: np.ndarray, counter, rho: float) -> np.ndarray:
    """The exploration noise of one control update: eps_t = rho eps_{t-1} + sqrt(1 - rho^2) xi_t.

    A first-order autoregressive (Ornstein-Uhlenbeck) process in the normalised action, each sample
    N(0, 1) like the white noise ``white`` = xi_t it is built from, with correlation rho**k between
    updates k apart (correlation time -dt / ln rho: 95 ms at rho 0.9 and 100 Hz). The first update of an
    episode (``counter`` 0) draws from the stationary law, eps_0 = xi_0. rho = 0 returns ``white``
    itself, so white-noise rollouts are unchanged bit for bit. Works on one (A,) sample or on (N, A)
    rows with an (N,) ``counter``.
    """
    if rho == 0.0:
        return white
    fresh = np.asarray(counter) == 0
    if np.ndim(white) == 2:
        fresh = fresh[:, None]
    return np.where(fresh, white, rho * previous + np.sqrt(1.0 - rho * rho) * white)


def actor_observation_layout(variant_name: str) -> dict[str, slice]:
    """Where each part of o^a sits, in order: v*, o^h, q^n, [Hn (ppal only)], o_m*."""
    sizes = [("velocity_estimate", VELOCITY_SIZE), ("observation", PROPRIO_OBS_SIZE), ("nominal_q", NUM_JOINTS)]
    if lookup_variant(variant_name).actor_heightmap:
        sizes.append(("heightmap_noisy", HEIGHTMAP_SIZE))
    sizes.append(("morphology_estimate", DESCRIPTOR_SIZE))
    layout, start = {}, 0
    for name, size in sizes:
        layout[name] = slice(start, start + size)
        start += size
    return layout


class Policy(LeafSystem):
    """The actor: every control period, o^a -> action a -> q_des = q^n + 0.6 a.

    A periodic discrete update (offset 0, period ``control_period``) reads the
    inputs, builds o^a = [v*, o^h, q^n, Hn (ppal only), o_m*], normalises it,
    runs the actor MLP and stores q_des, a and the raw o^a in discrete state.
    The outputs are those state groups, so the system has no direct
    feedthrough and holds each command for one period, as a robot's
    controller does. Initial state: q_des = q^n, a = 0, o^a = 0.

    Deterministic mode (evaluation, deployment) executes the actor mean.
    Stochastic mode (rollouts) executes a = mean + std * eps, where eps is built
    from xi ~ ``numpy.random.default_rng([seed, counter])``: the seed and an update
    counter are a discrete state group, so the noise is a pure function of the
    Context, a fresh or reset Context replays the same actions, and
    :meth:`set_seed` gives each episode its own stream. (SeedSequence hashing of
    [seed, counter] gives independent streams for neighbouring counters; it costs
    about 9 us per update.) The counter advances in both modes. With
    ``noise_correlation`` 0 (rsl_rl's white Gaussian noise) eps = xi; with rho in
    (0, 1) eps follows :func:`correlated_noise`, whose previous sample is a
    discrete state group too, so exploration perturbs the gait for tens of
    milliseconds at a time instead of one control period.

    The weights are a numeric parameter of the Context (an abstract parameter
    holding a numpy copy of the normaliser, MLP and action std), initialised
    from ``networks`` at construction. :meth:`SetWeights` loads new weights into
    one Context, so a rollout worker refreshes its policy every PPO iteration
    without rebuilding the Diagram, and two Contexts of one Diagram may run
    different weights.

    .. pydrake_system::

        name: Policy
        input_ports:
        - velocity_estimate
        - observation
        - morphology_estimate
        - heightmap_noisy (ppal only)
        output_ports:
        - joint_position_command
        - action
        - actor_observation

    - ``velocity_estimate`` (3): v* from the estimator.
    - ``observation`` (45): the current o^h.
    - ``morphology_estimate`` (17): o_m* from the estimator.
    - ``heightmap_noisy`` (108): the noisy scan Hn; declared for ``ppal`` only.
    - ``joint_position_command`` (12): q_des, in JOINT_NAMES order.
    - ``action`` (12): the action a last executed.
    - ``actor_observation`` (185 ppal, 77 blind): the unnormalised o^a it was computed from.
    """

    def __init__(self, networks: ControllerNetworks, variant: str | Variant, nominal_q, control_period: float = 0.01,
                 stochastic: bool = False, seed: int = 0, noise_correlation: float = 0.0):
        super().__init__()
        self._variant = variant if isinstance(variant, Variant) else lookup_variant(variant)
        if networks.variant_name != self._variant.name:
            raise ValueError(f"networks are for variant {networks.variant_name!r} but the Policy is for "
                             f"{self._variant.name!r}; actor input {networks.actor.mlp.input_size} vs "
                             f"{self._variant.actor_obs_size}")
        self._nominal_q = np.array(nominal_q, dtype=float).reshape(-1)
        if self._nominal_q.shape != (NUM_JOINTS,):
            raise ValueError(f"nominal_q must have {NUM_JOINTS} entries, got {self._nominal_q.size}")
        if not control_period > 0:
            raise ValueError(f"control_period must be > 0, got {control_period}")
        _check_seed(seed)
        self._stochastic = bool(stochastic)
        self._rho = check_noise_correlation(noise_correlation)
        obs_size = self._variant.actor_obs_size
        self._weights_index = self.DeclareAbstractParameter(AbstractValue.Make(ActorWeights.from_networks(networks)))

        self._velocity_port = self.DeclareVectorInputPort("velocity_estimate", VELOCITY_SIZE)
        self._observation_port = self.DeclareVectorInputPort("observation", PROPRIO_OBS_SIZE)
        self._morphology_port = self.DeclareVectorInputPort("morphology_estimate", DESCRIPTOR_SIZE)
        self._heightmap_port = (self.DeclareVectorInputPort("heightmap_noisy", HEIGHTMAP_SIZE)
                                if self._variant.actor_heightmap else None)

        self._q_des_index = self.DeclareDiscreteState(self._nominal_q)
        self._action_index = self.DeclareDiscreteState(ACTION_SIZE)
        self._observation_index = self.DeclareDiscreteState(obs_size)
        self._rng_index = self.DeclareDiscreteState(np.array([float(seed), 0.0]))  # [seed, counter]
        # eps of the last update, only where the noise has a memory: a deterministic or white-noise
        # Policy keeps the state it always had (what the analysis and the deployment see).
        self._noise_index = (self.DeclareDiscreteState(ACTION_SIZE) if self._stochastic and self._rho > 0
                             else None)
        self.DeclarePeriodicDiscreteUpdateEvent(control_period, 0.0, self.DoPolicyUpdate)

        self.DeclareStateOutputPort("joint_position_command", self._q_des_index)
        self.DeclareStateOutputPort("action", self._action_index)
        self.DeclareStateOutputPort("actor_observation", self._observation_index)

    @property
    def stochastic(self) -> bool:
        return self._stochastic

    @property
    def noise_correlation(self) -> float:
        """rho of the exploration noise (0: white)."""
        return self._rho

    def SetWeights(self, context, networks: ControllerNetworks) -> None:
        """Load the actor weights, normaliser and std of `networks` into `context`."""
        if networks.variant_name != self._variant.name:
            raise ValueError(f"networks are for variant {networks.variant_name!r}, this Policy runs "
                             f"{self._variant.name!r}")
        context.get_mutable_abstract_parameter(self._weights_index).set_value(ActorWeights.from_networks(networks))

    def GetWeights(self, context) -> ActorWeights:
        return context.get_abstract_parameter(self._weights_index).get_value()

    def set_seed(self, context, seed: int) -> None:
        """Start a new noise stream in `context`: seed `seed`, counter 0."""
        _check_seed(seed)
        context.SetDiscreteState(self._rng_index, np.array([float(seed), 0.0]))
        if self._noise_index is not None:
            context.SetDiscreteState(self._noise_index, np.zeros(ACTION_SIZE))

    def ActorObservation(self, context) -> np.ndarray:
        """o^a from the inputs now (what the next update would use)."""
        parts = [self._velocity_port.Eval(context), self._observation_port.Eval(context), self._nominal_q]
        if self._heightmap_port is not None:
            parts.append(self._heightmap_port.Eval(context))
        parts.append(self._morphology_port.Eval(context))
        return np.concatenate(parts)

    def DoPolicyUpdate(self, context, discrete_state) -> EventStatus:
        observation = self.ActorObservation(context)
        weights = self.GetWeights(context)
        action = weights.mlp(weights.normalize(observation)).astype(np.float64)
        seed, counter = (int(x) for x in context.get_discrete_state(self._rng_index).value())
        if self._stochastic:
            eps = np.random.default_rng([seed, counter]).standard_normal(ACTION_SIZE)
            if self._noise_index is not None:
                previous = context.get_discrete_state(self._noise_index).value()
                eps = correlated_noise(eps, previous, counter, self._rho)
                discrete_state.get_mutable_vector(self._noise_index).SetFromVector(eps)
            action = action + weights.std * eps
        discrete_state.get_mutable_vector(self._q_des_index).SetFromVector(
            self._nominal_q + ACTION_SCALE * action)
        discrete_state.get_mutable_vector(self._action_index).SetFromVector(action)
        discrete_state.get_mutable_vector(self._observation_index).SetFromVector(observation)
        discrete_state.get_mutable_vector(self._rng_index).SetFromVector([float(seed), float(counter + 1)])
        return EventStatus.Succeeded()


class ActorWeights:
    """What the Policy needs of the networks, as numpy: normaliser, actor MLP (float32) and action std."""

    def __init__(self, normalize: NumpyNormalizer, mlp: NumpyMLP, std: np.ndarray):
        self.normalize, self.mlp, self.std = normalize, mlp, std

    @classmethod
    def from_networks(cls, networks: ControllerNetworks) -> ActorWeights:
        return cls(NumpyNormalizer.from_torch(networks.actor_normalizer),
                   NumpyMLP.from_torch(networks.actor.mlp, INFERENCE_DTYPE),
                   networks.actor.noise_std().detach().cpu().numpy().astype(float))


def _check_seed(seed) -> None:
    if not (isinstance(seed, (int, np.integer)) and 0 <= seed < _MAX_EXACT_INTEGER):
        raise ValueError(f"seed must be an integer in [0, 2**53), got {seed!r}")
