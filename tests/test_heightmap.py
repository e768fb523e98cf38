"""The heightmap scan grid and the HeightmapSensor system."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import InitializeParams, Simulator
from pydrake.systems.framework import BasicVector, DiagramBuilder, LeafSystem

from models.heightmap_grid import scan_grid, scan_grid_for
from models.kinematics import foot_positions
from models.reference_robots import reference_robot
from models.terrain import FlatTerrain, SlopeConfig, SlopeTerrain, Terrain
from systems.heightmap_sensor import HeightmapSensor, HeightmapSensorConfig

# ---------------------------------------------------------------- the grid

HAND_FEET = np.array([[0.35, 0.15], [0.35, -0.15], [-0.25, 0.15], [-0.15, -0.05]])


def test_grid_worked_by_hand():
    g = scan_grid(HAND_FEET)
    # x: box [-0.25, 0.35] + 0.5 pad -> 1.6 / 11 = 0.1455 -> 0.15; centroid x = 0.075 (box centre 0.05).
    # y: box [-0.15, 0.15] + 0.5 pad -> 1.3 / 8 = 0.1625 -> 0.16; centroid y = 0.025.
    xs = 0.075 - 5.5 * 0.15 + 0.15 * np.arange(12)
    ys = 0.025 - 4 * 0.16 + 0.16 * np.arange(9)
    assert g.shape == (108, 2)
    assert g[:, 0].reshape(12, 9) == pytest.approx(np.repeat(xs[:, None], 9, axis=1))
    assert g[:, 1].reshape(12, 9) == pytest.approx(np.repeat(ys[None, :], 12, axis=0))
    assert g[1] == pytest.approx([xs[0], ys[1]]) and g[9] == pytest.approx([xs[1], ys[0]])  # x-major
    assert g.mean(axis=0) == pytest.approx(HAND_FEET.mean(axis=0))


def test_grid_spacing_has_a_two_cm_floor():
    g = scan_grid(np.zeros((4, 2)), pad_x=0.05, pad_y=0.05)  # 0.1 / 11 -> 0.01 and 0.1 / 8 -> 0.01
    assert np.diff(np.unique(g[:, 0])) == pytest.approx(np.full(11, 0.02))
    assert np.diff(np.unique(g[:, 1])) == pytest.approx(np.full(8, 0.02))


def test_grid_rounds_half_up_to_the_centimetre():
    feet = np.array([[0.0, 0.0], [0.375, 0.0], [0.0, 0.0], [0.0, 0.0]])  # x extent 1.375 / 11 = 0.125
    g = scan_grid(feet)
    assert np.diff(np.unique(g[:, 0]))[0] == pytest.approx(0.13)


@pytest.mark.parametrize("robot", ["a1", "aliengo", "anymal_b", "anymal_c", "laikago"])
def test_reference_grids_are_quantised_and_centred(robot):
    m = reference_robot(robot)
    g = scan_grid_for(m)
    assert np.array_equal(g, scan_grid(foot_positions(m)[:, :2]))
    for axis, count in ((0, 12), (1, 9)):
        step = np.diff(np.unique(np.round(g[:, axis], 9)))
        assert len(step) == count - 1 and np.allclose(step, step[0])
        assert step[0] >= 0.02 and abs(step[0] / 0.01 - round(step[0] / 0.01)) < 1e-9
    assert g.mean(axis=0) == pytest.approx(foot_positions(m)[:, :2].mean(axis=0))


# ---------------------------------------------------------------- the sensor


class StepTerrain(Terrain):
    """A single 0.1 m step up at x > 0.2."""

    name = "step"

    def height(self, xy):
        return np.where(np.asarray(xy)[:, 0] > 0.2, 0.1, 0.0)

    def friction(self, xy):
        return np.full(len(xy), 0.7)

    def add_to_plant(self, plant):
        raise NotImplementedError


class StateSource(LeafSystem):
    """Robot state (37) with base pose (yaw, x, y, z0 + rate * t)."""

    def __init__(self, yaw=0.0, xy=(0.0, 0.0), z0=0.5, rate=0.0):
        super().__init__()
        self.args = (yaw, xy, z0, rate)
        self.DeclareVectorOutputPort("robot_state", 37, self.CalcState)

    def CalcState(self, context, output: BasicVector):
        yaw, xy, z0, rate = self.args
        x = np.zeros(37)
        x[0], x[3] = math.cos(yaw / 2), math.sin(yaw / 2)
        x[4:7] = [xy[0], xy[1], z0 + rate * context.get_time()]
        output.SetFromVector(x)


def _rig(terrain, config=None, **state):
    builder = DiagramBuilder()
    sensor = builder.AddSystem(HeightmapSensor(terrain, scan_grid_for(reference_robot("a1")), config))
    source = builder.AddSystem(StateSource(**state))
    builder.Connect(source.get_output_port(), sensor.GetInputPort("robot_state"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    return sensor, diagram, simulator


def _outputs(sensor, simulator):
    ctx = sensor.GetMyContextFromRoot(simulator.get_context())
    return sensor.GetOutputPort("heightmap").Eval(ctx), sensor.GetOutputPort("heightmap_noisy").Eval(ctx)


def _world_points(sensor, yaw, xy):
    c, s = math.cos(yaw), math.sin(yaw)
    g = sensor.scan_points()
    return np.column_stack([xy[0] + c * g[:, 0] - s * g[:, 1], xy[1] + s * g[:, 0] + c * g[:, 1]])


def test_flat_ground_at_known_height():
    sensor, _, simulator = _rig(FlatTerrain(z=0.12), z0=0.5)
    simulator.Initialize()
    H, _ = _outputs(sensor, simulator)
    assert H.shape == (108,) and H == pytest.approx(np.full(108, 0.38))


@pytest.mark.parametrize("yaw", [0.0, math.pi / 2, 2.5])
def test_single_step_is_seen_where_the_rotated_grid_crosses_it(yaw):
    terrain, xy = StepTerrain(), (0.1, -0.3)
    sensor, _, simulator = _rig(terrain, yaw=yaw, xy=xy, z0=0.5)
    simulator.Initialize()
    H, _ = _outputs(sensor, simulator)
    p = _world_points(sensor, yaw, xy)
    expected = np.where(p[:, 0] > 0.2, 0.4, 0.5)
    assert H == pytest.approx(expected)
    assert 0 < np.sum(expected == 0.4) < 108  # the step crosses the grid


def test_slope_heights_match_the_height_function():
    terrain = SlopeTerrain(SlopeConfig(step_size=0.2, max_height=0.3, plateau_steps=0))
    yaw, xy = 0.7, (1.2, 0.4)  # on the ramp
    sensor, _, simulator = _rig(terrain, yaw=yaw, xy=xy, z0=0.8)
    simulator.Initialize()
    H, _ = _outputs(sensor, simulator)
    ground = terrain.height(_world_points(sensor, yaw, xy))
    assert np.ptp(ground) > 0.1
    assert H == pytest.approx(0.8 - ground)


def test_noise_stays_within_the_episode_scale_and_is_uniform():
    config = HeightmapSensorConfig(latency_range=[0.0, 0.0])
    sensor, _diagram, simulator = _rig(FlatTerrain(), config)
    ctx = sensor.GetMyMutableContextFromRoot(simulator.get_context())
    samples, scales = [], []
    for seed in range(40):
        simulator.get_mutable_context().SetTime(0.0)
        sensor.SetEpisodeSeed(ctx, seed)
        simulator.Initialize()
        s = sensor.GetNoiseScale(ctx)
        scales.append(s)
        for t in np.arange(1, 6) * 0.2 + 0.005:
            simulator.AdvanceTo(t)
            H, Hn = _outputs(sensor, simulator)
            d = Hn - H
            assert np.all(np.abs(d) <= s)
            samples.append(d / s)
    u = np.concatenate(samples)  # U(-1, 1) after dividing by the scale: mean 0, variance 1/3
    assert abs(u.mean()) < 4 * math.sqrt(1 / 3 / len(u))
    assert abs(u.var() - 1 / 3) < 0.02 and u.min() < -0.98 and u.max() > 0.98
    scales = np.array(scales)
    assert scales.min() >= 0.02 and scales.max() <= 0.1 and np.ptp(scales) > 0.04


def test_noise_scales_follow_the_configured_range():
    config = HeightmapSensorConfig(noise_scale_range=[0.05, 0.06])
    sensor, _diagram, simulator = _rig(FlatTerrain(), config)
    ctx = sensor.GetMyMutableContextFromRoot(simulator.get_context())
    scales = []
    for seed in range(300):
        sensor.SetEpisodeSeed(ctx, seed)
        scales.append(sensor.GetNoiseScale(ctx))
    assert min(scales) >= 0.05 and max(scales) <= 0.06
    assert abs(np.mean(scales) - 0.055) < 0.001


def test_scans_are_held_at_5_hz_and_published_after_the_latency():
    """The base rises 1 m/s, so H - (z0 - ground) tells when the shown scan was captured."""
    config = HeightmapSensorConfig(latency_range=[0.05, 0.05])
    sensor, _, simulator = _rig(FlatTerrain(), config, z0=0.5, rate=1.0)
    simulator.Initialize()
    for t in np.arange(0.005, 1.0, 0.01):
        simulator.AdvanceTo(t)
        H, _Hn = _outputs(sensor, simulator)
        captured = H[0] - 0.5
        # Captures at 0, 0.2, 0.4, ...; a capture at c is shown from c + 0.05 on (the one at 0 at once).
        shown = max(c for c in np.arange(0, 1.2, 0.2) if c == 0 or c + 0.05 <= t + 1e-9)
        assert captured == pytest.approx(shown, abs=1e-9), t
        assert np.all(H == H[0])


def test_latency_is_drawn_per_episode_from_its_range():
    config = HeightmapSensorConfig(latency_range=[0.02, 0.15])
    sensor, _, simulator = _rig(FlatTerrain(), config)
    ctx = sensor.GetMyMutableContextFromRoot(simulator.get_context())
    latencies = []
    for seed in range(200):
        sensor.SetEpisodeSeed(ctx, seed)
        latencies.append(sensor.GetLatency(ctx))
    assert 0.02 <= min(latencies) < 0.03 and 0.14 < max(latencies) <= 0.15


def test_random_state_lives_in_the_context():
    sensor, diagram, simulator = _rig(FlatTerrain(), rate=0.3)
    simulator.Initialize()
    simulator.AdvanceTo(0.45)
    clone = simulator.get_context().Clone()
    simulator.AdvanceTo(1.3)
    first = _outputs(sensor, simulator)[1].copy()
    other = Simulator(diagram, clone)
    other.Initialize(InitializeParams(suppress_initialization_events=True))  # continue, not a new episode
    other.AdvanceTo(1.3)
    again = sensor.GetOutputPort("heightmap_noisy").Eval(sensor.GetMyContextFromRoot(other.get_context()))
    assert np.array_equal(first, again)
    # A fresh default context reproduces the whole episode; a new seed changes the noise.
    sensor2, _, sim2 = _rig(FlatTerrain(), rate=0.3)
    sim2.Initialize()
    sim2.AdvanceTo(1.3)
    assert np.array_equal(first, _outputs(sensor2, sim2)[1])
    sensor3, _, sim3 = _rig(FlatTerrain(), rate=0.3)
    sensor3.SetEpisodeSeed(sensor3.GetMyMutableContextFromRoot(sim3.get_mutable_context()), 99)
    sim3.Initialize()
    sim3.AdvanceTo(1.3)
    assert not np.array_equal(first, _outputs(sensor3, sim3)[1])


@pytest.mark.parametrize("field, value", [
    ("latency_range", [0.1, 0.3]), ("noise_scale_range", [0.1, 0.05]), ("scan_period", 0.015), ("update_period", 0.0)])
def test_bad_sensor_config_is_refused(field, value):
    with pytest.raises(ValueError, match=field):
        HeightmapSensorConfig(**{field: value})
