"""The estimator network as a Drake system: o^H -> velocity v* and morphology o_m* estimates."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from systems.checkpoint import INFERENCE_DTYPE, NumpyMLP, NumpyNormalizer
from systems.networks import ControllerNetworks
from systems.variants import DESCRIPTOR_SIZE, ESTIMATOR_OUTPUT_SIZE, HISTORY_OBS_SIZE, VELOCITY_SIZE


class Estimator(LeafSystem):
    """Normalised estimator MLP [512, 256, 64] on the observation history.

    Direct feedthrough, no state: both outputs are slices of one network
    evaluation, held in a cache entry so evaluating both ports runs the
    network once per input or weight change. The weights are an abstract
    parameter of the Context (numpy normaliser + float32 MLP), initialised from
    ``networks`` at construction; :meth:`SetWeights` loads new ones.

    .. pydrake_system::

        name: Estimator
        input_ports:
        - observation_history
        output_ports:
        - velocity_estimate
        - morphology_estimate

    - ``observation_history`` (270): o^H, six o^h (45) at 0.01 s spacing.
    - ``velocity_estimate`` (3): v*, base linear velocity in the base frame.
    - ``morphology_estimate`` (17): o_m*, the morphology descriptor estimate.
    """

    def __init__(self, networks: ControllerNetworks):
        super().__init__()
        self._weights_index = self.DeclareAbstractParameter(
            AbstractValue.Make(EstimatorWeights.from_networks(networks)))
        self._history_port = self.DeclareVectorInputPort("observation_history", HISTORY_OBS_SIZE)
        self._estimate_cache = self.DeclareCacheEntry(
            description="estimator network output [v*, o_m*]",
            value_producer=ValueProducer(
                allocate=lambda: AbstractValue.Make(np.zeros(ESTIMATOR_OUTPUT_SIZE)),
                calc=self.CalcEstimate),
            prerequisites_of_calc={self._history_port.ticket(), self.all_parameters_ticket()})
        self.DeclareVectorOutputPort("velocity_estimate", VELOCITY_SIZE, self.CalcVelocityEstimate,
                                     prerequisites_of_calc={self._estimate_cache.ticket()})
        self.DeclareVectorOutputPort("morphology_estimate", DESCRIPTOR_SIZE, self.CalcMorphologyEstimate,
                                     prerequisites_of_calc={self._estimate_cache.ticket()})

    def SetWeights(self, context, networks: ControllerNetworks) -> None:
        """Load the estimator weights and normaliser of `networks` into `context`."""
        context.get_mutable_abstract_parameter(self._weights_index).set_value(
            EstimatorWeights.from_networks(networks))

    def CalcEstimate(self, context, cache_value) -> None:
        history = self._history_port.Eval(context)
        weights = context.get_abstract_parameter(self._weights_index).get_value()
        estimate = weights.mlp(weights.normalize(history)).astype(np.float64)
        cache_value.set_value(estimate)

    def _estimate(self, context) -> np.ndarray:
        return self._estimate_cache.Eval(context)

    def CalcVelocityEstimate(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._estimate(context)[:VELOCITY_SIZE])

    def CalcMorphologyEstimate(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._estimate(context)[VELOCITY_SIZE:])


class EstimatorWeights:
    """The estimator's normaliser and MLP (float32) as numpy."""

    def __init__(self, normalize: NumpyNormalizer, mlp: NumpyMLP):
        self.normalize, self.mlp = normalize, mlp

    @classmethod
    def from_networks(cls, networks: ControllerNetworks) -> "EstimatorWeights":
        return cls(NumpyNormalizer.from_torch(networks.estimator_normalizer),
                   NumpyMLP.from_torch(networks.estimator.mlp, INFERENCE_DTYPE))
