"""Making terrains by kind: configs drawn for a sampling range, and the kind lottery."""


from dataclasses import dataclass

import numpy as np

from models.terrain.base import FlatTerrain, Terrain
from models.terrain.hilly import HillyConfig, HillyTerrain
from models.terrain.params import TABLE, draw_values, validate_params
from models.terrain.slope import SlopeConfig, SlopeTerrain
from models.terrain.stairs import StairsConfig, StairsTerrain

TERRAIN_KINDS = ("flat", "slope", "stairs", "hilly")
# The paper: flat ground 10 %, every other family 30 %.
KIND_PROBABILITIES = {"flat": 0.1, "slope": 0.3, "stairs": 0.3, "hilly": 0.3}


@dataclass(kw_only=True)
class FlatConfig:
    """Flat ground at z = 0."""

    friction: float = 0.70
    """Coulomb friction; shares the families' friction row U(0.10, 1.50), nominal 0.70."""

    def __post_init__(self):
        validate_params("flat", self)


CONFIG_TYPES = {"flat": FlatConfig, "slope": SlopeConfig, "stairs": StairsConfig, "hilly": HillyConfig}


def _check_kind(kind: str) -> None:
    if kind not in TERRAIN_KINDS:
        raise ValueError(f"terrain kind: must be one of {TERRAIN_KINDS}, got {kind!r}")


def sample_terrain_config(kind: str, sr: float, rng: np.random.Generator):
    """A config of `kind` with every table parameter drawn uniformly in its SR interval.

    Hill noise seeds come from the same generator, so one seed fixes everything.
    """
    _check_kind(kind)
    values = draw_values(kind, sr, rng)
    if kind == "hilly":
        values["seed"] = int(rng.integers(0, 2**31 - 1))
    return CONFIG_TYPES[kind](**values)


def terrain_from_config(kind: str, config) -> Terrain:
    _check_kind(kind)
    if kind == "flat":
        return FlatTerrain(0.0, config.friction)
    return {"slope": SlopeTerrain, "stairs": StairsTerrain, "hilly": HillyTerrain}[kind](config)


def make_terrain(kind: str, sr: float = 0.1, seed: int = 0) -> Terrain:
    """A terrain of `kind` with parameters drawn for sampling range `sr` from `seed`."""
    _check_kind(kind)
    return terrain_from_config(kind, sample_terrain_config(kind, sr, np.random.default_rng(seed)))


def sample_terrain_kind(rng: np.random.Generator) -> str:
    """Flat with probability 0.1, slope / stairs / hilly 0.3 each."""
    kinds = list(KIND_PROBABILITIES)
    return kinds[int(rng.choice(len(kinds), p=[KIND_PROBABILITIES[k] for k in kinds]))]


assert set(TABLE) == set(TERRAIN_KINDS)
