import json

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from diagrams.cli import main
from hardware_interface.hardware_diagram import HardwareConfig, make_hardware_diagram
from hardware_interface.lcmtypes import joint_command_t as J
from hardware_interface.lcmtypes import operator_command_t as O
from hardware_interface.realtime_loop import HardwareLoop
from hardware_interface.recording import LcmRecorder, replay_log
from hardware_interface.robot_sim import make_robot_sim
from hardware_interface.safety_supervisor import SupervisorConfig
from models.kinematics import nominal_standing_height
from systems.networks import make_networks
from tests.hardware_harness import VARIANT, Harness


@pytest.fixture(scope="module")
def standing_run(tmp_path_factory):
    """robot-sim + deploy on one memq LCM, stepped in lockstep for 5 s, recorded to a log."""
    log = tmp_path_factory.mktemp("lcm") / "run.lcmlog"
    h = Harness(soft_start_duration=0.5, soft_start_gain_scale=0.6)  # untrained moral_plus networks of seed 0, operator required
    recorder = LcmRecorder(h.lcm, log)
    robot = make_robot_sim(h.morphology, h.lcm)
    context = robot.diagram.CreateDefaultContext()
    robot.set_initial_state(context)
    simulator = Simulator(robot.diagram, context)
    simulator.Initialize()
    heights = []
    for k in range(501):
        simulator.AdvanceTo(k * 0.01)  # publishes the robot state at t = k * 10 ms
        h.publish_operator(O.REQUEST_RUN)
        assert h.loop.spin_once()
        heights.append(robot.diagram.GetOutputPort("robot_state").Eval(context)[6])
    h.lcm.HandleSubscriptions(0)
    recorder.close()
    return h, robot, context, np.asarray(heights), log


def test_closed_loop_keeps_the_robot_standing_five_seconds(standing_run):
    h, robot, context, heights, _ = standing_run
    nominal = nominal_standing_height(h.morphology)
    s = h.status()
    assert s["mode_name"] == "running" and s["latched_faults"] == 0
    assert s["states_accepted"] == 501 and s["rejected_invalid"] == s["rejected_joint_count"] == 0
    # Standing: never below 60 % of the nominal height (the low-gain soft start sags), upright, and
    # still in the last second at >= 80 % (nominal-pose PD targets sag by tau_g / K_p: diagrams/standing.py).
    assert np.min(heights) > 0.6 * nominal and heights[-1] > 0.8 * nominal
    assert np.ptp(heights[-100:]) < 0.01
    quat = robot.diagram.GetOutputPort("robot_state").Eval(context)[0:4]
    assert 1 - 2 * (quat[1] ** 2 + quat[2] ** 2) > 0.95  # base z axis within ~18 degrees of vertical
    modes = [c.mode for c in h.commands]
    assert modes[0] == J.MODE_HOLD and modes[-1] == J.MODE_PD  # soft start, then the policy
    counts = robot.counters(context)
    assert counts["commands_received"] >= 500 and counts["rejected_malformed"] == counts["rejected_invalid"] == 0
    assert counts["timeout_steps"] == 0
    # Each command answers the state it was computed from, at that state's utime.
    assert [c.state_seq for c in h.commands[:5]] == [1, 2, 3, 4, 5]
    assert h.commands[10].utime == 100_000


def test_recorded_log_replays_and_reproduces_the_commands(standing_run):
    h, _, _, _, log = standing_run

    def make_loop(drake_lcm):
        hw = make_hardware_diagram(h.morphology, make_networks(VARIANT, 0), VARIANT, drake_lcm,
                                   HardwareConfig(supervisor=SupervisorConfig(soft_start_duration=0.5,
                                                                            soft_start_gain_scale=0.6)))
        return HardwareLoop(hw, drake_lcm)

    result = replay_log(log, make_loop)
    assert len(result.recorded) == len(h.commands) == 501
    assert len(result.replayed) == 501
    assert result.max_difference() == 0.0
    assert result.summary["final_mode"] == "running"


def test_deploy_replay_cli(standing_run, tmp_path, capsys):
    _, _, _, _, log = standing_run
    out = tmp_path / "replayed.lcmlog"
    # The networks that were recorded (untrained, seed 0), named explicitly: the default would be the
    # shipped checkpoint once one exists.
    from systems.checkpoint import save_checkpoint
    checkpoint = tmp_path / "seed0.pt"
    save_checkpoint(checkpoint, make_networks(VARIANT, 0), config={})
    assert main(["deploy", "--replay", str(log), "--checkpoint", str(checkpoint), "--soft-start", "0.5",
                 "--soft-start-gain", "0.6", "--replay-out", str(out), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["commands_replayed"] == result["commands_recorded"] == 501
    assert result["max_command_difference"] == 0.0 and result["final_mode"] == "running"
    assert out.stat().st_size > 0


def test_state_stream_stop_makes_the_robot_damp(standing_run):
    h = standing_run[0]
    before = len(h.commands)
    for _ in range(3):
        h.loop.watchdog_tick()
    h.lcm.HandleSubscriptions(0)
    assert [c.mode for c in h.commands[before:]] == [J.MODE_PD, J.MODE_PD, J.MODE_DAMP]


def test_no_catch_up_burst_after_a_stall():
    h = Harness(require_operator=False, soft_start_duration=0.1)
    policy = h.hardware.controller.GetSubsystemByName("policy")
    policy_context = policy.GetMyContextFromRoot(h.loop.context)

    def policy_updates():
        return policy_context.get_discrete_state(3).value()[1]  # the Policy's [seed, counter] group

    for k in range(10):
        h.step(k * 10_000)
    assert policy_updates() == 10
    h.step(2_000_000)  # the next state 1.9 s later (the process or the link stalled)
    assert policy_updates() <= 11 and h.loop.time == pytest.approx(2.0)
    assert h.loop.counters.time_jumps == 1 and h.status()["ticks"] == 11


def test_cli_robot_sim_and_deploy_run_for_a_fixed_time(capsys):
    assert main(["robot-sim", "--lcm-url", "memq://", "--seconds", "0.1", "--realtime-rate", "0", "--json"]) == 2
    capsys.readouterr()
    assert main(["robot-sim", "--lcm-url", "memq://", "--seconds", "0.1", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["messages_sent"]["robot_state"] == 11 and result["final_mode"] == "damp_none"
    assert main(["deploy", "--lcm-url", "memq://", "--seconds", "0.05", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["final_mode"] == "waiting" and result["messages_received"]["robot_state"] == 0
    assert main(["deploy", "--lcm-url", "bogus://", "--seconds", "0.05"]) == 2
    assert "--lcm-url" in capsys.readouterr().err



@pytest.mark.parametrize("publish_heightmap", [True, False])
def test_ppal_deployment_needs_the_heightmap_stream(publish_heightmap):
    """PPAL reads Hn over LCM: with robot-sim's scans it runs; without them the supervisor damps
    and latches the heightmap fault."""
    from pydrake.lcm import DrakeLcm

    from hardware_interface.messages import Channels, fault_names, make_operator_command
    from hardware_interface.robot_sim import RobotSimConfig
    from models.reference_robots import reference_robot

    morphology, lcm, channels = reference_robot("a1"), DrakeLcm("memq://"), Channels()
    config = HardwareConfig(supervisor=SupervisorConfig(soft_start_duration=0.3, soft_start_gain_scale=0.6,
                                                        heightmap_timeout=0.5))
    loop = HardwareLoop(make_hardware_diagram(morphology, make_networks("ppal", 0), "ppal", lcm, config), lcm)
    commands = []
    lcm.Subscribe(channels.joint_command, lambda d: commands.append(J.decode(d)))
    robot = make_robot_sim(morphology, lcm, config=RobotSimConfig(publish_heightmap=publish_heightmap))
    context = robot.diagram.CreateDefaultContext()
    robot.set_initial_state(context)
    simulator = Simulator(robot.diagram, context)
    simulator.Initialize()
    for k in range(121):
        simulator.AdvanceTo(k * 0.01)
        lcm.Publish(channels.operator_command, make_operator_command(0, k + 1, (0, 0, 0), O.REQUEST_RUN).encode())
        assert loop.spin_once()
    lcm.HandleSubscriptions(0)
    status = loop.status()
    if publish_heightmap:
        assert status["mode_name"] == "running" and status["latched_faults"] == 0
        assert commands[-1].mode == J.MODE_PD
    else:
        assert status["mode_name"] == "damping" and "heightmap" in fault_names(status["latched_faults"])
        assert commands[-1].mode == J.MODE_DAMP
