"""`ppal robot-sim`: a simulated robot that speaks the deployment LCM (publishes state, runs joint commands)."""

from __future__ import annotations

import sys
import time

from diagrams.commands.output import add_json_flag, emit


def register(subparsers) -> None:
    from models.reference_robots import DEFAULT_ROBOT, REFERENCE_ROBOTS

    p = subparsers.add_parser("robot-sim", help="a simulated robot on LCM, the rehearsal target of `ppal deploy`",
                              description=__doc__.splitlines()[0])
    p.add_argument("--robot", default=DEFAULT_ROBOT,
                   help=f"reference robot ({', '.join(REFERENCE_ROBOTS)}) or a morphology YAML file "
                        f"(default {DEFAULT_ROBOT})")
    p.add_argument("--lcm-url", required=True,
                   help="LCM URL: memq:// (in-process), udpm://239.255.76.67:7667?ttl=0 (this host only) ...")
    p.add_argument("--seconds", type=float, default=None,
                   help="run this many seconds, then exit cleanly (default: until interrupted)")
    p.add_argument("--terrain", default="flat", help="terrain kind: flat, slope, stairs or hilly (default flat)")
    p.add_argument("--terrain-sr", type=float, default=0.1, help="terrain sampling range in (0, 1] (default 0.1)")
    p.add_argument("--seed", type=int, default=0, help="seed of the terrain and the scan noise (default 0)")
    p.add_argument("--time-step", type=float, default=None,
                   help="physics step in s (default RobotSimConfig's 0.001: a robot's physics is not a coarse step's; "
                        "the shipped MorAL+ trained at 1 ms, and the 5 ms PPAL gait stands still here, as it may on "
                        "a robot)")
    p.add_argument("--heightmap", action="store_true", help="also publish the noisy height scan (for ppal)")
    p.add_argument("--realtime-rate", type=float, default=1.0,
                   help="simulated seconds per wall second (default 1: like a robot)")
    add_json_flag(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator

    from diagrams.commands.simulate import resolve_morphology
    from hardware_interface.messages import check_lcm_url
    from hardware_interface.robot_sim import RobotSimConfig, make_robot_sim
    from models.kinematics import nominal_standing_height
    from models.terrain.factory import make_terrain

    check_lcm_url(args.lcm_url)
    if args.seconds is not None and not args.seconds > 0:
        raise ValueError(f"--seconds: must be > 0, got {args.seconds}")
    if not args.realtime_rate > 0:
        raise ValueError(f"--realtime-rate: must be > 0, got {args.realtime_rate}")
    morphology = resolve_morphology(args.robot, None, args.seed)
    step = RobotSimConfig.time_step if args.time_step is None else args.time_step
    config = RobotSimConfig(time_step=step, state_period=max(0.01, step),
                            publish_heightmap=args.heightmap)
    lcm = DrakeLcm(args.lcm_url)
    robot = make_robot_sim(morphology, lcm, make_terrain(args.terrain, sr=args.terrain_sr, seed=args.seed),
                           config, seed=args.seed)
    context = robot.diagram.CreateDefaultContext()
    robot.set_initial_state(context)
    simulator = Simulator(robot.diagram, context)
    simulator.set_target_realtime_rate(args.realtime_rate)
    simulator.Initialize()
    start, interrupted = time.monotonic(), False
    state_port = robot.diagram.GetOutputPort("robot_state")
    try:
        while args.seconds is None or context.get_time() < args.seconds - 1e-9:
            target = context.get_time() + 1.0 if args.seconds is None else min(args.seconds, context.get_time() + 1.0)
            simulator.AdvanceTo(target)
            counts = robot.counters(context)
            print(f"ppal robot-sim: t={context.get_time():.2f} s base z={state_port.Eval(context)[6]:.3f} m "
                  f"states sent {counts['states_sent']}, commands {counts['commands_received']}, "
                  f"timeout steps {counts['timeout_steps']}", file=sys.stderr)
    except KeyboardInterrupt:
        interrupted = True
    counts = robot.counters(context)
    z = float(state_port.Eval(context)[6])
    result = {
        "robot": morphology.name, "lcm_url": args.lcm_url, "simulated_seconds": context.get_time(),
        "wall_seconds": time.monotonic() - start, "interrupted": interrupted,
        "messages_sent": {"robot_state": counts["states_sent"]},
        "messages_received": {"joint_command": counts["commands_received"]},
        "rejected": {"malformed": counts["rejected_malformed"], "invalid": counts["rejected_invalid"]},
        "timeout_steps": counts["timeout_steps"], "final_mode": robot.driver_mode(context),
        "final_base_height": z, "nominal_base_height": nominal_standing_height(morphology),
    }
    emit(result, args.json, f"{morphology.name} robot-sim on {args.lcm_url}: {context.get_time():.2f} s, "
                            f"{counts['states_sent']} states sent, {counts['commands_received']} commands received "
                            f"({counts['rejected_malformed'] + counts['rejected_invalid']} rejected), final driver "
                            f"mode {result['final_mode']}, base z {z:.3f} m")
    return 0
