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
    sim = make_simulation_diagram(morphology, config, meshcat=meshcat)
    context = sim.diagram.CreateDefaultContext()
    sim.set_spawn_state(context)
    sim.diagram.GetInputPort("joint_position_command").FixValue(context, standing_joint_targets(morphology))
    simulator = Simulator(sim.diagram, context)
    if meshcat is not None and args.html:
        sim.meshcat_visualizer.StartRecording()
    simulator.Initialize()
    stats = run_monitored(sim, simulator, args.seconds, stop_on_failure=False)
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
        "controller": "standing_pd",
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
    human = (f"{morphology.name} on {sim.terrain.name}: {stats.simulated_seconds:.2f} s simulated in "
             f"{stats.wall_seconds:.2f} s (x{stats.real_time_factor:.1f} real time), final base height "
             f"{stats.final_base_height:.3f} m (nominal {stats.nominal_height:.3f}), "
             + (f"FELL: {stats.failure} at {stats.failure_time:.2f} s" if stats.fell else "stood"))
    if args.html:
        human += f"\nreplay written to {args.html}"
    emit(result, args.json, human)
    return 0
