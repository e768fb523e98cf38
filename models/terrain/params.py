"""Terrain configuration parameters: the paper's table, the SR rule, validation, draws.

Every family config is a kw_only dataclass of plain floats (YAML-describable,
``pydrake.common.yaml.yaml_load_typed`` compatible). ``TABLE`` pins each
parameter's sampling range and nominal value exactly as the paper's terrain
table gives them.

Sampling-range rule (SR in (0, 1]): a parameter with range [lo, hi] and
nominal value nom is drawn uniformly from

    [nom - SR * (nom - lo),  nom + SR * (hi - nom)]

i.e. SR shrinks the range towards the nominal value from both sides by the
same fraction. SR = 1 is the whole table range; SR = 0.1 is the easy start of
the curriculum (nominal values are the easy ends of most ranges, e.g. a 1 cm
slope or stair height, so small SR means small features).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ParamRange:
    """One row of the paper's terrain table: U(lo, hi) with a nominal value."""

    lo: float
    hi: float
    nominal: float

    def interval(self, sr: float) -> tuple[float, float]:
        """The sub-range that sampling range `sr` allows (see the module docstring)."""
        check_sr(sr)
        return (self.nominal - sr * (self.nominal - self.lo), self.nominal + sr * (self.hi - self.nominal))


def check_sr(sr: float) -> None:
    if not (isinstance(sr, (int, float)) and math.isfinite(sr) and 0.0 < sr <= 1.0):
        raise ValueError(f"sr: sampling range must be a finite number in (0, 1], got {sr!r}")


# The paper's table "Parameter ranges and nominal values for terrain configurations".
TABLE: dict[str, dict[str, ParamRange]] = {
    "slope": {
        "step_size": ParamRange(0.10, 1.00, 0.40),
        "max_height": ParamRange(0.01, 0.30, 0.01),
        "plateau_steps": ParamRange(0.00, 10.00, 1.00),
        "friction": ParamRange(0.10, 1.50, 0.70),
    },
    "stairs": {
        "step_size": ParamRange(0.01, 0.50, 0.10),
        "max_height": ParamRange(0.01, 1.50, 0.01),
        "num_steps": ParamRange(1.00, 20.00, 1.00),
        "friction": ParamRange(0.10, 1.50, 0.70),
    },
    "hilly": {
        "octaves": ParamRange(0.00, 5.00, 1.00),
        "lacunarity": ParamRange(1.00, 5.00, 2.00),
        "gain": ParamRange(0.10, 1.00, 0.45),
        "z_scale": ParamRange(0.01, 0.75, 0.15),
        "friction": ParamRange(0.10, 1.50, 0.70),
        "num_samples": ParamRange(50.0, 100.0, 50.0),
    },
    "flat": {
        # The table has no flat row; flat ground shares the families' friction row.
        "friction": ParamRange(0.10, 1.50, 0.70),
    },
}


def validate_params(kind: str, config) -> None:
    """Raise ValueError naming the first table parameter of `config` that is non-finite or out of range."""
    for name, rng in TABLE[kind].items():
        value = getattr(config, name)
        ok = isinstance(value, (int, float)) and math.isfinite(value) and rng.lo <= value <= rng.hi
        if not ok:
            raise ValueError(f"{kind} terrain {name}: must be a finite number in [{rng.lo:g}, {rng.hi:g}], got {value!r}")


def nominal_values(kind: str) -> dict[str, float]:
    return {name: r.nominal for name, r in TABLE[kind].items()}


def draw_values(kind: str, sr: float, rng: np.random.Generator) -> dict[str, float]:
    """Uniform draws of every table parameter of `kind` within the SR interval, in table order."""
    out = {}
    for name, r in TABLE[kind].items():
        lo, hi = r.interval(sr)
        out[name] = float(rng.uniform(lo, hi))
    return out


def sample_config(cls, kind: str, sr: float, rng: np.random.Generator, **fixed):
    """A `cls` config with the table parameters drawn for `sr`; `fixed` sets non-table fields."""
    return cls(**draw_values(kind, sr, rng), **fixed)


def config_to_dict(config) -> dict:
    return dataclasses.asdict(config)
