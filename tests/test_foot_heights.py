"""diagrams/foot_heights.py's swing statistics on hand-made samples."""

import numpy as np
import pytest

from diagrams.foot_heights import HIGH_FREQUENCY_HZ, swing_stats, target_stats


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


def test_target_stats_tell_a_gait_from_a_vibration():
    period, n = 0.01, 400  # 4 s at the control rate: 0.25 Hz bins
    t = np.arange(n) * period
    q = np.zeros((n, 12))
    q[:, 0:3] = 0.3 * np.sin(2 * np.pi * 3.0 * t)[:, None]  # LF: a 3 Hz stride
    q[:, 3:6] = 0.2 * np.sin(2 * np.pi * 19.0 * t)[:, None] + 0.05 * np.sin(2 * np.pi * 2.0 * t)[:, None]  # RF
    q[:, 6:9] = 0.1  # LH: held
    q[:, 9] = np.where(np.arange(n) % 2 == 0, 0.1, -0.1)  # RH hip: flips every update (50 Hz)
    out = target_stats(q, period)
    assert out["high_frequency_hz"] == HIGH_FREQUENCY_HZ
    assert out["dominant_hz"][:2] == pytest.approx([3.0, 19.0]) and out["dominant_hz"][3] == pytest.approx(50.0)
    assert out["fraction_above_hz"][0] < 1e-3 and out["fraction_above_hz"][1] == pytest.approx(0.2**2 / (0.2**2 + 0.05**2), abs=1e-3)
    assert out["fraction_above_hz"][3] == pytest.approx(1.0)
    assert out["dominant_hz"][2] is None and out["fraction_above_hz"][2] is None and out["rms_change"][2] == 0.0
    # rms change: a sine of amplitude A at f sampled every dt changes by about A 2 pi f dt / sqrt(2) rms
    assert out["rms_change"][0] == pytest.approx(0.3 * 2 * np.pi * 3.0 * period / np.sqrt(2), rel=0.01)
    assert out["rms_change"][3] == pytest.approx(np.sqrt(0.2**2 / 3), rel=0.01)  # one joint of three flips by 0.2
    short = target_stats(q[:3], period)
    assert short["dominant_hz"] == [None] * 4 and short["rms_change"][0] is not None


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
