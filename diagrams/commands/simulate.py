"""`ppal simulate`: a reference robot (or a sampled variant) in closed loop with a controller.

With no arguments it runs the shipped MorAL+ controller (``checkpoints/moral_plus/policy.pt``)
on A1 through the demo command sequence (stand, forward, lateral, turn, stop;
diagrams/command_schedule.py) and reports tracking RMSE and falls. ``--standing``
holds the nominal pose with the joint PD instead, which is also the fallback while
no MorAL+ controller is shipped (it says so on stderr).
"""

from __future__ import annotations

from pathlib import Path

from diagrams.commands.output import add_json_flag, emit


def register(subparsers) -> None:
    from models.reference_robots import DEFAULT_ROBOT, REFERENCE_ROBOTS

    p = subparsers.add_parser("simulate", help="simulate a robot in closed loop with a controller",
                              description=__doc__.splitlines()[0])
    p.add_argument("--robot", default=DEFAULT_ROBOT,
                   help=f"reference robot ({', '.join(REFERENCE_ROBOTS)}) or a morphology YAML file "
                        f"(default {DEFAULT_ROBOT})")
    p.add_argument("--seconds", type=float, default=None,
                   help="simulated seconds (default: the command schedule's length, 16 s for the demo; "
                        "5 s with --commands random or --standing)")
    p.add_argument("--seed", type=int, default=0, help="seed of every random draw (default 0)")
    p.add_argument("--sample", type=int, default=None, metavar="K",
                   help="use admitted sampled configuration K of the robot (drawn with --seed)")
    p.add_argument("--terrain", default="flat", help="terrain kind: flat, slope, stairs or hilly (default flat)")
    p.add_argument("--terrain-sr", type=float, default=0.1,
                   help="terrain sampling range in (0, 1]: 0.1 easy, 1 the paper's whole table (default 0.1)")
    p.add_argument("--variant", default=None,
                   help="controller variant (moral, moral_blind, moral_plus, ppal); default: the checkpoint's, "
                        "else moral_plus when its checkpoint is shipped")
    p.add_argument("--checkpoint", type=Path, default=None,
                   help="controller checkpoint (default: the shipped checkpoints/<variant>/policy.pt; "
                        "without one, freshly initialised networks)")
    p.add_argument("--commands", default="demo", metavar="demo|random|FILE",
                   help="velocity commands: 'demo' (stand, forward, lateral, turn, stop; default), 'random' "
                        "(the training distribution, resampled every 4 s, seeded) or a YAML command schedule")
    p.add_argument("--standing", action="store_true",
                   help="no learned controller: hold the nominal pose with the joint PD")
    p.add_argument("--time-step", type=float, default=None,
                   help="physics step in s (default: the step the controller's checkpoint trained at, "
                        "else 0.005)")
    p.add_argument("--meshcat", action="store_true", help="show the run in a Meshcat viewer (prints its URL)")
    p.add_argument("--html", type=Path, default=None, metavar="FILE",
                   help="write a self-contained Meshcat HTML replay of the run")
    add_json_flag(p)
    p.set_defaults(func=run)


def resolve_morphology(robot: str, sample: int | None, seed: int):
    """A reference robot, a YAML morphology file, or admitted sample `sample` of a reference."""
    from diagrams.admission import admitted_samples
    from models.reference_robots import is_morphology_file, robot_morphology

    if is_morphology_file(robot) and sample is not None:
        raise ValueError("--sample: sampling needs a reference robot name, not a YAML file")
    if sample is None:
        return robot_morphology(robot)
    if sample < 0:
        raise ValueError(f"--sample: must be >= 0, got {sample}")
    samples, _ = admitted_samples(robot, n=sample + 1, seed=seed)
    return samples[sample]


def choose_controller(args):
    """(variant name or None for the standing PD, checkpoint or None, note or None): the default rule.

    ``--standing`` -> the PD; ``--variant``/``--checkpoint`` -> that controller (the variant read
    from the checkpoint when only it is given); neither -> MorAL+ when its checkpoint is shipped,
    else the PD with a note saying so.
    """
    from diagrams.default_controller import DEFAULT_VARIANT, shipped_checkpoint
    from systems.checkpoint import checkpoint_variant

    if args.standing:
        if args.variant is not None or args.checkpoint is not None:
            raise ValueError("--standing: holds the pose with the joint PD; drop --variant/--checkpoint")
        return None, None, None
    if args.variant is None and args.checkpoint is not None:
        return checkpoint_variant(args.checkpoint), args.checkpoint, None
    if args.variant is not None:
        return args.variant, args.checkpoint, None
    if shipped_checkpoint(DEFAULT_VARIANT).exists():
        return DEFAULT_VARIANT, None, None
    return None, None, (f"ppal simulate: no shipped {shipped_checkpoint(DEFAULT_VARIANT)} (docs/training.md has the "
                        "state of training; runs in progress are in checkpoints/in_progress/): holding the nominal "
                        "pose with the joint PD. --checkpoint PATH runs a controller through the demo commands")


def controller_time_step(variant_name, checkpoint) -> float:
    """The physics step to run a controller at: the one its checkpoint (or the shipped one
    `ppal simulate` falls back to) trained at, else SimulationConfig's default."""
    from diagrams.default_controller import resolved_checkpoint, trained_time_step

    if variant_name is not None:
        checkpoint = resolved_checkpoint(variant_name, checkpoint)
    return trained_time_step(checkpoint)


def command_schedule_for(commands: str):
    """The CommandSchedule of --commands, or None for the random training distribution."""
    from diagrams.command_schedule import DEMO_SCHEDULE, load_schedule

    if commands == "demo":
        return DEMO_SCHEDULE
    if commands == "random":
        return None
    return load_schedule(commands)


def run_recorded(root, sim, context, config, seconds: float, tracking=None):
    """Simulate `root` from `context` for `seconds` (a fall does not stop it), the feet recorded every
    control period and, given a TrackingRecorder, the tracking at every check: (RunStats, FootHeightRecorder)."""
    from pydrake.systems.analysis import Simulator

    from diagrams.foot_heights import FootHeightRecorder
    from diagrams.monitor import run_monitored

    feet = FootHeightRecorder(root, sim)
    simulator = Simulator(root, context)
    # The feet every control period (a 10 ms tap is a swing too), from a monitor: extra AdvanceTo
    # stops would move the simulator's steps and with them, chaotically, every number it reports.
    simulator.set_monitor(feet.monitor(config.control_period))
    simulator.Initialize()
    stats = run_monitored(sim, simulator, seconds, stop_on_failure=False,
                          on_check=tracking.accumulate if tracking else None)
    return stats, feet


def run(args) -> int:
    import sys

    from diagrams.simulation import SimulationConfig, make_simulation_diagram
    from diagrams.standing import standing_joint_targets

    variant_name, checkpoint, note = choose_controller(args)
    if note:
        print(note, file=sys.stderr)
    schedule = command_schedule_for(args.commands) if variant_name is not None else None
    seconds = args.seconds if args.seconds is not None else (schedule.seconds if schedule is not None else 5.0)
    if not seconds > 0:
        raise ValueError(f"--seconds: must be > 0, got {seconds}")
    morphology = resolve_morphology(args.robot, args.sample, args.seed)
    time_step = args.time_step if args.time_step is not None else controller_time_step(variant_name, checkpoint)
    config = SimulationConfig(time_step=time_step, control_period=max(0.01, time_step))
    meshcat = None
    if args.meshcat or args.html:
        from pydrake.geometry import StartMeshcat

        meshcat = StartMeshcat()
    from models.terrain.factory import make_terrain

    terrain = make_terrain(args.terrain, sr=args.terrain_sr, seed=args.seed)
    tracking = None
    if variant_name is None:
        controller = "standing_pd"
        sim = make_simulation_diagram(morphology, config, terrain=terrain, meshcat=meshcat)
        root = sim.diagram
        context = root.CreateDefaultContext()
        sim.set_spawn_state(context)
        root.GetInputPort("joint_position_command").FixValue(context, standing_joint_targets(morphology))
    else:
        from diagrams.closed_loop import make_closed_loop
        from diagrams.tracking import TrackingRecorder

        networks, controller = _load_networks(variant_name, checkpoint, args.seed)
        loop = make_closed_loop(morphology, networks, variant_name, terrain, config, seed=args.seed, meshcat=meshcat,
                                command_schedule=schedule)
        sim, root = loop.sim, loop.diagram
        context = root.CreateDefaultContext()
        loop.set_initial_state(context, seed=args.seed)
        tracking = TrackingRecorder(root)
    if meshcat is not None and args.html:
        sim.meshcat_visualizer.StartRecording()
    stats, feet = run_recorded(root, sim, context, config, seconds, tracking)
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
        "variant": variant_name,
        "commands": None if variant_name is None else args.commands,
        "seed": args.seed,
        "sample": args.sample,
        "time_step": config.time_step,
        "simulated_seconds": stats.simulated_seconds,
        "wall_seconds": stats.wall_seconds,
        "real_time_factor": stats.real_time_factor,
        "final_base_height": stats.final_base_height,
        # Lowest base height above the ground under it over the run, and the steepest tilt: a gait that dips
        # (bounds) below the fall line (half the nominal height) shows here even where it comes back up.
        "min_base_height": stats.min_base_height,
        "max_tilt_deg": stats.max_tilt_deg,
        "nominal_base_height": stats.nominal_height,
        "fell": stats.fell,
        "falls": int(stats.fell),
        "failure": stats.failure or None,
        "failure_time": stats.failure_time if stats.fell else None,
        "html": str(args.html) if args.html else None,
        "meshcat_url": meshcat.web_url() if meshcat is not None else None,
    }
    until = stats.failure_time if stats.fell else float("inf")
    if tracking is not None:
        # Up to the fall, as ppal evaluate does: a robot lying on the ground tracks nothing.
        result["tracking"] = tracking.summary(schedule, until=until)
    # How high the feet swing (m, the bottom of each foot sphere above the terrain under it), per leg.
    result["foot_heights"] = feet.summary(schedule, until=until)
    human = (f"{morphology.name} on {sim.terrain.name} ({controller}): {stats.simulated_seconds:.2f} s simulated in "
             f"{stats.wall_seconds:.2f} s (x{stats.real_time_factor:.1f} real time), final base height "
             f"{stats.final_base_height:.3f} m (nominal {stats.nominal_height:.3f}), "
             + (f"FELL: {stats.failure} at {stats.failure_time:.2f} s" if stats.fell else "no fall"))
    if tracking is not None:
        human += "\n" + _tracking_table(result["tracking"])
    if args.html:
        human += f"\nreplay written to {args.html}"
    emit(result, args.json, human)
    return 0


def _tracking_table(tracking: dict) -> str:
    def f(x):
        return "-" if x is None else f"{x:.3f}"

    lines = ["tracking RMSE (command - base velocity, base frame):  v_x m/s  v_y m/s  v_yaw rad/s"]
    for row in tracking.get("phases", []):
        c = ", ".join(f"{x:g}" for x in row["command"])
        lines.append(f"  {row['name']:>8s} ({c}){'':<{max(0, 18 - len(c))}s}  {f(row['rmse_v_x']):>7s}  "
                     f"{f(row['rmse_v_y']):>7s}  {f(row['rmse_v_yaw']):>7s}")
    lines.append(f"  {'all':>8s} {'':22s}  {f(tracking['rmse_v_x']):>7s}  {f(tracking['rmse_v_y']):>7s}  "
                 f"{f(tracking['rmse_v_yaw']):>7s}")
    return "\n".join(lines)


def _load_networks(variant_name: str, checkpoint, seed: int):
    """(networks, description): the shared default rule of diagrams/default_controller.py."""
    from diagrams.default_controller import resolve_networks

    return resolve_networks(variant_name, checkpoint, seed, command="ppal simulate")
