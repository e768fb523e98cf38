"""The performance-based sampling-range rule (paper eq. "sr")."""

import math
from dataclasses import dataclass

from training.curriculum.particle_filter import _check_number

# ---------------------------------------------------------------------------- sampling range


@dataclass(kw_only=True)
class SamplingRangeConfig:
    """Performance-based sampling range (paper eq. "sr"; defaults: the paper's terrain values)."""

    initial: float = 0.1
    """SR_0."""
    step: float = 0.01
    """Change of SR per update."""
    minimum: float = 0.1
    """Lowest SR, in (0, 1]."""
    maximum: float = 1.0
    """Highest SR, in (0, 1]."""
    high: float = 0.7
    """Tr_high^lin: SR grows when the mean Tr_lin is above it."""
    low: float = 0.55
    """Tr_low^lin: SR shrinks when the mean Tr_lin is below it."""

    def __post_init__(self):
        _check_number("minimum", self.minimum, 0.0, 1.0, lo_open=True)
        _check_number("maximum", self.maximum, self.minimum, 1.0)
        _check_number("initial", self.initial, self.minimum, self.maximum)
        _check_number("step", self.step, 0.0, 1.0)
        _check_number("high", self.high, 0.0, 1.0)
        _check_number("low", self.low, 0.0, self.high)


class SamplingRangeCurriculum:
    """SR_{t+1} = SR_t + step if Tr_mean > high, - step if Tr_mean < low, else SR_t; clipped."""

    def __init__(self, config: SamplingRangeConfig | None = None):
        self.config = SamplingRangeConfig() if config is None else config
        self._sr = float(self.config.initial)

    @property
    def sr(self) -> float:
        return self._sr

    def update(self, tr_lin_mean: float) -> float:
        """The new SR; a NaN mean (no data) leaves it unchanged."""
        c = self.config
        if tr_lin_mean is None or not math.isfinite(tr_lin_mean):
            return self._sr
        if tr_lin_mean > c.high:
            sr = self._sr + c.step
        elif tr_lin_mean < c.low:
            sr = self._sr - c.step
        else:
            return self._sr
        # Rounding keeps repeated +-0.01 steps on the decimal grid (0.1 + 0.01 is 0.11000000000000001).
        self._sr = round(min(max(sr, c.minimum), c.maximum), 10)
        return self._sr

    def state_dict(self) -> dict:
        return {"sr": self._sr}

    def load_state_dict(self, state: dict) -> None:
        sr = float(state["sr"])
        _check_number("state sr", sr, self.config.minimum, self.config.maximum)
        self._sr = sr
