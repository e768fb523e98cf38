"""`ppal simulate`: a reference robot (or a sampled variant) in the simulation Diagram.

Until a learned controller is loaded the robot holds its nominal pose with the
joint PD (static standing targets, see diagrams/standing.py).
"""

from __future__ import annotations

from pathlib import Path

from diagrams.commands.output import add_json_flag, emit


def register(subparsers) -> None:
    from models.reference_robots import DEFAULT_ROBOT, REFERENCE_ROBOTS

    p = subparsers.add_parser("simulate", help="simulate a robot in the simulation Diagram",
                              description=__doc__.splitlines()[0])
    p.add_argument("--robot", default=DEFAULT_ROBOT,
                   help=f"reference robot ({', '.join(REFERENCE_ROBOTS)}) or a morphology YAML file "
                        f"(default {DEFAULT_ROBOT})")
    p.add_argument("--seconds", type=float, default=5.0, help="simulated seconds (default 5)")
    p.add_argument("--seed", type=int, default=0, help="seed of every random draw (default 0)")
    p.add_argument("--sample", type=int, default=None, metavar="K",
                   help="use admitted sampled configuration K of the robot (drawn with --seed)")
    p.add_argument("--terrain", default="flat", help="terrain kind: flat, slope, stairs or hilly (default flat)")
    p.add_argument("--terrain-sr", type=float, default=0.1,
                   help="terrain sampling range in (0, 1]: 0.1 easy, 1 the paper's whole table (default 0.1)")
    p.add_argument("--variant", default=None,
                   help="run the learned controller of this variant (moral, moral_blind, moral_plus, ppal) "
                        "in closed loop with random velocity commands; default: hold the nominal pose")
    p.add_argument("--checkpoint", type=Path, default=None,
                   help="controller checkpoint for --variant (without one: freshly initialised networks)")
    p.add_argument("--time-step", type=float, default=0.005, help="physics step in s (default 0.005)")
    p.add_argument("--meshcat", action="store_true", help="show the run in a Meshcat viewer (prints its URL)")
    p.add_argument("--html", type=Path, default=None, metavar="FILE",
                   help="write a self-contained Meshcat HTML replay of the run")
    add_json_flag(p)
    p.set_defaults(func=run)


def resolve_morphology(robot: str, sample: int | None, seed: int):
    """A reference robot, a YAML morphology file, or admitted sample `sample` of a reference."""
    from diagrams.admission import admitted_samples
    from models.morphology import Morphology
    from models.reference_robots import reference_robot

    if robot.endswith((".yaml", ".yml")):
        if sample is not None:
            raise ValueError("--sample: sampling needs a reference robot name, not a YAML file")
        return Morphology.load_yaml(robot)
    if sample is None:
        return reference_robot(robot)
    if sample < 0:
        raise ValueError(f"--sample: must be >= 0, got {sample}")
    samples, _ = admitted_samples(robot, n=sample + 1, seed=seed)
    return samples[sample]


def run(args) -> int:
    from pydrake.systems.analysis import Simulator

    from diagrams.monitor import run_monitored
    from diagrams.simulation import SimulationConfig, make_simulation_diagram
    from diagrams.standing import standing_joint_targets

    if not args.seconds > 0:
        raise ValueError(f"--seconds: must be > 0, got {args.seconds}")
    morphology = resolve_morphology(args.robot, args.sample, args.seed)
    config = SimulationConfig(time_step=args.time_step, control_period=max(0.01, args.time_step))
    meshcat = None
    if args.meshcat or args.html:
        from pydrake.geometry import StartMeshcat

        meshcat = StartMeshcat()
    from models.terrain.factory import make_terrain

    terrain = make_terrain(args.terrain, sr=args.terrain_sr, seed=args.seed)
    tracking = None
    if args.variant is None:
        if args.checkpoint is not None:
            raise ValueError("--checkpoint: needs --variant")
        controller = "standing_pd"
        sim = make_simulation_diagram(morphology, config, terrain=terrain, meshcat=meshcat)
        root = sim.diagram
        context = root.CreateDefaultContext()
        sim.set_spawn_state(context)
        root.GetInputPort("joint_position_command").FixValue(context, standing_joint_targets(morphology))
    else:
        from diagrams.closed_loop import make_closed_loop
        from diagrams.tracking import TrackingError

        networks, controller = _load_networks(args.variant, args.checkpoint, args.seed)
        loop = make_closed_loop(morphology, networks, args.variant, terrain, config, seed=args.seed, meshcat=meshcat)
        sim, root = loop.sim, loop.diagram
        context = root.CreateDefaultContext()
        loop.set_initial_state(context, seed=args.seed)
        tracking = TrackingError(root)
    simulator = Simulator(root, context)
    if meshcat is not None and args.html:
        sim.meshcat_visualizer.StartRecording()
    simulator.Initialize()
    stats = run_monitored(sim, simulator, args.seconds, stop_on_failure=False,
                          on_check=tracking.accumulate if tracking else None)
    if meshcat is not None and args.html:
        sim.meshcat_visualizer.StopRecording()
        sim.meshcat_visualizer.PublishRecording()
        args.html.parent.mkdir(parents=True, exist_ok=True)
        tmp = args.html.with_name(args.html.name + ".tmp")
        tmp.write_text(meshcat.StaticHtml())
        tmp.replace(args.html)
    result = {
        "robot": morphology.name,
        "terrain": sim.terrain.name,
        "terrain_sr": args.terrain_sr,
        "controller": controller,
        "variant": args.variant,
        "seed": args.seed,
        "sample": args.sample,
        "simulated_seconds": stats.simulated_seconds,
        "wall_seconds": stats.wall_seconds,
        "real_time_factor": stats.real_time_factor,
        "final_base_height": stats.final_base_height,
        "nominal_base_height": stats.nominal_height,
        "fell": stats.fell,
        "failure": stats.failure or None,
        "html": str(args.html) if args.html else None,
        "meshcat_url": meshcat.web_url() if meshcat is not None else None,
    }
    if tracking is not None:
        result["mean_tracking_error"] = tracking.summary()
    human = (f"{morphology.name} on {sim.terrain.name} ({controller}): {stats.simulated_seconds:.2f} s simulated in "
             f"{stats.wall_seconds:.2f} s (x{stats.real_time_factor:.1f} real time), final base height "
             f"{stats.final_base_height:.3f} m (nominal {stats.nominal_height:.3f}), "
             + (f"FELL: {stats.failure} at {stats.failure_time:.2f} s" if stats.fell else "stood"))
    if args.html:
        human += f"\nreplay written to {args.html}"
    emit(result, args.json, human)
    return 0


def _load_networks(variant_name: str, checkpoint, seed: int):
    """(networks, description): the shared default rule of diagrams/default_controller.py."""
    from diagrams.default_controller import resolve_networks

    return resolve_networks(variant_name, checkpoint, seed, command="ppal simulate")
