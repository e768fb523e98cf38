"""The tracking floor (training/evaluation/tracking_floor.py): the ideal tracker, its command streams against
the real VelocityCommandSource, its scaling, and `ppal tracking-floor`."""

import json

import numpy as np
import pytest

from diagrams.cli import main
from systems.velocity_command_source import CommandRanges, VelocityCommandSource
from training.evaluation.protocols import segment_seed
from training.evaluation.tracking_floor import command_stream, ideal_tracking, sample_times, tracking_floor


def test_sample_times_are_the_monitors_checks():
    t = sample_times(20.0, 0.02)
    assert len(t) == 1000 and t[0] == pytest.approx(0.02) and t[-1] == pytest.approx(20.0)
    assert np.allclose(sample_times(0.05, 0.02), [0.02, 0.04, 0.05])  # the last check clipped to the segment


def test_ideal_tracker_ramps_at_its_limit_then_holds():
    t = sample_times(1.0, 0.1)
    v = ideal_tracking(t, np.full((len(t), 1), 1.0), acceleration=2.0)[:, 0]
    assert np.allclose(v, np.minimum(2.0 * t, 1.0))
    # Planar: the straight line to the command, the norm of the step bounded by the limit.
    c = np.tile([3.0, 4.0], (len(t), 1))
    v2 = ideal_tracking(t, c, acceleration=10.0)
    assert np.allclose(v2[0], [0.6, 0.8]) and np.allclose(v2[-1], [3.0, 4.0])
    assert np.allclose(v2[4], [3.0, 4.0]) and not np.allclose(v2[3], [3.0, 4.0])  # 5 m at 10 m/s^2: 0.5 s
    with pytest.raises(ValueError, match="acceleration"):
        ideal_tracking(t, c, acceleration=0.0)


def test_command_stream_is_what_the_command_source_outputs_at_each_check():
    """The draws and their timing, a command change at exactly 4 s included, against the LeafSystem the
    segments simulate (a check at t reads the command of the interval that ends at t)."""
    from pydrake.systems.analysis import Simulator

    ranges = CommandRanges(range_fraction=0.8, resample_period=4.0)
    seed = segment_seed(0, 3)
    source = VelocityCommandSource(ranges, seed)
    simulator = Simulator(source)
    context = simulator.get_mutable_context()
    simulator.Initialize()
    times = sample_times(9.0, 0.02)
    observed = []
    for t in times:
        simulator.AdvanceTo(t)
        observed.append(source.get_output_port(0).Eval(context).copy())
    expected = command_stream(ranges, seed, times)
    assert np.array_equal(np.array(observed), expected)
    assert len({tuple(c) for c in expected.tolist()}) == 3  # intervals 0-4, 4-8, 8-9 s


def test_floor_vanishes_for_an_instant_tracker_and_scales_as_one_over_root_acceleration():
    ranges = CommandRanges(range_fraction=0.8)
    seeds = [segment_seed(0, j) for j in range(4)]
    assert tracking_floor(ranges, seeds, 1e6, 1e6)["v_x"] == pytest.approx(0.0, abs=1e-12)
    slow, fast = tracking_floor(ranges, seeds, 1.0, 2.0), tracking_floor(ranges, seeds, 4.0, 8.0)
    # A ramp of height D at acceleration a costs D^3 / (3 a) of squared error: RMSE ~ a^-1/2, less the few
    # per cent the 0.02 s sampling takes off the short ramps (each sample is taken at a ramp step's end).
    for name in ("v_x", "v_y", "planar", "v_yaw"):
        assert slow[name] / fast[name] == pytest.approx(2.0, rel=0.1), name
    # One component alone can spend the whole limit, the planar tracker shares it: planar^2 >= v_x^2 + v_y^2.
    assert fast["planar"] ** 2 >= fast["v_x"] ** 2 + fast["v_y"] ** 2 - 1e-12
    assert "v_yaw" not in tracking_floor(ranges, seeds, 4.0) and fast["samples"] == 4 * 1000


def test_cli_prints_the_floors_and_refuses_bad_limits(capsys):
    assert main(["tracking-floor", "--range-fraction", "0.8", "--segments", "3", "--accel", "3,6",
                 "--yaw-accel", "10", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["segments"] == 3 and [f["acceleration"] for f in result["floors"]] == [3.0, 6.0]
    assert result["floors"][0]["v_x"] > result["floors"][1]["v_x"] > 0
    assert result["floors"][0]["yaw_acceleration"] == 10.0
    assert main(["tracking-floor", "--segments", "2", "--json"]) == 0  # default: friction 0.7 x g
    assert json.loads(capsys.readouterr().out)["floors"][0]["acceleration"] == pytest.approx(0.7 * 9.81)
    assert main(["tracking-floor", "--accel", "-1"]) == 2
    assert "--accel" in capsys.readouterr().err
    assert main(["tracking-floor", "--accel", "1,2", "--yaw-accel", "1,2,3"]) == 2
    assert "--yaw-accel" in capsys.readouterr().err
    assert main(["tracking-floor", "--range-fraction", "1.5"]) == 2
    assert "range_fraction" in capsys.readouterr().err
