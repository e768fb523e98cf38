"""A curriculum on the reward's penalty terms: k_c of Hwangbo et al. 2019 / Lee et al. 2020.

The paper trains with its reward weights from the first iteration. On our budget
(a few million samples, not billions) a policy under the full penalties settles
in the "stand still, feet planted" optimum: every motion that could become a gait
costs joint-position, smoothness, slip and air-time penalties before it earns
any tracking reward. The ANYmal work this line of research builds on scales the
cost terms by a factor k_c that starts small and grows towards 1 with the
iteration, ``k_{i+1} = k_i ** exponent``; here every term except the tracking
terms (lin_vel, ang_vel, and our lin_vel_error and lin_vel_fine) is multiplied by k_c when the per-step total is formed
(:func:`systems.reward_terms.total_reward`). The termination penalty is not scaled.

``initial_penalty_scale: 1.0`` (the default) is the paper: no curriculum. The
schedule is a pure function of the iteration, so a resumed run continues it.
"""

import math
from dataclasses import dataclass


@dataclass(kw_only=True)
class PenaltyCurriculumConfig:
    """k_c(i) = initial_penalty_scale ** (exponent ** i) for iteration i = 0, 1, ..."""

    initial_penalty_scale: float = 1.0
    """k_c at iteration 0, in (0, 1]; 1 turns the curriculum off (the paper's weights throughout)."""
    exponent: float = 0.997
    """Per-iteration exponent, in (0, 1]: k_c reaches 0.9 from 0.3 after about 800 iterations at 0.997."""

    def __post_init__(self):
        for name in ("initial_penalty_scale", "exponent"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and 0 < v <= 1):
                raise ValueError(f"penalty_curriculum.{name}: must be in (0, 1], got {v!r}")

    def scale(self, iteration: int) -> float:
        """k_c at `iteration` (>= 0)."""
        if iteration < 0:
            raise ValueError(f"iteration: must be >= 0, got {iteration}")
        return float(self.initial_penalty_scale ** (self.exponent ** iteration))
