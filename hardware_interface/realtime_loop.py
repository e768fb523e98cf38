"""The real-time loop of the hardware Diagram, driven by incoming robot state messages.

Per tick at diagram time t:

1. the LCM subscribers take their newest message (their forced unrestricted update),
   so the controller reads the state that triggered the tick;
2. the Simulator advances to t (+ half a microsecond, see ``_GRID_SLACK``): the
   controller's periodic 100 Hz update runs if a control instant has come;
3. the supervisor's forced discrete update, then the forced publishes: one joint
   command and one status message go out, answering that state.

The diagram time follows the robot: a state message ticks at its utime. When no state
arrives for a control period, the watchdog ticks at last time + one period, so the
supervisor sees the state age grow and damps (``stale_state_limit``). Time never goes
back (an old utime is the supervisor's to reject) and, after a gap longer than
``max_gap`` (a stall of this process), the context time jumps to the new time instead
of replaying every missed control tick in a burst.
"""

from __future__ import annotations

import struct
import time as _time
from dataclasses import dataclass, field

from pydrake.systems.analysis import InitializeParams, Simulator

from hardware_interface.hardware_diagram import HardwareDiagram
from hardware_interface.lcmtypes import robot_state_t
from hardware_interface.messages import SUPERVISOR_MODE_NAMES, fault_names
from hardware_interface.supervisor_status_sender import status_dict

# Robot utimes are integers in microseconds; a control instant k * period can land a rounding
# error *after* utime / 1e6 and would then be missed until the next state. Advancing half a
# microsecond further catches it and still rounds back to the state's utime in the command.
_GRID_SLACK = 0.5e-6


@dataclass
class LoopCounters:
    states_received: int = 0
    undecodable_states: int = 0
    state_ticks: int = 0
    watchdog_ticks: int = 0
    time_jumps: int = 0
    extra: dict = field(default_factory=dict)


class HardwareLoop:
    """Runs a HardwareDiagram against its DrakeLcm (memq://, udpm:// or a replay)."""

    def __init__(self, hardware: HardwareDiagram, lcm, max_gap: float | None = None):
        self.hardware, self.lcm = hardware, lcm
        self.period = hardware.config.supervisor.control_period
        self.max_gap = 3 * self.period if max_gap is None else float(max_gap)
        self.diagram = hardware.diagram
        self.context = self.diagram.CreateDefaultContext()
        self.simulator = Simulator(self.diagram, self.context)
        self.supervisor_context = hardware.supervisor.GetMyContextFromRoot(self.context)
        self.counters = LoopCounters()
        self._started = False
        self._pending_utime: int | None = None
        self._tick_time: float | None = None  # the last tick's time, without _GRID_SLACK
        self._last_tick_wall: float | None = None
        lcm.Subscribe(hardware.config.channels.robot_state, self._on_state)

    def _on_state(self, data: bytes) -> None:
        self.counters.states_received += 1
        try:
            utime = robot_state_t.decode(data).utime
        except (ValueError, struct.error, IndexError):  # wrong fingerprint or truncated: never ticks, counted
            self.counters.undecodable_states += 1
            return
        self._pending_utime = utime if self._pending_utime is None else max(self._pending_utime, utime)

    @property
    def time(self) -> float:
        """The diagram time of the last tick (the context runs _GRID_SLACK ahead of it)."""
        return self.context.get_time() if self._tick_time is None else self._tick_time

    @property
    def started(self) -> bool:
        return self._started

    def tick(self, t: float, watchdog: bool = False) -> None:
        """One supervisor tick at diagram time `t` (>= the current time; earlier is clamped)."""
        if not self._started:
            self.context.SetTime(t)
            self.simulator.Initialize()
            self._started = True
        elif t - self.context.get_time() > self.max_gap:
            # A stall: resume at t with at most one control update, never a burst of catch-up ticks.
            self.context.SetTime(t)
            self.simulator.Initialize(InitializeParams(suppress_initialization_events=True))
            self.counters.time_jumps += 1
        t = max(t, self._tick_time if self._tick_time is not None else t)
        self._tick_time = t
        for sub in self._subscribers():
            sub.ExecuteForcedEvents(sub.GetMyMutableContextFromRoot(self.context), publish=False)
        self.simulator.AdvanceTo(t + _GRID_SLACK)
        self.simulator.AdvancePendingEvents()
        self.diagram.ExecuteForcedEvents(self.context, publish=True)
        if watchdog:
            self.counters.watchdog_ticks += 1
        else:
            self.counters.state_ticks += 1

    def _subscribers(self):
        from pydrake.systems.lcm import LcmSubscriberSystem

        if not hasattr(self, "_subs"):
            self._subs = [s for s in self.diagram.GetSystems() if isinstance(s, LcmSubscriberSystem)]
        return self._subs

    def spin_once(self, timeout_ms: int = 0) -> bool:
        """Handle what LCM has; tick on a new robot state. True when it ticked."""
        self.lcm.HandleSubscriptions(timeout_ms)
        if self._pending_utime is None:
            return False
        utime, self._pending_utime = self._pending_utime, None
        self.tick(utime / 1e6)
        return True

    def watchdog_tick(self) -> None:
        """A tick one control period after the last one, for when robot states stop."""
        self.tick((self.time if self._tick_time is None else self._tick_time) + self.period, watchdog=True)

    def run(self, seconds: float | None = None, on_status=None, status_period: float = 1.0,
            clock=_time.monotonic) -> None:
        """Serve in real time for `seconds` of wall time (None: until KeyboardInterrupt)."""
        start = last_status = clock()
        last_tick = None
        while seconds is None or clock() - start < seconds:
            if self.spin_once(timeout_ms=max(1, int(self.period * 1000 / 2))):
                last_tick = clock()
            elif self._started and last_tick is not None and clock() - last_tick >= self.period:
                self.watchdog_tick()
                last_tick = clock()
            if on_status is not None and clock() - last_status >= status_period:
                last_status = clock()
                on_status(self.status())

    def status(self) -> dict:
        sup = self.hardware.supervisor
        values = status_dict(sup.GetOutputPort("supervisor_status").Eval(self.supervisor_context))
        values["mode_name"] = SUPERVISOR_MODE_NAMES.get(values["mode"], "?")
        values["latched_fault_names"] = fault_names(values["latched_faults"])
        values["time"] = self.time
        return values

    def summary(self) -> dict:
        s = self.status()
        c = self.counters
        return {
            "final_mode": s["mode_name"],
            "latched_faults": s["latched_fault_names"],
            "fault_onsets": s["faults"],
            "messages_received": {"robot_state": c.states_received, "operator_command": s["operator_messages"]},
            "messages_sent": {"joint_command": s["commands_sent"], "supervisor_status": s["ticks"]},
            "rejected": {"invalid": s["rejected_invalid"], "joint_count": s["rejected_joint_count"],
                         "stale_utime": s["rejected_utime"], "undecodable": c.undecodable_states},
            "states_accepted": s["states_accepted"],
            "ticks": {"state": c.state_ticks, "watchdog": c.watchdog_ticks, "time_jumps": c.time_jumps},
            "diagram_time": s["time"],
        }
