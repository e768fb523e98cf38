import numpy as np
import pytest
import torch

from hardware_interface.lcmtypes import joint_command_t as J
from hardware_interface.lcmtypes import operator_command_t as O
from hardware_interface.safety_supervisor import SupervisorConfig
from tests.hardware_harness import Harness, make_networks

PERIOD_US = 10_000


def run_to_running(h: Harness, ticks: int = 60, operator: bool = False) -> int:
    """States (and RUN heartbeats) until the soft start is over; returns the next utime."""
    for k in range(ticks):
        if operator:
            h.publish_operator(O.REQUEST_RUN)
        h.step(k * PERIOD_US)
    assert h.status()["mode_name"] == "running", h.status()
    return ticks * PERIOD_US


def test_placeholder_message_is_never_acted_on():
    h = Harness(require_operator=False)
    h.loop.tick(0.0)  # a tick before any robot state: Drake's subscriber holds its all-zero message
    cmd = h.last_command()
    s = h.status()
    assert cmd.mode == J.MODE_DAMP and s["mode_name"] == "waiting"
    assert s["states_accepted"] == 0 and s["rejected_invalid"] == s["rejected_joint_count"] == 0
    assert s["latched_faults"] == 0


@pytest.mark.parametrize("kind, counter, fault", [
    ("nan", "rejected_invalid", "state_invalid"),
    ("short", "rejected_joint_count", "state_joint_count"),
    ("stale_utime", "rejected_utime", "state_utime"),
    ("out_of_range", "rejected_invalid", "state_invalid"),
])
def test_bad_state_is_rejected_counted_and_damps(kind, counter, fault):
    h = Harness(require_operator=False, soft_start_duration=0.1)
    utime = run_to_running(h, 15)
    if kind == "nan":
        cmd = h.step(utime, nan=True)
    elif kind == "short":
        cmd = h.step(utime, n_joints=11)
    elif kind == "out_of_range":
        q = h.nominal.copy()
        q[2] = h.morphology.joint_upper[2] + 1.0
        cmd = h.step(utime, q=q)
    else:
        cmd = h.step(utime - 3 * PERIOD_US)  # older than the last accepted state
    s = h.status()
    assert s[counter] == 1 and s["states_accepted"] == 15
    assert fault in s["latched_fault_names"] and s["mode_name"] == "damping"
    assert cmd.mode == J.MODE_DAMP and all(np.isfinite(cmd.q_des)) and max(cmd.kp) == 0
    # Latched: good states afterwards keep damping until an operator reset.
    assert h.step(utime + PERIOD_US).mode == J.MODE_DAMP
    assert fault in h.status()["latched_fault_names"]


def test_stopped_state_stream_damps_on_the_tick_after_the_limit():
    h = Harness(require_operator=False, soft_start_duration=0.1)
    run_to_running(h, 15)
    limit = SupervisorConfig().stale_limit
    modes = []
    for _ in range(4):  # no more states: the loop's watchdog ticks one period at a time
        h.loop.watchdog_tick()
        modes.append((round(h.status()["state_age"], 6), h.last_command().mode))
    ages = [a for a, _ in modes]
    assert ages == pytest.approx([0.01, 0.02, 0.03, 0.04], abs=1e-5)
    assert [m for a, m in modes if a <= limit + 1e-6] == [J.MODE_PD, J.MODE_PD]
    assert [m for a, m in modes if a > limit + 1e-6] == [J.MODE_DAMP, J.MODE_DAMP]
    assert "state_stale" in h.status()["latched_fault_names"]


def test_estop_damps_within_one_tick_and_reset_soft_starts_again():
    h = Harness(soft_start_duration=0.1)
    utime = run_to_running(h, 15, operator=True)
    h.publish_operator(O.REQUEST_ESTOP)
    cmd = h.step(utime)
    assert cmd.mode == J.MODE_DAMP and "estop" in h.status()["latched_fault_names"]
    h.publish_operator(O.REQUEST_RUN)
    assert h.step(utime + PERIOD_US).mode == J.MODE_DAMP  # latched until reset
    h.publish_operator(O.REQUEST_RESET)
    cmd = h.step(utime + 2 * PERIOD_US)
    assert h.status()["mode_name"] == "soft_start" and h.status()["latched_faults"] == 0
    assert cmd.mode == J.MODE_HOLD


def test_operator_heartbeat_loss_damps():
    h = Harness(soft_start_duration=0.1, operator_timeout=0.05)
    utime = run_to_running(h, 15, operator=True)
    seen = []
    for k in range(1, 9):  # states keep coming, heartbeats stopped at the last RUN
        cmd = h.step(utime + k * PERIOD_US)
        seen.append((h.status()["operator_age"], cmd.mode))
    fresh = [m for a, m in seen if a <= 0.05 + 1e-6]
    lost = [m for a, m in seen if a > 0.05 + 1e-6]
    assert len(fresh) == 4 and set(fresh) == {J.MODE_PD}  # ages 0.02 .. 0.05 s
    assert len(lost) == 4 and set(lost) == {J.MODE_DAMP}  # the first tick past the timeout damps
    assert "operator_timeout" in h.status()["latched_fault_names"]


def test_without_operator_messages_it_waits_in_damping():
    h = Harness()  # operator required, none sent
    for k in range(5):
        cmd = h.step(k * PERIOD_US)
    assert cmd.mode == J.MODE_DAMP and h.status()["mode_name"] == "waiting" and h.status()["latched_faults"] == 0


def test_soft_start_never_exceeds_its_ramp_rate():
    duration = 0.3
    h = Harness(require_operator=False, soft_start_duration=duration, soft_start_gain_scale=0.3)
    q0 = h.nominal + np.array([0.2, -0.3, 0.4] * 4)  # a robot lying off its nominal pose
    targets, gains = [], []
    for k in range(40):
        cmd = h.step(k * PERIOD_US, q=q0)
        if h.status()["mode_name"] != "soft_start":
            break  # the policy took over: its steps are the velocity clamp's business
        targets.append(np.asarray(cmd.q_des))
        gains.append(cmd.kp[0])
    rate = np.abs(h.nominal - q0) / duration * 0.01
    steps = np.abs(np.diff(np.asarray(targets), axis=0))
    assert len(targets) >= 30 and np.all(steps <= rate + 1e-9)
    assert np.max(steps) > 0.5 * np.max(rate)  # it does ramp
    np.testing.assert_allclose(targets[0], np.clip(q0, h.morphology.joint_lower, h.morphology.joint_upper))
    assert gains[0] == pytest.approx(0.3 * h.morphology.kp[0]) and all(np.diff(gains) >= 0)


def test_nan_policy_output_is_never_forwarded():
    networks = make_networks("moral_plus", 0)
    with torch.no_grad():
        networks.actor.mlp.linear_layers()[-1].bias[3] = float("nan")
    h = Harness(networks, require_operator=False, soft_start_duration=0.1)
    cmds = [h.step(k * PERIOD_US) for k in range(15)]
    assert all(np.all(np.isfinite(c.q_des)) for c in cmds)
    assert [c.mode for c in cmds][-1] == J.MODE_DAMP and J.MODE_PD not in [c.mode for c in cmds]
    assert "policy_invalid" in h.status()["latched_fault_names"]


def test_commands_respect_joint_velocity_and_torque_limits():
    networks = make_networks("moral_plus", 0)
    with torch.no_grad():  # an actor that asks for large targets: the clamps must hold them
        networks.actor.mlp.linear_layers()[-1].bias.copy_(torch.tensor([1.2, -1.2, 1.2] * 4))
    h = Harness(networks, require_operator=False, soft_start_duration=0.05)
    m = h.morphology
    rng = np.random.default_rng(1)
    previous = None
    for k in range(40):
        q = h.nominal + rng.normal(0, 0.05, 12)
        qd = rng.normal(0, 1.0, 12)
        cmd = h.step(k * PERIOD_US, q=q, qd=qd)
        q_des, kp, kd = (np.asarray(x) for x in (cmd.q_des, cmd.kp, cmd.kd))
        assert np.all(q_des >= np.asarray(m.joint_lower) - 1e-12) and np.all(q_des <= np.asarray(m.joint_upper) + 1e-12)
        assert np.all(np.abs(kp * (q_des - q) - kd * qd) <= np.asarray(m.torque_limit) + 1e-9)
        if previous is not None and cmd.mode != J.MODE_DAMP:
            assert np.all(np.abs(q_des - previous) <= np.asarray(m.velocity_limit) * 0.01 + 1e-9)
        previous = q_des
    assert h.status()["mode_name"] == "running" and cmd.mode == J.MODE_PD


def test_config_errors_name_the_field():
    for kwargs, field in (({"soft_start_duration": 0}, "soft_start_duration"),
                          ({"stale_state_limit": -1}, "stale_state_limit"),
                          ({"soft_start_gain_scale": 2}, "soft_start_gain_scale")):
        with pytest.raises(ValueError, match=field):
            SupervisorConfig(**kwargs)
