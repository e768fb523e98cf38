"""Terrain families: the paper's table, SR draws, height functions, Drake geometry, standing."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from models.terrain import (
    TERRAIN_KINDS,
    FlatConfig,
    FlatTerrain,
    HillyConfig,
    HillyTerrain,
    SlopeConfig,
    SlopeTerrain,
    StairsConfig,
    StairsTerrain,
    TerrainWorld,
    make_terrain,
    sample_terrain_config,
    sample_terrain_kind,
)
from models.terrain.factory import CONFIG_TYPES
from models.terrain.hilly import merge_equal_cells, superlevel_rectangles
from models.terrain.params import TABLE, ParamRange
from tests.terrain_probe import check_geometry_matches_height

# ---------------------------------------------------------------- the table and SR


def test_table_is_the_papers():
    assert TABLE["slope"] == {
        "step_size": ParamRange(0.10, 1.00, 0.40), "max_height": ParamRange(0.01, 0.30, 0.01),
        "plateau_steps": ParamRange(0.0, 10.0, 1.0), "friction": ParamRange(0.10, 1.50, 0.70)}
    assert TABLE["stairs"] == {
        "step_size": ParamRange(0.01, 0.50, 0.10), "max_height": ParamRange(0.01, 1.50, 0.01),
        "num_steps": ParamRange(1.0, 20.0, 1.0), "friction": ParamRange(0.10, 1.50, 0.70)}
    assert TABLE["hilly"] == {
        "octaves": ParamRange(0.0, 5.0, 1.0), "lacunarity": ParamRange(1.0, 5.0, 2.0),
        "gain": ParamRange(0.10, 1.00, 0.45), "z_scale": ParamRange(0.01, 0.75, 0.15),
        "friction": ParamRange(0.10, 1.50, 0.70), "num_samples": ParamRange(50.0, 100.0, 50.0)}


@pytest.mark.parametrize("kind", ["slope", "stairs", "hilly"])
def test_defaults_are_the_nominal_values(kind):
    config = CONFIG_TYPES[kind]()
    for name, r in TABLE[kind].items():
        assert getattr(config, name) == r.nominal, name


def test_sr_interval_rule():
    r = ParamRange(0.0, 10.0, 1.0)
    assert r.interval(1.0) == (0.0, 10.0)
    assert r.interval(0.1) == pytest.approx((0.9, 1.9))
    with pytest.raises(ValueError, match="sr"):
        r.interval(0.0)
    with pytest.raises(ValueError, match="sr"):
        r.interval(1.5)


@pytest.mark.parametrize("kind", ["slope", "stairs", "hilly", "flat"])
@pytest.mark.parametrize("sr", [0.1, 0.4, 1.0])
def test_draws_fill_exactly_the_sr_interval(kind, sr):
    rng = np.random.default_rng(7)
    configs = [sample_terrain_config(kind, sr, rng) for _ in range(600)]
    for name, r in TABLE[kind].items():
        values = np.array([getattr(c, name) for c in configs])
        lo, hi = r.interval(sr)
        assert lo <= values.min() and values.max() <= hi, name
        width = hi - lo
        if width > 0:  # uniform: the extremes of 600 draws come within 2 % of the ends
            assert values.min() < lo + 0.02 * width and values.max() > hi - 0.02 * width, name
            assert abs(values.mean() - (lo + hi) / 2) < 0.05 * width, name


def test_terrain_kind_frequencies():
    rng = np.random.default_rng(1)
    kinds = [sample_terrain_kind(rng) for _ in range(20000)]
    for kind, p in {"flat": 0.1, "slope": 0.3, "stairs": 0.3, "hilly": 0.3}.items():
        share = kinds.count(kind) / len(kinds)
        assert abs(share - p) < 4 * np.sqrt(p * (1 - p) / len(kinds)), kind


def test_make_terrain_is_seeded_and_checks_kind():
    a, b, c = make_terrain("hilly", 0.5, 3), make_terrain("hilly", 0.5, 3), make_terrain("hilly", 0.5, 4)
    xy = np.random.default_rng(0).uniform(-4, 4, size=(200, 2))
    assert a.config == b.config and np.array_equal(a.height(xy), b.height(xy))
    assert a.config != c.config
    with pytest.raises(ValueError, match=r"flat.*slope.*stairs.*hilly"):
        make_terrain("lava")


@pytest.mark.parametrize("cls, name, bad, allowed", [
    (StairsConfig, "max_height", 2.0, r"\[0.01, 1.5\]"),
    (StairsConfig, "num_steps", float("nan"), r"\[1, 20\]"),
    (SlopeConfig, "step_size", 0.05, r"\[0.1, 1\]"),
    (SlopeConfig, "plateau_steps", float("inf"), r"\[0, 10\]"),
    (SlopeConfig, "max_riser", 0.0, r"\[0.0001, 0.3\]"),
    (HillyConfig, "num_samples", 120.0, r"\[50, 100\]"),
    (HillyConfig, "gain", -0.1, r"\[0.1, 1\]"),
    (FlatConfig, "friction", 0.0, r"\[0.1, 1.5\]"),
])
def test_bad_parameters_name_parameter_and_range(cls, name, bad, allowed):
    with pytest.raises(ValueError, match=f"{name}.*{allowed}"):
        cls(**{name: bad})


def test_configs_round_trip_through_drake_yaml():
    from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

    for kind in ("slope", "stairs", "hilly", "flat"):
        config = sample_terrain_config(kind, 1.0, np.random.default_rng(5))
        text = yaml_dump_typed(config)
        assert yaml_load_typed(schema=type(config), data=text) == config


# ---------------------------------------------------------------- parameter vectors (curriculum interface)


@pytest.mark.parametrize("kind", TERRAIN_KINDS)
def test_parameter_vector_round_trip(kind):
    from models.terrain import terrain_config_from_vector, terrain_parameter_bounds, terrain_parameter_vector

    config = sample_terrain_config(kind, 1.0, np.random.default_rng(3))
    v = terrain_parameter_vector(kind, config)
    assert v.shape == (len(TABLE[kind]),)
    lower, upper = terrain_parameter_bounds(kind)
    np.testing.assert_array_equal(lower, [r.lo for r in TABLE[kind].values()])
    np.testing.assert_array_equal(upper, [r.hi for r in TABLE[kind].values()])
    assert np.all(v >= lower) and np.all(v <= upper)
    rebuilt = terrain_config_from_vector(kind, v, seed=getattr(config, "seed", None))
    expected = {k: (float(round(x)) if k in ("num_steps", "num_samples") else x)
                for k, x in dataclasses.asdict(config).items()}
    assert dataclasses.asdict(rebuilt) == expected


def test_parameter_vector_by_hand():
    from models.terrain import terrain_config_from_vector, terrain_parameter_vector

    stairs = terrain_config_from_vector("stairs", [0.2, 0.5, 3.4, 0.9])
    assert stairs == StairsConfig(step_size=0.2, max_height=0.5, num_steps=3.0, friction=0.9)
    np.testing.assert_array_equal(terrain_parameter_vector("stairs", stairs), [0.2, 0.5, 3.0, 0.9])
    hills = terrain_config_from_vector("hilly", [2.0, 2.5, 0.5, 0.3, 1.0, 77.6], seed=2**31 + 4,
                                       representation="mesh")
    assert hills.num_samples == 78.0 and hills.seed == 5 and hills.representation == "mesh"
    assert terrain_config_from_vector("flat", [1.2]) == FlatConfig(friction=1.2)
    with pytest.raises(ValueError, match=r"vector: slope terrain expects 4 values"):
        terrain_config_from_vector("slope", [0.4, 0.1])
    with pytest.raises(ValueError, match=r"slope terrain max_height: must be a finite number in \[0.01, 0.3\]"):
        terrain_config_from_vector("slope", [0.4, 0.5, 1.0, 0.7])
    with pytest.raises(ValueError, match="config: expected a SlopeConfig"):
        terrain_parameter_vector("slope", stairs)


# ---------------------------------------------------------------- height functions by hand


def test_stairs_height_by_hand():
    t = StairsTerrain(StairsConfig(step_size=0.1, max_height=0.3, num_steps=3, spawn_half_width=0.6, tile_gap=0.3))
    # Boxes: half widths 0.8 (top 0.1), 0.7 (0.2), 0.6 (0.3); tile pitch 2 * 0.8 + 0.3 = 1.9.
    xy = np.array([[0, 0], [0.5, -0.55], [0.65, 0], [0.2, 0.75], [0.85, 0], [1.9, 0], [1.9, 1.9], [3.5, 0], [6, 6]])
    assert t.height(xy) == pytest.approx([0.3, 0.3, 0.2, 0.1, 0.0, 0.3, 0.3, 0.0, 0.0])
    assert t.spawn_height() == pytest.approx(0.3)
    assert t.config.step_height == pytest.approx(0.1)


def test_slope_height_by_hand():
    t = SlopeTerrain(SlopeConfig(step_size=0.2, max_height=0.1, plateau_steps=1, spawn_half_width=0.6, tile_gap=0.3,
                                 terraces=4))
    # Plateau half width 0.8, ramp run 10 * 0.2 = 2.0 in 4 terraces of 0.5 m rising 0.025 m:
    # boxes of half width 2.3, 1.8, 1.3, 0.8; tile half width 2.3, pitch 4.9.
    xy = np.array([[0, 0], [0.79, 0.3], [1.0, 0], [1.5, -1.6], [2.0, 0], [2.2, 2.2], [2.35, 0], [4.9, 0], [4.9 - 1.5, 0]])
    assert t.height(xy) == pytest.approx([0.1, 0.1, 0.075, 0.05, 0.025, 0.025, 0.0, 0.1, 0.05])
    # By default the terraces follow the planar ramp within one riser of at most 7.5 mm.
    smooth = SlopeTerrain(SlopeConfig(step_size=0.2, max_height=0.1, plateau_steps=1))
    assert smooth.config.terrace_count == 14 and smooth.config.rise <= 0.0075
    r = np.linspace(0.8, 2.8, 200)
    ramp = 0.1 * np.clip((2.8 - r) / 2.0, 0, 1)
    assert np.max(np.abs(smooth.height(np.column_stack([r, 0 * r])) - ramp)) <= smooth.config.rise + 1e-12


@pytest.mark.parametrize("max_height, max_riser, count", [
    (0.30, 0.0075, 40),  # the table's highest ramp: the cap, risers of exactly 7.5 mm
    (0.04, 0.0075, 6),
    (0.01, 0.0075, 2),  # the table's lowest ramp
    (0.30, 0.001, 40),  # a finer riser than 40 terraces allow is capped, not exceeded
    (0.01, 0.3, 1),
])
def test_slope_uses_the_fewest_terraces_that_keep_risers_under_max_riser(max_height, max_riser, count):
    config = SlopeConfig(max_height=max_height, max_riser=max_riser)
    assert config.terrace_count == count
    assert config.rise == pytest.approx(max_height / count)
    assert config.rise <= max_riser + 1e-12 or count == config.terraces


@pytest.mark.parametrize("kind", TERRAIN_KINDS)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_spawn_area_is_flat(kind, seed):
    t = make_terrain(kind, 1.0, seed)
    half = 0.599  # the platform is the open square of half width 0.6
    v = np.linspace(-half, half, 25)
    gx, gy = np.meshgrid(v, v)
    h = t.height(np.column_stack([gx.ravel(), gy.ravel()]) + t.spawn_xy())
    assert np.ptp(h) == 0.0 and h[0] == t.spawn_height()


def test_hill_heights_stay_in_zero_to_z_scale_and_are_quantised():
    t = HillyTerrain(HillyConfig(z_scale=0.4, octaves=3.5, seed=9))
    h = t.height(np.random.default_rng(0).uniform(-5, 5, size=(5000, 2)))
    assert h.min() >= 0.0 and h.max() <= 0.4 + 0.005 and h.max() > 0.1
    assert np.allclose(np.round(h / 0.01) * 0.01, h)


def test_zero_octaves_is_flat():
    t = HillyTerrain(HillyConfig(octaves=0.0))
    assert np.all(t.height(np.random.default_rng(0).uniform(-4, 4, size=(500, 2))) == 0.0)


def test_merged_columns_rebuild_the_grid():
    levels = np.random.default_rng(3).integers(0, 3, size=(13, 17))
    rebuilt = np.zeros_like(levels)
    for i0, i1, j0, j1, level in merge_equal_cells(levels):
        assert np.all(rebuilt[i0:i1, j0:j1] == 0)  # no overlaps
        rebuilt[i0:i1, j0:j1] = level
    assert np.array_equal(rebuilt, levels)


def test_stacked_columns_rebuild_the_grid_with_fewer_boxes():
    levels = HillyTerrain(HillyConfig(z_scale=0.3, octaves=2.5, seed=7)).levels
    assert levels.max() > 5
    rebuilt = np.zeros_like(levels)
    for i0, i1, j0, j1, level in superlevel_rectangles(levels):
        assert np.all(levels[i0:i1, j0:j1] >= level)  # never above a cell it covers
        rebuilt[i0:i1, j0:j1] = np.maximum(rebuilt[i0:i1, j0:j1], level)
    assert np.array_equal(rebuilt, levels)
    assert len(superlevel_rectangles(levels)) < len(merge_equal_cells(levels))
    assert superlevel_rectangles(np.zeros((4, 4), np.int64)) == []


def test_steep_hills_coarsen_their_quantum_to_stay_under_max_columns():
    steep = HillyConfig(z_scale=0.6, octaves=4.0, lacunarity=3.0, gain=0.8, num_samples=80.0, seed=2)
    assert len(HillyTerrain(steep).column_boxes()) > 400  # what the cap below must cut
    t = HillyTerrain(dataclasses.replace(steep, max_columns=400))
    assert len(t.column_boxes()) <= 400
    doublings = np.log2(t.height_quantum / steep.height_resolution)
    assert doublings >= 1 and doublings == round(doublings)
    h = t.height(np.random.default_rng(1).uniform(-4, 4, size=(3000, 2)))
    assert np.allclose(np.round(h / t.height_quantum) * t.height_quantum, h)
    assert check_geometry_matches_height(t, _probe_points(t, 120, 4)) == []
    with pytest.raises(ValueError, match=r"max_columns.*\[100, 100000\]"):
        HillyConfig(max_columns=10)


def test_hill_mesh_height_is_the_triangulated_surface():
    t = HillyTerrain(HillyConfig(representation="mesh", z_scale=0.5, octaves=2, seed=4))
    verts, faces = t.surface_mesh()
    top = faces[np.all(verts[faces][:, :, 2] > -0.01, axis=1)]  # faces of the top surface
    tri = verts[top]
    centroids = tri.mean(axis=1)
    inside = np.all(np.abs(centroids[:, :2]) < t.half - 1e-6, axis=1)
    assert inside.sum() == 2 * t.config.cells**2
    assert t.height(centroids[inside, :2]) == pytest.approx(centroids[inside, 2], abs=1e-12)
    corners = verts[: (t.config.cells + 1) ** 2]
    interior = np.all(np.abs(corners[:, :2]) < t.half - 1e-6, axis=1)
    assert t.height(corners[interior, :2]) == pytest.approx(corners[interior, 2], abs=1e-12)


# ---------------------------------------------------------------- Drake geometry vs height()


def _probe_points(terrain, n, seed):
    half = terrain.footprint_half_extent() or 2.0
    return np.random.default_rng(seed).uniform(-half, half, size=(n, 2))


@pytest.mark.parametrize("kind", TERRAIN_KINDS)
def test_geometry_matches_height_function(kind):
    terrain = make_terrain(kind, 0.6, 11)
    assert check_geometry_matches_height(terrain, _probe_points(terrain, 150, 2)) == []


def test_geometry_matches_height_in_a_terrain_world():
    world = TerrainWorld([make_terrain(k, 0.6, 5) for k in TERRAIN_KINDS])
    rng = np.random.default_rng(3)
    xy = rng.uniform(-world.pitch / 2, (world.columns - 0.5) * world.pitch, size=(250, 2))
    assert check_geometry_matches_height(world, xy) == []


# ---------------------------------------------------------------- TerrainWorld


def test_world_dispatches_to_tiles():
    tiles = [FlatTerrain(mu=0.3), make_terrain("stairs", 0.5, 1), make_terrain("hilly", 0.5, 1)]
    world = TerrainWorld(tiles)
    assert world.columns == 2 and world.rows == 2
    local = np.random.default_rng(0).uniform(-world.pitch / 2 + 1e-6, world.pitch / 2 - 1e-6, size=(300, 2))
    for k, tile in enumerate(tiles):
        c = world.tile_center(k)
        assert np.array_equal(world.height(local + c), tile.height(local))
        assert np.array_equal(world.friction(local + c), tile.friction(local))
        assert world.tile_spawn_height(k) == tile.spawn_height()
    outside = np.array([[-world.pitch, 0.0], [world.pitch, world.pitch]])  # left of cell 0; the empty cell 3
    assert np.all(world.height(outside) < -0.1)
    with pytest.raises(ValueError, match="pitch"):
        TerrainWorld(tiles, pitch=1.0)
    with pytest.raises(ValueError, match="z = 0"):
        TerrainWorld([FlatTerrain(z=0.2)])


# ---------------------------------------------------------------- standing robots

ROBOTS = ("a1", "aliengo", "anymal_b", "anymal_c", "laikago")


@pytest.mark.parametrize("kind", TERRAIN_KINDS)
@pytest.mark.parametrize("robot", ROBOTS)
def test_reference_robot_stands_on_spawn_area(kind, robot):
    from diagrams.admission import stand_test
    from models.reference_robots import reference_robot

    stats = stand_test(reference_robot(robot), 2.0, terrain=make_terrain(kind, 1.0, 21))
    assert stats.failure == ""
    assert abs(stats.final_base_height - stats.nominal_height) < 0.05


def test_reset_moves_the_robot_between_world_tiles_without_rebuilding():
    """Feet rest on each tile's spawn ground after a reset by pose alone (within 5 mm)."""
    from pydrake.systems.analysis import Simulator

    from diagrams.simulation import make_simulation_diagram
    from diagrams.standing import standing_joint_targets
    from models.kinematics import nominal_standing_height
    from models.reference_robots import reference_robot
    from systems.contacts import summarize_contacts

    m = reference_robot("a1")
    world = TerrainWorld([make_terrain(k, 1.0, 8) for k in ("stairs", "slope", "hilly", "flat")])
    sim = make_simulation_diagram(m, terrain=world)
    context = sim.diagram.CreateDefaultContext()
    sim.diagram.GetInputPort("joint_position_command").FixValue(context, standing_joint_targets(m))
    simulator = Simulator(sim.diagram, context)
    plant_context = sim.plant.GetMyContextFromRoot(context)
    for k in (2, 0, 3, 1):
        context.SetTime(0.0)
        spawn = sim.spawn_positions(world.tile_spawn_xy(k))
        assert spawn[6] == pytest.approx(world.tile_spawn_height(k) + nominal_standing_height(m) + 0.002)
        sim.set_spawn_state(context, spawn)
        simulator.Initialize()
        simulator.AdvanceTo(1.0)
        summary = summarize_contacts(sim.diagram.GetOutputPort("contact_results").Eval(context), sim.indices)
        assert summary.collision_free and len(summary.foot_ground) == 4, k
        for frame, leg_center in zip(sim.indices.shank_frames, [m.foot_sphere_center(leg) for leg in ("LF", "RF", "LH", "RH")]):
            p = sim.plant.CalcPointsPositions(plant_context, frame, leg_center.reshape(3, 1), sim.plant.world_frame())[:, 0]
            bottom = p[2] - m.foot_radius
            assert abs(bottom - world.height(p[:2].reshape(1, 2))[0]) < 0.005, k
