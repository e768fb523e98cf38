"""Shared set-up of the hardware tests: a hardware Diagram on an in-process memq:// LCM."""

from __future__ import annotations

import numpy as np
import torch
from pydrake.lcm import DrakeLcm

from hardware_interface.hardware_diagram import HardwareConfig, make_hardware_diagram
from hardware_interface.lcmtypes import joint_command_t, supervisor_status_t
from hardware_interface.messages import Channels, make_operator_command, make_robot_state
from hardware_interface.realtime_loop import HardwareLoop
from hardware_interface.safety_supervisor import SupervisorConfig
from models.reference_robots import reference_robot
from systems.networks import make_networks

VARIANT = "moral_plus"


def zero_action_networks(seed: int = 0):
    """Networks whose actor outputs exactly 0: the "hold the nominal pose" controller (q_des = q^n)."""
    networks = make_networks(VARIANT, seed)
    last = networks.actor.mlp.linear_layers()[-1]
    with torch.no_grad():
        last.weight.zero_()
        last.bias.zero_()
    return networks


class Harness:
    def __init__(self, networks=None, robot: str = "a1", **supervisor):
        self.morphology = reference_robot(robot)
        self.lcm = DrakeLcm("memq://")
        self.channels = Channels()
        config = HardwareConfig(supervisor=SupervisorConfig(**supervisor))
        networks = make_networks(VARIANT, 0) if networks is None else networks
        self.hardware = make_hardware_diagram(self.morphology, networks, VARIANT, self.lcm, config)
        self.loop = HardwareLoop(self.hardware, self.lcm)
        self.commands: list = []
        self.statuses: list = []
        self.lcm.Subscribe(self.channels.joint_command, lambda d: self.commands.append(joint_command_t.decode(d)))
        self.lcm.Subscribe(self.channels.supervisor_status,
                           lambda d: self.statuses.append(supervisor_status_t.decode(d)))
        self.state_seq = 0
        self.operator_seq = 0

    @property
    def nominal(self) -> np.ndarray:
        return np.asarray(self.morphology.nominal_q, float)

    def publish_state(self, utime: int, q=None, qd=None, n_joints: int = 12, nan: bool = False):
        self.state_seq += 1
        q = self.nominal.copy() if q is None else np.asarray(q, float)
        qd = np.zeros(12) if qd is None else np.asarray(qd, float)
        if nan:
            q = q.copy()
            q[4] = np.nan
        msg = make_robot_state(utime, self.state_seq, [1, 0, 0, 0], [0, 0, 0], q[:n_joints], qd[:n_joints],
                               np.zeros(n_joints), allow_invalid=nan or n_joints != 12)
        self.lcm.Publish(self.channels.robot_state, msg.encode())

    def publish_operator(self, request=1, velocity=(0.0, 0.0, 0.0)):
        self.operator_seq += 1
        self.lcm.Publish(self.channels.operator_command,
                         make_operator_command(0, self.operator_seq, velocity, request).encode())

    def step(self, utime: int, **state) -> joint_command_t:
        """Publish a state at `utime`, let the loop tick on it, return the command it answered with."""
        self.publish_state(utime, **state)
        assert self.loop.spin_once()
        return self.last_command()

    def last_command(self) -> joint_command_t:
        self.lcm.HandleSubscriptions(0)
        return self.commands[-1]

    def status(self) -> dict:
        return self.loop.status()
