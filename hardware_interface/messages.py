"""Building, checking and naming the LCM messages (types in hardware_interface/lcmtypes).

lcm-gen's Python encoder silently truncates an array longer than its length field and
its decoder returns tuples, so messages are built here, through constructors that
check every field's length and finiteness first and raise a ValueError naming the
field. Channel names and LCM URL validation live here too: ``DrakeLcm("bogus://")``
silently falls back to memq, so a URL is checked before it reaches Drake.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hardware_interface.lcmtypes import (
    heightmap_t,
    joint_command_t,
    operator_command_t,
    robot_state_t,
    supervisor_status_t,
)
from models.morphology import NUM_JOINTS

NUM_FEET = 4
HEIGHTMAP_POINTS = 108
LCM_SCHEMES = ("memq://", "udpm://", "file://")

# What a state receiver concludes about the message on its input (vector output `state_info[0]`).
STATE_NONE = 0  # Drake's all-zero placeholder (seq 0): nothing has arrived yet
STATE_OK = 1
STATE_JOINT_COUNT = 2  # num_joints != 12 or array lengths disagree
STATE_INVALID = 3  # NaN / inf / out of the plausible range


@dataclass(frozen=True)
class Channels:
    """LCM channel names of one robot (prefix them to run several robots on one network)."""

    robot_state: str = "PPAL_ROBOT_STATE"
    joint_command: str = "PPAL_JOINT_COMMAND"
    operator_command: str = "PPAL_OPERATOR_COMMAND"
    heightmap: str = "PPAL_HEIGHTMAP"
    supervisor_status: str = "PPAL_SUPERVISOR_STATUS"


def check_lcm_url(url: str, field: str = "--lcm-url") -> str:
    """`url` if its scheme is one LCM and this project support, else a ValueError naming `field`."""
    if not isinstance(url, str) or not url.startswith(LCM_SCHEMES) or url in LCM_SCHEMES[1:]:
        raise ValueError(f"{field}: must start with one of {', '.join(LCM_SCHEMES)} "
                         f"(udpm:// and file:// need an address or path), got {url!r}")
    return url


def _vector(value, size: int, field: str, finite: bool = True) -> list[float]:
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.size != size:
        raise ValueError(f"{field}: expected {size} values, got {arr.size}")
    if finite and not np.all(np.isfinite(arr)):
        raise ValueError(f"{field}: values must be finite, got {arr.tolist()}")
    return arr.tolist()


def _integer(value, field: str, low: int = 0, high: int = 2**63 - 1) -> int:
    if not (isinstance(value, (int, np.integer)) and low <= int(value) <= high):
        raise ValueError(f"{field}: must be an integer in [{low}, {high}], got {value!r}")
    return int(value)


def make_robot_state(utime: int, seq: int, quaternion, gyro, q, qd, tau, foot_contact=None,
                     *, allow_invalid: bool = False) -> robot_state_t:
    """A robot_state_t. `allow_invalid` lets tests and fault injection send NaNs or a joint count
    other than 12 on purpose (lengths of q, qd and tau must still agree, or lcm-gen would truncate)."""
    msg = robot_state_t()
    msg.utime = _integer(utime, "utime")
    msg.seq = _integer(seq, "seq")
    msg.quaternion = _vector(quaternion, 4, "quaternion", finite=not allow_invalid)
    msg.gyro = _vector(gyro, 3, "gyro", finite=not allow_invalid)
    n = NUM_JOINTS if not allow_invalid else int(np.asarray(q).size)
    msg.num_joints = n
    msg.q = _vector(q, n, "q", finite=not allow_invalid)
    msg.qd = _vector(qd, n, "qd", finite=not allow_invalid)
    msg.tau = _vector(tau, n, "tau", finite=not allow_invalid)
    if foot_contact is None:
        msg.num_feet, msg.foot_contact = 0, []
    else:
        contacts = [bool(c) for c in np.asarray(foot_contact).reshape(-1)]
        if len(contacts) != NUM_FEET:
            raise ValueError(f"foot_contact: expected {NUM_FEET} values or None, got {len(contacts)}")
        msg.num_feet, msg.foot_contact = NUM_FEET, contacts
    return msg


JOINT_COMMAND_MODES = (joint_command_t.MODE_HOLD, joint_command_t.MODE_PD, joint_command_t.MODE_DAMP)


def make_joint_command(utime: int, seq: int, state_seq: int, mode: int, q_des, qd_des, kp, kd,
                       tau_ff) -> joint_command_t:
    msg = joint_command_t()
    msg.utime = _integer(utime, "utime")
    msg.seq = _integer(seq, "seq")
    msg.state_seq = _integer(state_seq, "state_seq")
    if mode not in JOINT_COMMAND_MODES:
        raise ValueError(f"mode: must be one of {JOINT_COMMAND_MODES} (hold, pd, damp), got {mode!r}")
    msg.mode = int(mode)
    msg.num_joints = NUM_JOINTS
    msg.q_des = _vector(q_des, NUM_JOINTS, "q_des")
    msg.qd_des = _vector(qd_des, NUM_JOINTS, "qd_des")
    msg.kp = _vector(kp, NUM_JOINTS, "kp")
    msg.kd = _vector(kd, NUM_JOINTS, "kd")
    msg.tau_ff = _vector(tau_ff, NUM_JOINTS, "tau_ff")
    if min(msg.kp) < 0 or min(msg.kd) < 0:
        raise ValueError("kp, kd: gains must be >= 0")
    return msg


OPERATOR_REQUESTS = (operator_command_t.REQUEST_RUN, operator_command_t.REQUEST_HOLD,
                     operator_command_t.REQUEST_ESTOP, operator_command_t.REQUEST_RESET)


def make_operator_command(utime: int, seq: int, velocity_command=(0.0, 0.0, 0.0),
                          mode_request: int = operator_command_t.REQUEST_RUN) -> operator_command_t:
    msg = operator_command_t()
    msg.utime = _integer(utime, "utime")
    msg.seq = _integer(seq, "seq")
    msg.velocity_command = _vector(velocity_command, 3, "velocity_command")
    if mode_request not in OPERATOR_REQUESTS:
        raise ValueError(f"mode_request: must be one of {OPERATOR_REQUESTS} (run, hold, estop, reset), "
                         f"got {mode_request!r}")
    msg.mode_request = int(mode_request)
    return msg


def make_heightmap(utime: int, seq: int, heights) -> heightmap_t:
    msg = heightmap_t()
    msg.utime = _integer(utime, "utime")
    msg.seq = _integer(seq, "seq")
    msg.num_points = HEIGHTMAP_POINTS
    msg.heights = _vector(heights, HEIGHTMAP_POINTS, "heights")
    return msg


def joint_command_arrays(msg: joint_command_t) -> dict[str, np.ndarray]:
    """The command's arrays as numpy (lcm-gen decodes them as tuples)."""
    return {name: np.asarray(getattr(msg, name), dtype=float)
            for name in ("q_des", "qd_des", "kp", "kd", "tau_ff")}


SUPERVISOR_MODE_NAMES = {
    supervisor_status_t.MODE_WAITING: "waiting",
    supervisor_status_t.MODE_SOFT_START: "soft_start",
    supervisor_status_t.MODE_RUNNING: "running",
    supervisor_status_t.MODE_HOLD: "hold",
    supervisor_status_t.MODE_DAMPING: "damping",
}

FAULT_NAMES = {
    supervisor_status_t.FAULT_STATE_INVALID: "state_invalid",
    supervisor_status_t.FAULT_STATE_JOINT_COUNT: "state_joint_count",
    supervisor_status_t.FAULT_STATE_UTIME: "state_utime",
    supervisor_status_t.FAULT_STATE_STALE: "state_stale",
    supervisor_status_t.FAULT_POLICY_INVALID: "policy_invalid",
    supervisor_status_t.FAULT_ESTOP: "estop",
    supervisor_status_t.FAULT_OPERATOR_TIMEOUT: "operator_timeout",
    supervisor_status_t.FAULT_OPERATOR_INVALID: "operator_invalid",
    supervisor_status_t.FAULT_HEIGHTMAP: "heightmap",
}


def fault_names(bits: int) -> list[str]:
    return [name for bit, name in FAULT_NAMES.items() if int(bits) & bit]
