"""Scripted velocity commands: a sequence of named phases, each a constant (v_x, v_y, omega_z) held for some seconds.

The demo of ``ppal simulate`` drives a robot through :data:`DEMO_SCHEDULE`
(stand, forward, lateral, turn, stop). A schedule becomes Drake's own
``TrajectorySource`` of a zero-order-hold ``PiecewisePolynomial``
(:func:`make_schedule_source`), so the closed loop needs no extra LeafSystem and
the command is a pure function of time (nothing to seed, nothing in the Context).

A YAML schedule (``ppal simulate --commands FILE``) is read with
``yaml_load_typed``; every phase needs ``name``, ``seconds`` and ``command``::

    phases:
      - {name: stand, seconds: 1.0, command: [0.0, 0.0, 0.0]}
      - {name: forward, seconds: 4.0, command: [0.6, 0.0, 0.0]}
"""

# No `from __future__ import annotations`: yaml_load_typed reads the field types.

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_load_typed
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial


@dataclass(kw_only=True)
class CommandPhase:
    """One constant command."""

    name: str = ""
    """What the phase shows (forward, lateral, turn, stop, ...); non-empty."""
    seconds: float = 1.0
    """How long the command is held, s (> 0)."""
    command: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    """(v_x m/s, v_y m/s, omega_z rad/s) in the base frame."""

    def validate(self, where: str = "phase") -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"{where}.name: must be a non-empty string, got {self.name!r}")
        if isinstance(self.seconds, bool) or not isinstance(self.seconds, (int, float)) or not (
                math.isfinite(self.seconds) and self.seconds > 0):
            raise ValueError(f"{where}.seconds: must be a finite number in (0, inf), got {self.seconds!r}")
        c = list(self.command)
        if len(c) != 3 or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                                  for v in c):
            raise ValueError(f"{where}.command: must be 3 finite numbers (v_x, v_y, omega_z), got {self.command!r}")


@dataclass(kw_only=True)
class CommandSchedule:
    """Phases in order; the last command is held after the schedule ends."""

    phases: list[CommandPhase] = field(default_factory=list)

    # No __post_init__ check: yaml_load_typed builds the default (empty) schedule first and fills it
    # in afterwards. load_schedule and make_schedule_source call validate().

    def validate(self) -> None:
        if not self.phases:
            raise ValueError("phases: a command schedule needs at least one phase")
        for i, phase in enumerate(self.phases):
            phase.validate(f"phases[{i}]")

    @property
    def seconds(self) -> float:
        return float(sum(p.seconds for p in self.phases))

    def starts(self) -> np.ndarray:
        """(P,) start time of every phase, s."""
        return np.concatenate([[0.0], np.cumsum([p.seconds for p in self.phases])[:-1]])

    def command_at(self, t: float) -> np.ndarray:
        """The command in effect at time t (the last one after the end)."""
        index = int(np.searchsorted(self.starts(), t, side="right")) - 1
        return np.asarray(self.phases[max(index, 0)].command, float)

    def phase_index(self, times: np.ndarray) -> np.ndarray:
        """(N,) index of the phase each time falls in (times after the end belong to the last phase)."""
        return np.clip(np.searchsorted(self.starts(), np.asarray(times, float), side="right") - 1,
                       0, len(self.phases) - 1)


DEMO_SCHEDULE = CommandSchedule(phases=[
    CommandPhase(name="stand", seconds=1.0, command=[0.0, 0.0, 0.0]),
    CommandPhase(name="forward", seconds=4.0, command=[0.6, 0.0, 0.0]),
    CommandPhase(name="lateral", seconds=4.0, command=[0.0, 0.4, 0.0]),
    CommandPhase(name="turn", seconds=4.0, command=[0.0, 0.0, 1.0]),
    CommandPhase(name="stop", seconds=3.0, command=[0.0, 0.0, 0.0]),
])
"""The default demo: 16 s, every command inside 80 % of the training ranges (1.0 m/s, 0.75 m/s,
1.5 rad/s) so a controller is shown on what it was trained for."""


def load_schedule(path) -> CommandSchedule:
    """A CommandSchedule from YAML; errors name the field."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"--commands: no such file {path}")
    try:
        schedule = yaml_load_typed(schema=CommandSchedule, filename=str(path))
    except RuntimeError as error:
        raise ValueError(f"--commands {path}: {error}") from None
    schedule.validate()  # yaml_load_typed fills fields after construction
    return schedule


def make_schedule_source(schedule: CommandSchedule) -> TrajectorySource:
    """A TrajectorySource whose 3-vector output is the schedule's command at the context time."""
    schedule.validate()
    starts = list(schedule.starts()) + [schedule.seconds]
    values = np.array([p.command for p in schedule.phases] + [schedule.phases[-1].command], float).T
    trajectory = PiecewisePolynomial.ZeroOrderHold(starts, values)
    # Past the end a ZeroOrderHold holds its last sample, which repeats the last phase's command.
    return TrajectorySource(trajectory)
