import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hardware_interface.joint_order import VENDOR_JOINT_ORDERS, from_policy_order, to_policy_order
from hardware_interface.lcmtypes import (
    LCM_SOURCES,
    LCMTYPES_DIR,
    heightmap_t,
    joint_command_t,
    operator_command_t,
    robot_state_t,
    supervisor_status_t,
)
from hardware_interface.messages import (
    check_lcm_url,
    joint_command_arrays,
    make_heightmap,
    make_joint_command,
    make_operator_command,
    make_robot_state,
)
from models.morphology import JOINT_NAMES


def _lcm_gen() -> str:
    exe = Path(sys.executable).with_name("lcm-gen")
    if exe.exists():
        return str(exe)
    found = shutil.which("lcm-gen")
    if found is None:
        pytest.fail("lcm-gen (from the lcm package, a project dependency) is not installed")
    return found


def test_committed_bindings_match_lcm_gen_output(tmp_path):
    assert {p.stem for p in LCM_SOURCES} == {"robot_state_t", "joint_command_t", "operator_command_t",
                                             "heightmap_t", "supervisor_status_t"}
    subprocess.run([_lcm_gen(), "--python", "--ppath", str(tmp_path), *map(str, LCM_SOURCES)], check=True)
    generated = sorted(p.name for p in (tmp_path / "ppal_lcm").glob("*.py"))
    committed = sorted(p.name for p in (LCMTYPES_DIR / "ppal_lcm").glob("*.py"))
    assert generated == committed
    for name in generated:
        assert (tmp_path / "ppal_lcm" / name).read_text() == (LCMTYPES_DIR / "ppal_lcm" / name).read_text(), (
            f"{name} is stale: rerun lcm-gen (see hardware_interface/lcmtypes/__init__.py)")


def test_every_message_carries_utime_and_seq():
    for t in (robot_state_t, joint_command_t, operator_command_t, heightmap_t, supervisor_status_t):
        assert {"utime", "seq"} <= set(t.__slots__), t.__name__


def test_robot_state_round_trip():
    rng = np.random.default_rng(0)
    q, qd, tau = rng.normal(size=(3, 12))
    msg = make_robot_state(123456, 7, [1, 0, 0, 0], [0.1, -0.2, 0.3], q, qd, tau, [True, False, True, True])
    back = robot_state_t.decode(msg.encode())
    assert (back.utime, back.seq, back.num_joints, back.num_feet) == (123456, 7, 12, 4)
    np.testing.assert_array_equal(np.asarray(back.q), q)
    np.testing.assert_array_equal(np.asarray(back.tau), tau)
    assert list(back.foot_contact) == [True, False, True, True]
    unknown = robot_state_t.decode(make_robot_state(1, 1, [1, 0, 0, 0], [0, 0, 0], q, qd, tau).encode())
    assert unknown.num_feet == 0


def test_joint_command_operator_heightmap_round_trip():
    arrays = {k: np.arange(12) * (i + 1) * 0.1 for i, k in enumerate(("q_des", "qd_des", "kp", "kd", "tau_ff"))}
    cmd = joint_command_t.decode(make_joint_command(5, 2, 9, joint_command_t.MODE_PD, **arrays).encode())
    assert (cmd.utime, cmd.seq, cmd.state_seq, cmd.mode) == (5, 2, 9, joint_command_t.MODE_PD)
    for k, v in joint_command_arrays(cmd).items():
        np.testing.assert_array_equal(v, arrays[k])
    op = operator_command_t.decode(make_operator_command(3, 4, [0.5, -0.1, 0.2],
                                                         operator_command_t.REQUEST_ESTOP).encode())
    assert op.mode_request == operator_command_t.REQUEST_ESTOP and list(op.velocity_command) == [0.5, -0.1, 0.2]
    hm = heightmap_t.decode(make_heightmap(8, 1, np.linspace(-1, 1, 108)).encode())
    assert hm.num_points == 108 and hm.heights[-1] == 1.0


def test_supervisor_status_round_trip():
    msg = supervisor_status_t()
    msg.utime, msg.seq, msg.mode = 10, 3, supervisor_status_t.MODE_DAMPING
    msg.latched_faults = supervisor_status_t.FAULT_ESTOP | supervisor_status_t.FAULT_STATE_STALE
    msg.state_age, msg.rejected_joint_count = 0.03, 2
    back = supervisor_status_t.decode(msg.encode())
    assert back.latched_faults == 40 and back.state_age == 0.03 and back.rejected_joint_count == 2


@pytest.mark.parametrize("field, kwargs", [
    ("q", {"q": np.zeros(11)}), ("gyro", {"gyro": [0, 0]}), ("quaternion", {"quaternion": [1, 0, 0, np.nan]}),
    ("foot_contact", {"foot_contact": [1, 0]}), ("utime", {"utime": -1}),
])
def test_robot_state_refuses_bad_fields(field, kwargs):
    args = {"utime": 1, "seq": 1, "quaternion": [1, 0, 0, 0], "gyro": [0, 0, 0], "q": np.zeros(12),
            "qd": np.zeros(12), "tau": np.zeros(12)}
    args.update(kwargs)
    with pytest.raises(ValueError, match=field):
        make_robot_state(**args)


def test_over_long_arrays_are_refused_not_truncated():
    with pytest.raises(ValueError, match="q_des: expected 12 values, got 13"):
        make_joint_command(1, 1, 1, joint_command_t.MODE_PD, np.zeros(13), *np.zeros((4, 12)))
    with pytest.raises(ValueError, match="mode"):
        make_joint_command(1, 1, 1, 0, *np.zeros((5, 12)))
    with pytest.raises(ValueError, match="mode_request"):
        make_operator_command(1, 1, mode_request=9)
    with pytest.raises(ValueError, match="heights"):
        make_heightmap(1, 1, np.zeros(107))


def test_lcm_url_schemes():
    for url in ("memq://", "udpm://239.255.76.67:7667?ttl=0", "file:///tmp/x.lcmlog?mode=r"):
        assert check_lcm_url(url) == url
    for url in ("bogus://", "udpm://", "tcp://x", ""):
        with pytest.raises(ValueError, match="--lcm-url"):
            check_lcm_url(url)


def test_unitree_joint_order_table():
    unitree = VENDOR_JOINT_ORDERS["unitree"]
    assert unitree[:3] == ("RF_HAA", "RF_HFE", "RF_KFE") and unitree[9:] == ("LH_HAA", "LH_HFE", "LH_KFE")
    vendor = np.arange(12.0)  # Unitree order: FR 0-2, FL 3-5, RR 6-8, RL 9-11
    policy = to_policy_order(vendor, "unitree")
    assert policy[JOINT_NAMES.index("LF_HAA")] == 3 and policy[JOINT_NAMES.index("RH_KFE")] == 8
    np.testing.assert_array_equal(from_policy_order(policy, "unitree"), vendor)
    with pytest.raises(ValueError, match="joint_order"):
        to_policy_order(vendor, "boston")


def test_unitree_joint_order_is_remapped_by_the_receiver_and_the_sender():
    """A bridge that forwards Unitree's FR, FL, RR, RL order: ports stay in the policy's order."""
    from hardware_interface.joint_order import from_policy_order
    from hardware_interface.lcm_command_sender import LcmCommandSender
    from hardware_interface.lcm_state_receiver import LcmStateReceiver
    from hardware_interface.messages import joint_command_arrays, make_robot_state
    from models.reference_robots import reference_robot

    m = reference_robot("a1")
    q_policy = np.asarray(m.nominal_q) + 0.01 * np.arange(12)
    qd_policy = 0.1 * np.arange(12)
    receiver = LcmStateReceiver(m, joint_order="unitree")
    context = receiver.CreateDefaultContext()
    msg = make_robot_state(10_000, 1, [1, 0, 0, 0], [0, 0, 0], from_policy_order(q_policy, "unitree"),
                           from_policy_order(qd_policy, "unitree"), np.zeros(12))
    receiver.get_input_port().FixValue(context, msg)
    proprioception = receiver.GetOutputPort("proprioception").Eval(context)
    assert np.allclose(proprioception[7:19], q_policy) and np.allclose(proprioception[19:31], qd_policy)
    # Unitree's first joint is FR_hip: our RF_HAA, index 3 in the policy's order.
    assert msg.q[0] == pytest.approx(q_policy[3])

    sender = LcmCommandSender(joint_order="unitree")
    sender_context = sender.CreateDefaultContext()
    q_des = q_policy + 0.05
    sender.GetInputPort("joint_command").FixValue(
        sender_context, np.concatenate([[2], q_des, np.zeros(12), np.full(12, 20.0), np.ones(12), np.zeros(12)]))
    sender.GetInputPort("command_sequence").FixValue(sender_context, [7, 1])
    out = joint_command_arrays(sender.GetOutputPort("joint_command_message").Eval(sender_context))
    assert np.allclose(out["q_des"], from_policy_order(q_des, "unitree"))
