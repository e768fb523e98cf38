"""Scripted velocity commands (the demo of `ppal simulate`) as a Drake TrajectorySource in the closed loop."""

from __future__ import annotations

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from diagrams.closed_loop import make_closed_loop
from diagrams.command_schedule import (DEMO_SCHEDULE, CommandPhase, CommandSchedule, load_schedule,
                                       make_schedule_source)
from diagrams.tracking import TrackingRecorder
from models.reference_robots import reference_robot
from systems.networks import make_networks


def test_schedule_source_holds_each_command_for_its_phase_and_the_last_after_the_end():
    source = make_schedule_source(DEMO_SCHEDULE)
    context = source.CreateDefaultContext()
    for t in (0.0, 0.99, 1.0, 4.99, 5.0, 9.3, 13.0, 15.99, 16.0, 30.0):
        context.SetTime(t)
        assert np.array_equal(source.get_output_port().Eval(context), DEMO_SCHEDULE.command_at(t)), t
    assert [p.name for p in DEMO_SCHEDULE.phases] == ["stand", "forward", "lateral", "turn", "stop"]
    assert DEMO_SCHEDULE.seconds == pytest.approx(16.0)
    # Inside 80 % of the training ranges (1.0 m/s, 0.75 m/s, 1.5 rad/s).
    assert np.all(np.abs([p.command for p in DEMO_SCHEDULE.phases]) <= 0.8 * np.array([1.0, 0.75, 1.5]))


def test_closed_loop_follows_the_schedule_and_the_recorder_splits_by_phase():
    schedule = CommandSchedule(phases=[CommandPhase(name="stand", seconds=0.2, command=[0, 0, 0]),
                                       CommandPhase(name="forward", seconds=0.3, command=[0.5, 0, 0])])
    m = reference_robot("a1")
    loop = make_closed_loop(m, make_networks("moral_plus", 0), "moral_plus", command_schedule=schedule)
    context = loop.diagram.CreateDefaultContext()
    loop.set_initial_state(context)  # nothing to seed: a schedule is a function of time
    simulator = Simulator(loop.diagram, context)
    recorder = TrackingRecorder(loop.diagram)
    for t in np.arange(0.05, 0.5 + 1e-9, 0.05):
        simulator.AdvanceTo(t)
        recorder.accumulate(context)
    times, commands, _ = recorder.arrays()
    # A phase starts at its start time (the zero-order hold's value at a break is the new one).
    assert np.allclose(commands[times < 0.2 - 1e-9], 0.0) and np.allclose(commands[times > 0.2 - 1e-9],
                                                                          [0.5, 0, 0])
    summary = recorder.summary(schedule)
    assert [p["name"] for p in summary["phases"]] == ["stand", "forward"]
    assert [p["samples"] for p in summary["phases"]] == [3, 7] and summary["samples"] == 10
    # RMSE of v_x over the forward phase is computed against its 0.5 m/s command.
    _, c, v = recorder.arrays()
    forward = times > 0.2 - 1e-9
    assert summary["phases"][1]["rmse_v_x"] == pytest.approx(float(np.sqrt(np.mean((0.5 - v[forward, 0]) ** 2))))
    with pytest.raises(ValueError, match="either command_ranges or a command schedule"):
        from systems.velocity_command_source import CommandRanges
        make_closed_loop(m, make_networks("moral_plus", 0), "moral_plus", command_ranges=CommandRanges(),
                         command_schedule=schedule)


@pytest.mark.parametrize("text, message", [
    ("phases: []", "phases: a command schedule needs at least one phase"),
    ("phases:\n  - {name: go, seconds: 0, command: [0, 0, 0]}", r"phases\[0\].seconds: must be a finite number"),
    ("phases:\n  - {name: go, seconds: 1, command: [0, 0]}", r"phases\[0\].command: must be 3 finite numbers"),
    ("phases:\n  - {name: '', seconds: 1, command: [0, 0, 0]}", r"phases\[0\].name: must be a non-empty string"),
    ("phases:\n  - {name: go, seconds: 1, speed: 2}", "speed"),
])
def test_bad_schedules_name_the_field(tmp_path, text, message):
    path = tmp_path / "commands.yaml"
    path.write_text(text)
    with pytest.raises(ValueError, match=message):
        load_schedule(path)


def test_a_yaml_schedule_loads(tmp_path):
    path = tmp_path / "commands.yaml"
    path.write_text("phases:\n  - {name: walk, seconds: 2.5, command: [0.4, 0.1, -0.2]}\n")
    schedule = load_schedule(path)
    assert schedule.seconds == 2.5 and schedule.phases[0].command == [0.4, 0.1, -0.2]
