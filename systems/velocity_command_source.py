"""VelocityCommandSource: the base velocity command (v_x, v_y, omega_z), resampled periodically.

Commands are uniform in [-r v_x_max, r v_x_max] x [-r v_y_max, r v_y_max] x
[-r w_max, r w_max] (the paper: 1.0 m/s, 0.75 m/s, 1.5 rad/s; r = range_fraction,
0.8 in the robustness sweeps); with probability `zero_fraction` the command is
exactly zero (standing still must be learned too), and with probability `turn_fraction` (ours, 0
by default) a turn in place: the linear part zero, the yaw rate uniform as before. Uniform draws
make turns in place rare (|v| < 0.1 m/s in about 2 % of them at 80 % of the ranges), and a policy
can then learn to turn only while walking; legged_gym gets such turns by zeroing linear commands
under 0.2 m/s. A new command is drawn at
initialisation and every `resample_period` (4 s). Draw k uses
``numpy.random.default_rng([seed, k])``: seed and k live in the Context, so a
Context reset replays the same commands and `SetSeed` re-seeds an episode.
"""


from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import LeafSystem


@dataclass(kw_only=True)
class CommandRanges:
    """Training command ranges (the paper's), and the sampling of zero commands."""

    v_x_max: float = 1.0
    """|v_x| limit, m/s."""
    v_y_max: float = 0.75
    """|v_y| limit, m/s."""
    omega_z_max: float = 1.5
    """|omega_z| limit, rad/s."""
    range_fraction: float = 1.0
    """Fraction of the ranges used, in (0, 1] (0.8 for the robustness sweeps)."""
    zero_fraction: float = 0.1
    """Probability of a zero command, in [0, 1]."""
    turn_fraction: float = 0.0
    """Probability of a turn in place (zero linear command, yaw rate uniform over its range), in
    [0, 1 - zero_fraction]; ours, 0 (the paper's uniform commands) by default."""
    resample_period: float = 4.0
    """Seconds between commands (> 0)."""
    first_change_random: bool = False
    """Ours, for training: each episode's first command change comes at a seeded uniform draw over the
    control ticks in (0, resample_period] (:func:`first_change_time`), the later ones every resample_period
    after it, so environments that start together do not change their commands together and a batch is
    not locked to the phase of the changes (legged_gym starts its environments at random episode lengths
    for the same reason). False (the paper's, and every evaluation's): the first change at resample_period."""

    def __post_init__(self):
        for name in ("v_x_max", "v_y_max", "omega_z_max", "resample_period"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(f"{name}: must be a finite number > 0, got {v!r}")
        if not (0 < self.range_fraction <= 1):
            raise ValueError(f"range_fraction: must be in (0, 1], got {self.range_fraction!r}")
        if not (0 <= self.zero_fraction <= 1):
            raise ValueError(f"zero_fraction: must be in [0, 1], got {self.zero_fraction!r}")
        if not (0 <= self.turn_fraction <= 1 - self.zero_fraction):
            raise ValueError(f"turn_fraction: must be in [0, 1 - zero_fraction] = [0, {1 - self.zero_fraction:g}], "
                             f"got {self.turn_fraction!r}")

    @property
    def limits(self) -> np.ndarray:
        return self.range_fraction * np.array([self.v_x_max, self.v_y_max, self.omega_z_max])


def _check_tick(tick) -> None:
    if tick is None or not (np.isfinite(tick) and tick > 0):
        raise ValueError(f"tick: first_change_random needs the control period, a finite number > 0, got {tick!r}")


def first_change_time(ranges: CommandRanges, seed: int, tick: float) -> float:
    """Time of the first command change of the episode seeded by `seed`, s from its start: resample_period,
    or with ``first_change_random`` j * tick for j uniform in 1..round(resample_period / tick) (the changes
    stay on the control ticks), drawn from ``numpy.random.default_rng([seed, 2])``."""
    if not ranges.first_change_random:
        return float(ranges.resample_period)
    _check_tick(tick)
    ticks = max(1, round(ranges.resample_period / tick))
    return float(np.random.default_rng([int(seed), 2]).integers(1, ticks + 1) * tick)


def draw_command(ranges: CommandRanges, seed: int, k: int) -> np.ndarray:
    """Command number `k` of the stream seeded by `seed`."""
    rng = np.random.default_rng([int(seed), int(k)])
    kind = rng.uniform()  # one draw picks zero / turn in place / uniform, so turn_fraction 0 replays old streams
    if kind < ranges.zero_fraction:
        return np.zeros(3)
    command = rng.uniform(-ranges.limits, ranges.limits)
    if kind < ranges.zero_fraction + ranges.turn_fraction:
        command[:2] = 0.0
    return command


class VelocityCommandSource(LeafSystem):
    """Seeded, periodically resampled velocity commands.

    .. pydrake_system::

        name: VelocityCommandSource
        output_ports:
        - velocity_command

    State: the command (3), the draw counter and the seed (2), the time of the next change (1).
    With ``ranges.first_change_random`` the changes are checked at every control tick (`tick`, s), as
    the first one's time depends on the episode's seed; otherwise a periodic event every resample_period.
    """

    def __init__(self, ranges: CommandRanges | None = None, seed: int = 0, tick: float | None = None):
        super().__init__()
        self._ranges = CommandRanges() if ranges is None else ranges
        if self._ranges.first_change_random:
            _check_tick(tick)
        self._tick = tick
        self._command = self.DeclareDiscreteState(3)
        self._stream = self.DeclareDiscreteState(np.array([float(seed), 0.0]))  # seed, next draw index
        self._next_change = self.DeclareDiscreteState(1)
        self.DeclareInitializationDiscreteUpdateEvent(self.DoStartStream)
        if self._ranges.first_change_random:
            self.DeclarePeriodicDiscreteUpdateEvent(tick, tick, self.DoCheckChange)
        else:
            self.DeclarePeriodicDiscreteUpdateEvent(self._ranges.resample_period, self._ranges.resample_period,
                                                    self.DoDrawCommand)
        self.DeclareStateOutputPort("velocity_command", self._command)

    @property
    def ranges(self) -> CommandRanges:
        return self._ranges

    def SetSeed(self, context, seed: int) -> None:
        """Restart the command stream of this episode from `seed`."""
        context.get_mutable_discrete_state(self._stream).SetFromVector([float(seed), 0.0])

    def DoStartStream(self, context, discrete_state):
        """The episode's first draw and, with first_change_random, when the next one comes (the periodic
        event keeps the fixed period otherwise)."""
        self.DoDrawCommand(context, discrete_state)
        if self._ranges.first_change_random:
            seed = context.get_discrete_state(self._stream).get_value()[0]
            first = first_change_time(self._ranges, int(seed), self._tick)
            discrete_state.get_mutable_vector(self._next_change).SetFromVector([context.get_time() + first])

    def DoCheckChange(self, context, discrete_state):
        next_change = context.get_discrete_state(self._next_change).get_value()[0]
        if context.get_time() >= next_change - 1e-9:
            self.DoDrawCommand(context, discrete_state)
            discrete_state.get_mutable_vector(self._next_change).SetFromVector(
                [next_change + self._ranges.resample_period])

    def DoDrawCommand(self, context, discrete_state):
        seed, k = context.get_discrete_state(self._stream).get_value()
        discrete_state.get_mutable_vector(self._command).SetFromVector(draw_command(self._ranges, seed, k))
        discrete_state.get_mutable_vector(self._stream).SetFromVector([seed, k + 1])
