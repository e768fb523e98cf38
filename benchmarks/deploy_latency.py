"""Deployment tick latency: robot state message in -> joint command message out, in-process at 100 Hz.

The hardware Diagram (state receiver, moral_plus controller, safety supervisor, command
sender, Drake LCM subscriber/publisher systems) on a memq:// LCM, driven by the
HardwareLoop exactly as `ppal deploy` runs it. Each tick: encode and publish a robot
state (a1 near its nominal pose, seeded noise, utime k * 10 ms), then time from the
publish to the decoded command in hand (LCM dispatch, subscriber updates, the 100 Hz
policy update, supervisor, publish). Baseline in the same run: the controller's
discrete update alone on fixed inputs (as benchmarks/closed_loop.py times it).
"""

from __future__ import annotations

import time

import numpy as np
from pydrake.lcm import DrakeLcm

from benchmarks.common import machine, parser, report
from diagrams.controller import make_controller
from hardware_interface.hardware_diagram import HardwareConfig, make_hardware_diagram
from hardware_interface.lcmtypes import joint_command_t
from hardware_interface.messages import Channels, make_robot_state
from hardware_interface.realtime_loop import HardwareLoop
from hardware_interface.safety_supervisor import SupervisorConfig
from models.reference_robots import reference_robot
from systems.networks import make_networks

VARIANT = "moral_plus"


def deploy_tick_us(morphology, networks, ticks: int, seed: int = 0) -> dict:
    lcm, channels = DrakeLcm("memq://"), Channels()
    config = HardwareConfig(supervisor=SupervisorConfig(require_operator=False, soft_start_duration=0.2))
    loop = HardwareLoop(make_hardware_diagram(morphology, networks, VARIANT, lcm, config), lcm)
    received = []
    lcm.Subscribe(channels.joint_command, lambda data: received.append(joint_command_t.decode(data)))
    rng = np.random.default_rng(seed)
    qn = np.asarray(morphology.nominal_q)
    times = np.empty(ticks)
    for k in range(ticks):
        msg = make_robot_state(k * 10_000, k + 1, [1, 0, 0, 0], rng.normal(0, 0.1, 3), qn + rng.normal(0, 0.02, 12),
                               rng.normal(0, 0.3, 12), np.zeros(12))
        start = time.perf_counter()
        lcm.Publish(channels.robot_state, msg.encode())
        if not loop.spin_once():
            raise RuntimeError("the loop did not tick on a robot state")
        lcm.HandleSubscriptions(0)  # deliver the command to our subscriber
        times[k] = time.perf_counter() - start
        if len(received) != k + 1 or received[-1].state_seq != k + 1:
            raise RuntimeError(f"tick {k}: no command answering state {k + 1}")
    running = sum(1 for c in received if c.mode == joint_command_t.MODE_PD)
    return {"ticks": ticks, "policy_ticks": running, "final_mode": loop.status()["mode_name"],
            "p50_us": float(np.percentile(times, 50) * 1e6), "p99_us": float(np.percentile(times, 99) * 1e6),
            "max_us": float(times.max() * 1e6)}


def controller_update_us(morphology, networks, ticks: int, seed: int = 0) -> dict:
    """The controller Diagram alone in a Simulator: one 100 Hz periodic update per AdvanceTo."""
    from pydrake.systems.analysis import Simulator

    controller = make_controller(networks, VARIANT, morphology.nominal_q)
    context = controller.CreateDefaultContext()
    controller.GetInputPort("velocity_command").FixValue(context, [0.0, 0.0, 0.0])
    simulator = Simulator(controller, context)
    simulator.Initialize()
    rng = np.random.default_rng(seed)
    qn = np.asarray(morphology.nominal_q)
    times = np.empty(ticks)
    for k in range(ticks):
        controller.GetInputPort("proprioception").FixValue(context, np.concatenate(
            [[1, 0, 0, 0], rng.normal(0, 0.1, 3), qn + rng.normal(0, 0.02, 12), rng.normal(0, 0.3, 12)]))
        start = time.perf_counter()
        simulator.AdvanceTo(k * 0.01 + 0.5e-6)  # runs the periodic update at k * 10 ms
        controller.GetOutputPort("joint_position_command").Eval(context)
        times[k] = time.perf_counter() - start
    return {"ticks": ticks, "p50_us": float(np.percentile(times, 50) * 1e6),
            "p99_us": float(np.percentile(times, 99) * 1e6)}


def main(argv=None) -> None:
    p = parser(__doc__.splitlines()[0])
    p.add_argument("--robot", default="a1")
    p.add_argument("--ticks", type=int, default=3000, help="ticks at 100 Hz of diagram time (default 3000 = 30 s)")
    args = p.parse_args(argv)
    morphology = reference_robot(args.robot)
    networks = make_networks(VARIANT, 0)
    deploy = deploy_tick_us(morphology, networks, args.ticks)
    baseline = controller_update_us(morphology, networks, args.ticks)
    report({"benchmark": "deploy_latency", "robot": args.robot, "variant": VARIANT, "machine": machine(),
            "deploy_tick": deploy, "controller_update_baseline": baseline,
            "p50_ratio_to_baseline": deploy["p50_us"] / baseline["p50_us"]}, args.json)


if __name__ == "__main__":
    main()
