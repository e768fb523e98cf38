"""`ppal deploy`: the controller Diagram on a robot over LCM, behind the safety supervisor."""

from __future__ import annotations

import sys
from pathlib import Path

from diagrams.commands.output import add_json_flag, emit


def register(subparsers) -> None:
    from diagrams.default_controller import DEFAULT_VARIANT
    from models.reference_robots import DEFAULT_ROBOT

    p = subparsers.add_parser("deploy", help="run the controller against a robot (or `ppal robot-sim`) over LCM",
                              description=__doc__.splitlines()[0])
    p.add_argument("--lcm-url", default=None,
                   help="LCM URL: memq://, udpm://239.255.76.67:7667?ttl=0, ... (required unless --replay)")
    p.add_argument("--checkpoint", type=Path, default=None,
                   help="controller checkpoint (default: as `ppal simulate`: checkpoints/<variant>/policy.pt "
                        "when shipped, else untrained networks, with a warning)")
    p.add_argument("--variant", default=DEFAULT_VARIANT, help=f"controller variant (default {DEFAULT_VARIANT})")
    p.add_argument("--robot", default=DEFAULT_ROBOT, help=f"the robot's morphology (default {DEFAULT_ROBOT})")
    p.add_argument("--seed", type=int, default=0, help="seed of untrained networks (default 0)")
    p.add_argument("--seconds", type=float, default=None,
                   help="run this many seconds, then exit cleanly (default: until interrupted)")
    p.add_argument("--soft-start", type=float, default=1.0, help="soft-start ramp duration in s (default 1)")
    p.add_argument("--soft-start-gain", type=float, default=0.3,
                   help="gains at the start of the soft start, fraction of the robot's (default 0.3)")
    p.add_argument("--stale-limit", type=float, default=None,
                   help="robot state older than this (s) -> damping (default: 2 control periods)")
    p.add_argument("--operator-timeout", type=float, default=0.5,
                   help="operator heartbeat timeout in s (default 0.5)")
    p.add_argument("--no-operator", action="store_true",
                   help="do not require operator commands (no heartbeat check; velocity from --velocity)")
    p.add_argument("--velocity", type=float, nargs=3, default=(0.0, 0.0, 0.0), metavar=("VX", "VY", "WZ"),
                   help="velocity command with --no-operator (default 0 0 0)")
    p.add_argument("--joint-order", default="policy", help="joint order of the robot's messages: policy or unitree")
    p.add_argument("--record", type=Path, default=None, metavar="LOG",
                   help="record every message of the run to this LCM log (lcm-logger format)")
    p.add_argument("--replay", type=Path, default=None, metavar="LOG",
                   help="offline: feed a recorded LCM log through the controller instead of a live robot")
    p.add_argument("--replay-out", type=Path, default=None, metavar="LOG",
                   help="with --replay: write the replayed commands to this LCM log")
    add_json_flag(p)
    p.set_defaults(func=run)


def _config(args):
    from hardware_interface.hardware_diagram import HardwareConfig
    from hardware_interface.safety_supervisor import SupervisorConfig

    supervisor = SupervisorConfig(soft_start_duration=args.soft_start, soft_start_gain_scale=args.soft_start_gain,
                                  stale_state_limit=args.stale_limit,
                                  operator_timeout=args.operator_timeout, require_operator=not args.no_operator)
    return HardwareConfig(supervisor=supervisor, joint_order=args.joint_order, velocity_command=tuple(args.velocity))


def run(args) -> int:
    from pydrake.lcm import DrakeLcm

    from diagrams.commands.simulate import resolve_morphology
    from diagrams.default_controller import resolve_networks
    from hardware_interface.hardware_diagram import make_hardware_diagram
    from hardware_interface.messages import check_lcm_url
    from hardware_interface.realtime_loop import HardwareLoop
    from hardware_interface.recording import LcmRecorder, replay_log

    if args.seconds is not None and not args.seconds > 0:
        raise ValueError(f"--seconds: must be > 0, got {args.seconds}")
    if args.replay is None and args.lcm_url is None:
        raise ValueError("--lcm-url: required (unless --replay LOG)")
    if args.replay_out is not None and args.replay is None:
        raise ValueError("--replay-out: needs --replay")
    if args.lcm_url is not None:
        check_lcm_url(args.lcm_url)
    config = _config(args)
    morphology = resolve_morphology(args.robot, None, args.seed)
    networks, controller = resolve_networks(args.variant, args.checkpoint, args.seed, command="ppal deploy")

    def make_loop(drake_lcm):
        return HardwareLoop(make_hardware_diagram(morphology, networks, args.variant, drake_lcm, config), drake_lcm)

    if args.replay is not None:
        replay = replay_log(args.replay, make_loop, config.channels, args.replay_out)
        result = {"replay": str(args.replay), "controller": controller, "robot": morphology.name,
                  "events": replay.events, "commands_replayed": len(replay.replayed),
                  "commands_recorded": len(replay.recorded), "max_command_difference": replay.max_difference(),
                  "replay_out": str(args.replay_out) if args.replay_out else None, **replay.summary}
        diff = result["max_command_difference"]
        emit(result, args.json, f"replayed {args.replay}: {replay.events} events, {len(replay.replayed)} commands "
                                f"({len(replay.recorded)} in the log; largest difference "
                                f"{'n/a' if diff is None else f'{diff:.3g}'}), final mode {result['final_mode']}")
        return 0

    lcm = DrakeLcm(args.lcm_url)
    recorder = LcmRecorder(lcm, args.record) if args.record is not None else None
    loop = make_loop(lcm)
    interrupted = False

    def status_line(s):
        print(f"ppal deploy: t={s['time']:.2f} mode {s['mode_name']} faults {s['latched_fault_names'] or '-'} "
              f"state age {s['state_age']:.3f} s, states {s['states_accepted']}, commands {s['commands_sent']}",
              file=sys.stderr)

    try:
        loop.run(args.seconds, on_status=status_line)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        if recorder is not None:
            recorder.close()
    result = {"lcm_url": args.lcm_url, "controller": controller, "robot": morphology.name,
              "interrupted": interrupted, "record": str(args.record) if args.record else None, **loop.summary()}
    emit(result, args.json, f"deploy {controller} on {args.lcm_url}: final mode {result['final_mode']}, "
                            f"{result['states_accepted']} states accepted, "
                            f"{result['messages_sent']['joint_command']} commands sent, rejected {result['rejected']}, "
                            f"faults {result['latched_faults'] or 'none'}")
    return 0
