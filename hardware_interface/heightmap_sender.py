"""The simulated robot's noisy height scan -> heightmap_t, as its perception module would publish it."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from hardware_interface.lcmtypes import heightmap_t
from hardware_interface.messages import HEIGHTMAP_POINTS, make_heightmap


class HeightmapSender(LeafSystem):
    """``heightmap_noisy`` (108, from systems/heightmap_sensor.py) -> ``heightmap_message``.

    utime is the simulation time in microseconds; seq counts the messages of a periodic
    publisher of period ``publish_period`` (seq 1 at t = 0), a function of time.

    .. pydrake_system::

        name: HeightmapSender
        input_ports:
        - heightmap_noisy
        output_ports:
        - heightmap_message
    """

    def __init__(self, publish_period: float):
        super().__init__()
        if not (np.isfinite(publish_period) and publish_period > 0):
            raise ValueError(f"publish_period: must be > 0 s, got {publish_period!r}")
        self._period = float(publish_period)
        self._heights = self.DeclareVectorInputPort("heightmap_noisy", HEIGHTMAP_POINTS)
        self.DeclareAbstractOutputPort("heightmap_message", lambda: AbstractValue.Make(heightmap_t()),
                                       self.CalcHeightmapMessage)

    def CalcHeightmapMessage(self, context, output: AbstractValue):
        t = context.get_time()
        output.set_value(make_heightmap(int(round(t * 1e6)), int(round(t / self._period)) + 1,
                                        self._heights.Eval(context)))
