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


# Table parameters that are counts: drawn (and walked by the curricula) as continuous values,
# rounded to the nearest integer when a config is built from a parameter vector.
INTEGER_PARAMETERS = {"stairs": ("num_steps",), "hilly": ("num_samples",)}
# Hill noise seeds are kept below 2^31 - 1 (the range sample_terrain_config draws from).
SEED_MODULUS = 2**31 - 1


def terrain_parameter_names(kind: str) -> tuple[str, ...]:
    """The curriculum dimensions of `kind`: its table parameters in table order."""
    _check_kind(kind)
    return tuple(TABLE[kind])


def terrain_parameter_bounds(kind: str) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) of the table parameters of `kind` over the whole table range (SR = 1)."""
    _check_kind(kind)
    rows = TABLE[kind].values()
    return np.array([r.lo for r in rows]), np.array([r.hi for r in rows])


def terrain_parameter_vector(kind: str, config) -> np.ndarray:
    """The table parameters of `config` as a vector in table order (layout fields and seed left out)."""
    _check_kind(kind)
    if not isinstance(config, CONFIG_TYPES[kind]):
        raise ValueError(f"config: expected a {CONFIG_TYPES[kind].__name__} for terrain kind {kind!r}, "
                         f"got {type(config).__name__}")
    return np.array([float(getattr(config, name)) for name in TABLE[kind]])


def draw_terrain_parameter_vector(kind: str, sr: float, rng: np.random.Generator) -> np.ndarray:
    """A table-parameter vector of `kind` drawn uniformly in the SR intervals (draw_values' order)."""
    _check_kind(kind)
    return np.array(list(draw_values(kind, sr, rng).values()))


def terrain_config_from_vector(kind: str, vector, seed: int | None = None, **layout):
    """A config of `kind` from a table-parameter vector (terrain_parameter_vector's inverse).

    Count parameters (INTEGER_PARAMETERS) are rounded. The hill noise `seed` is not a
    curriculum dimension: callers pass one that is stable per configuration (the terrain
    curriculum passes the configuration id); None keeps the config default (0). It is
    ignored for the other kinds. `layout` sets non-table fields (e.g. representation).
    Out-of-range values raise the config's ValueError naming the parameter.
    """
    _check_kind(kind)
    names = TABLE[kind]
    v = np.asarray(vector, dtype=float)
    if v.shape != (len(names),):
        raise ValueError(f"vector: {kind} terrain expects {len(names)} values ({', '.join(names)}), "
                         f"got shape {v.shape}")
    values = {name: float(x) for name, x in zip(names, v)}
    for name in INTEGER_PARAMETERS.get(kind, ()):
        values[name] = float(round(values[name]))
    if kind == "hilly" and seed is not None:
        values["seed"] = int(seed) % SEED_MODULUS
    return CONFIG_TYPES[kind](**values, **layout)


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
