"""Terrain costs: standing rate per family, heightmap scan cost, episode reset vs plant rebuild.

A1 stands (static standing targets, 100 Hz control steps, 5 ms physics) on
each terrain family (SR 0.5, seed 0) next to flat ground in the same run; hills
are measured as box columns (point contact, the default) and as a rigid-
hydroelastic mesh with compliant feet (hydroelastic_with_fallback). The
sensor's cost per scan is the height lookup of 108 points. A reset on a
TerrainWorld moves the robot to another tile (set pose, re-seed the sensor,
Simulator.Initialize); the alternative is building a new Diagram per terrain.
"""

from __future__ import annotations

import time

import numpy as np
from pydrake.geometry import AddCompliantHydroelasticProperties, ProximityProperties, RoleAssign
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from benchmarks.common import machine, median_seconds, parser, report
from benchmarks.sim_rate import timed_control_rate
from diagrams.simulation import SimulationConfig, make_simulation_diagram
from diagrams.standing import standing_joint_targets
from models.heightmap_grid import scan_grid_for
from models.kinematics import nominal_standing_height
from models.reference_robots import reference_robot
from models.terrain import TERRAIN_KINDS, HillyTerrain, TerrainWorld, make_terrain, sample_terrain_config
from systems.heightmap_sensor import HeightmapSensor

CONTROL_PERIOD = 0.01
SR, SEED = 0.5, 0


def _make_feet_compliant(sim, root_context, resolution_hint=0.02, modulus=5e6) -> None:
    """Give the foot spheres compliant-hydroelastic properties in this context (hills mesh case)."""
    sg, inspector = sim.scene_graph, sim.scene_graph.model_inspector()
    sg_context = sg.GetMyMutableContextFromRoot(root_context)
    for gid in sim.indices.foot_geometry_ids:
        props = ProximityProperties(inspector.GetProximityProperties(gid))
        AddCompliantHydroelasticProperties(resolution_hint, modulus, props)
        sg.AssignRole(sg_context, sim.plant.get_source_id(), gid, props, RoleAssign.kReplace)


def _standing_rate(sim, seconds: float, repeats: int, compliant_feet: bool = False) -> dict:
    m = sim.morphology
    targets = standing_joint_targets(m)
    final = {}

    def once():
        context = sim.diagram.CreateDefaultContext()
        if compliant_feet:
            _make_feet_compliant(sim, context)
        sim.set_spawn_state(context)
        sim.diagram.GetInputPort("joint_position_command").FixValue(context, targets)
        simulator = Simulator(sim.diagram, context)
        simulator.Initialize()
        simulator.AdvanceTo(seconds)
        state = sim.diagram.GetOutputPort("robot_state").Eval(context)
        final["base_height_error_m"] = float(state[6] - sim.terrain.spawn_height() - nominal_standing_height(m))

    once()
    rate = (seconds / CONTROL_PERIOD) / median_seconds(once, repeats)
    return {"control_steps_per_s": rate, **final}


def _timed_build(make):
    start = time.perf_counter()
    sim = make()
    sim.diagram.CreateDefaultContext()
    return sim, time.perf_counter() - start


def _geometry_count(sim) -> int:
    return sim.scene_graph.model_inspector().num_geometries()


def _scan_us(terrain, morphology, n: int = 2000) -> float:
    sensor = HeightmapSensor(terrain, scan_grid_for(morphology))
    x = np.zeros(37)
    x[0], x[4:7] = 1.0, [*terrain.spawn_xy(), 0.5]
    sensor.CalcScan(x)
    start = time.perf_counter()
    for _ in range(n):
        sensor.CalcScan(x)
    return (time.perf_counter() - start) / n * 1e6


def _with_sensor(sim, terrain, morphology):
    """(diagram, sensor): the simulation Diagram with a HeightmapSensor on its robot_state."""
    builder = DiagramBuilder()
    plant_diagram = builder.AddSystem(sim.diagram)
    sensor = builder.AddSystem(HeightmapSensor(terrain, scan_grid_for(morphology)))
    builder.Connect(plant_diagram.GetOutputPort("robot_state"), sensor.GetInputPort("robot_state"))
    builder.ExportInput(plant_diagram.GetInputPort("joint_position_command"), "joint_position_command")
    return builder.Build(), sensor


def _rate_with_sensor(morphology, terrain, seconds: float, repeats: int) -> float:
    """Standing rate with the HeightmapSensor wired to robot_state (its 100 Hz tick in the loop)."""
    sim = make_simulation_diagram(morphology, terrain=terrain)
    diagram, _ = _with_sensor(sim, terrain, morphology)
    targets = standing_joint_targets(morphology)

    def set_state(context):
        sim.set_spawn_state(context)
        diagram.GetInputPort("joint_position_command").FixValue(context, targets)

    return timed_control_rate(diagram, set_state, seconds, repeats)


def _reset_costs(morphology, repeats: int) -> dict:
    tiles = [make_terrain(kind, SR, SEED) for kind in TERRAIN_KINDS]
    world = TerrainWorld(tiles)
    sim, world_build_s = _timed_build(lambda: make_simulation_diagram(morphology, terrain=world))
    diagram, sensor = _with_sensor(sim, world, morphology)
    context = diagram.CreateDefaultContext()
    diagram.GetInputPort("joint_position_command").FixValue(context, standing_joint_targets(morphology))
    simulator = Simulator(diagram, context)
    sensor_context = sensor.GetMyMutableContextFromRoot(context)
    resets = 200

    def reset_all():
        for k in range(resets):
            tile = k % len(tiles)
            context.SetTime(0.0)
            sim.set_spawn_state(context, sim.spawn_positions(world.tile_spawn_xy(tile)))
            sensor.SetEpisodeSeed(sensor_context, k)
            simulator.Initialize()

    reset_us = median_seconds(reset_all, repeats) / resets * 1e6
    rebuild = {}
    for kind, tile in zip(TERRAIN_KINDS, tiles):
        _, seconds = _timed_build(lambda tile=tile: make_simulation_diagram(morphology, terrain=tile))
        rebuild[kind] = seconds
    return {"world_tiles": list(TERRAIN_KINDS), "world_geometries": _geometry_count(sim),
            "world_build_s": world_build_s, "tile_reset_us": reset_us, "rebuild_plant_s": rebuild,
            "rebuild_over_reset": float(np.mean(list(rebuild.values())) / (reset_us * 1e-6))}


def main(argv=None) -> None:
    p = parser(__doc__.splitlines()[0])
    p.add_argument("--seconds", type=float, default=2.0, help="simulated seconds per timed standing run")
    args = p.parse_args(argv)
    m = reference_robot("a1")
    families = {}
    for kind in TERRAIN_KINDS:
        terrain = make_terrain(kind, SR, SEED)
        sim, build_s = _timed_build(lambda terrain=terrain: make_simulation_diagram(m, terrain=terrain))
        families[kind] = {"build_s": build_s, "geometries": _geometry_count(sim),
                          **_standing_rate(sim, args.seconds, args.repeats)}
    families["hilly"]["representation"] = "columns"
    mesh_config = sample_terrain_config("hilly", SR, np.random.default_rng(SEED))
    mesh_config.representation = "mesh"
    mesh_terrain = HillyTerrain(mesh_config)
    hydro = SimulationConfig(contact_model="hydroelastic_with_fallback")
    sim, build_s = _timed_build(lambda: make_simulation_diagram(m, hydro, mesh_terrain))
    families["hilly_mesh"] = {"build_s": build_s, "geometries": _geometry_count(sim), "representation": "mesh",
                              "contact_model": hydro.contact_model, "foot_resolution_hint_m": 0.02,
                              **_standing_rate(sim, args.seconds, args.repeats, compliant_feet=True)}
    flat_rate = families["flat"]["control_steps_per_s"]
    for row in families.values():
        row["rate_over_flat"] = row["control_steps_per_s"] / flat_rate
    hilly = make_terrain("hilly", SR, SEED)
    sensor = {
        "scan_us": {kind: _scan_us(make_terrain(kind, SR, SEED), m) for kind in TERRAIN_KINDS},
        "scan_us_world": _scan_us(TerrainWorld([make_terrain(k, SR, SEED) for k in TERRAIN_KINDS]), m),
        "hilly_steps_per_s_with_sensor": _rate_with_sensor(m, hilly, args.seconds, args.repeats),
        "hilly_steps_per_s_without": families["hilly"]["control_steps_per_s"],
    }
    report({"benchmark": "terrain", "robot": "a1", "sr": SR, "seed": SEED, "control_period_s": CONTROL_PERIOD,
            "time_step_s": SimulationConfig().time_step, "simulated_seconds_per_run": args.seconds,
            "repeats": args.repeats, "families": families, "sensor": sensor, "reset": _reset_costs(m, args.repeats),
            "default_hill_representation": "columns", "machine": machine()}, args.json)


if __name__ == "__main__":
    main()
