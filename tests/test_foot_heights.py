"""diagrams/foot_heights.py's swing statistics on hand-made samples."""

import numpy as np
import pytest

from diagrams.foot_heights import swing_stats


def test_swing_stats_counts_complete_swings_with_their_duration_and_apex():
    n, period = 100, 0.01
    contacts = np.ones((n, 4), bool)
    heights = np.zeros((n, 4))
    # LF: two swings of 0.2 s (20 samples), apexes 5 and 7 cm.
    for start, apex in ((10, 0.05), (50, 0.07)):
        contacts[start:start + 20, 0] = False
        heights[start:start + 20, 0] = apex * np.sin(np.linspace(0.1, np.pi - 0.1, 20))
    # RF: ten 20 ms taps, 1 cm high.
    for start in range(5, 95, 9):
        contacts[start:start + 2, 1] = False
        heights[start:start + 2, 1] = 0.01
    # LH: in the air from the first sample (cut by the start) and again at the end (cut by the end).
    contacts[:5, 2] = contacts[90:, 2] = False
    out = swing_stats(heights, contacts, period)
    assert out["sample_period"] == period
    assert out["per_second"] == pytest.approx([2.0, 10.0, 0.0, 0.0])
    assert out["median_duration"][:2] == pytest.approx([0.2, 0.02])
    assert out["median_apex"][0] == pytest.approx(0.06, abs=1e-3)  # median of ~0.05 and ~0.07
    assert out["max_apex"][0] == pytest.approx(0.07, abs=1e-3) and out["max_apex"][1] == pytest.approx(0.01)
    assert out["median_duration"][2:] == [None, None] and out["median_apex"][3] is None


def test_swing_stats_of_no_samples():
    out = swing_stats(np.zeros((0, 4)), np.zeros((0, 4), bool), 0.0)
    assert out["per_second"] == [None] * 4 and out["max_apex"] == [None] * 4


def test_the_recorders_monitor_samples_every_period_and_leaves_the_simulation_as_it_was():
    """A drop onto the ground: the monitor samples at the control ticks (not at the spawn pose) and
    the state the simulator reaches is bit for bit the one it reaches without it."""
    from pydrake.systems.analysis import Simulator

    from diagrams.foot_heights import FootHeightRecorder
    from diagrams.simulation import SimulationConfig, make_simulation_diagram
    from diagrams.standing import standing_joint_targets
    from models.reference_robots import reference_robot

    morphology = reference_robot("a1")
    states = []
    for monitored in (False, True):
        sim = make_simulation_diagram(morphology, SimulationConfig())
        context = sim.diagram.CreateDefaultContext()
        sim.set_spawn_state(context)
        sim.diagram.GetInputPort("joint_position_command").FixValue(context, standing_joint_targets(morphology))
        simulator = Simulator(sim.diagram, context)
        feet = FootHeightRecorder(sim.diagram, sim)
        if monitored:
            simulator.set_monitor(feet.monitor(0.01))
        simulator.Initialize()
        simulator.AdvanceTo(0.3)
        states.append(sim.diagram.GetOutputPort("robot_state").Eval(context).copy())
    np.testing.assert_array_equal(states[0], states[1])
    assert np.allclose(feet.times, np.arange(1, 31) * 0.01)
    summary = feet.summary()
    assert summary["samples"] == 30 and summary["swings"]["sample_period"] == pytest.approx(0.01)
