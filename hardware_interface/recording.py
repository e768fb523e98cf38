"""Recording runs to LCM log files, and replaying a log through the controller.

On a network, record with the standard tool: ``lcm-logger --lcm-url=URL run.lcmlog``.
In-process (memq://, where lcm-logger cannot listen) :class:`LcmRecorder` writes the
same file format (``lcm.EventLog``), readable by ``lcm-logplayer`` and ``lcm-spy``.

:func:`replay_log` reads a log through LCM's ``file://`` provider, one event at a
time, and re-publishes its robot state, operator and heightmap messages into an
in-process memq:// LCM that a fresh hardware Diagram listens on; each state message
ticks it, exactly as live. The commands it publishes are what the controller would
have commanded; next to them come the commands recorded in the log. When the log
holds the live controller's commands, the replay ticks where the live loop ticked
(before each recorded command), so a deterministic controller reproduces them exactly.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import lcm as lcm_python
import numpy as np

from hardware_interface.lcmtypes import joint_command_t
from hardware_interface.messages import Channels, joint_command_arrays


class LcmRecorder:
    """Writes every message seen on a DrakeLcm to an LCM log file (the lcm-logger format)."""

    def __init__(self, drake_lcm, path):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._log = lcm_python.EventLog(str(self.path), "w", overwrite=True)
        self.events = 0
        drake_lcm.SubscribeAllChannels(self._on_message)

    def _on_message(self, channel: str, data: bytes) -> None:
        if self._log is None:
            return
        self._log.write_event(int(time.time() * 1e6), channel, data)
        self.events += 1

    def close(self) -> None:
        if self._log is not None:
            self._log.close()
            self._log = None


@dataclass
class ReplayResult:
    replayed: list = field(default_factory=list)  # joint_command_t the controller published in the replay
    recorded: list = field(default_factory=list)  # joint_command_t found in the log
    events: int = 0
    summary: dict = field(default_factory=dict)

    def by_state_seq(self, which: str = "replayed") -> dict:
        return {msg.state_seq: msg for msg in getattr(self, which)}

    def max_difference(self) -> float | None:
        """Largest |difference| of any command array over the state seqs both hold (None: no overlap)."""
        replayed, recorded = self.by_state_seq("replayed"), self.by_state_seq("recorded")
        common = sorted(set(replayed) & set(recorded))
        if not common:
            return None
        worst = 0.0
        for seq in common:
            a, b = joint_command_arrays(replayed[seq]), joint_command_arrays(recorded[seq])
            if replayed[seq].mode != recorded[seq].mode:
                return float("inf")
            worst = max(worst, *(float(np.max(np.abs(a[k] - b[k]))) for k in a))
        return worst


def replay_log(path, make_loop, channels: Channels | None = None, output_log=None) -> ReplayResult:
    """Feed the log at `path` through the loop that `make_loop(drake_lcm)` builds on the given memq LCM.

    `output_log`: also write the replayed commands (and status) to this LCM log file.
    """
    from pydrake.lcm import DrakeLcm

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"--replay: no such log file: {path}")
    channels = Channels() if channels is None else channels
    inputs = {channels.robot_state, channels.operator_command, channels.heightmap}
    replay_lcm = DrakeLcm("memq://")
    loop = make_loop(replay_lcm)
    result = ReplayResult()
    replay_lcm.Subscribe(channels.joint_command, lambda data: result.replayed.append(joint_command_t.decode(data)))
    recorder = LcmRecorder(replay_lcm, output_log) if output_log is not None else None
    # When the log holds the live controller's commands, tick where it ticked: just before each
    # recorded command, after every message that reached it first (e.g. an operator message that
    # arrived between the state and the tick). A log without commands ticks on each state.
    tick_on_command = any(event.channel == channels.joint_command for event in lcm_python.EventLog(str(path), "r"))
    reader = lcm_python.LCM(f"file://{path}?speed=0")

    def on_event(channel, data):
        result.events += 1
        if channel == channels.joint_command:
            if tick_on_command:
                loop.spin_once()
            result.recorded.append(joint_command_t.decode(data))
        elif channel in inputs:
            replay_lcm.Publish(channel, data)
            if channel == channels.robot_state and not tick_on_command:
                loop.spin_once()

    reader.subscribe(".*", on_event)
    while True:
        try:
            if reader.handle_timeout(1000) <= 0:  # nothing within 1 s: a file has no more events
                break
        except OSError:  # the file provider reports the end of the log as an error
            break
    replay_lcm.HandleSubscriptions(0)  # deliver the last command to the collectors
    if recorder is not None:
        recorder.close()
    result.summary = loop.summary()
    return result
