"""Heightmap message -> the PPAL actor's noisy scan Hn, with validity: a pure translation."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem

from hardware_interface.lcmtypes import heightmap_t
from hardware_interface.messages import HEIGHTMAP_POINTS, STATE_INVALID, STATE_JOINT_COUNT, STATE_NONE, STATE_OK

HEIGHTMAP_INFO_SIZE = 2  # [status code, seq]


class LcmHeightmapReceiver(LeafSystem):
    """Decodes the heightmap message for the ``ppal`` actor.

    - ``heightmap_noisy`` (108): the scan when the message is valid (108 finite heights,
      each within +-``max_abs_height`` m), else zeros (the supervisor does not let the
      policy act on it: see ``heightmap_info``).
    - ``heightmap_info`` (2): [status code (STATE_NONE for Drake's placeholder, STATE_OK,
      STATE_JOINT_COUNT for a wrong number of points, STATE_INVALID), seq].

    .. pydrake_system::

        name: LcmHeightmapReceiver
        input_ports:
        - heightmap_message
        output_ports:
        - heightmap_noisy
        - heightmap_info
    """

    def __init__(self, max_abs_height: float = 5.0):
        super().__init__()
        if not (np.isfinite(max_abs_height) and max_abs_height > 0):
            raise ValueError(f"max_abs_height: must be > 0 m, got {max_abs_height!r}")
        self._max = float(max_abs_height)
        self._message = self.DeclareAbstractInputPort("heightmap_message", AbstractValue.Make(heightmap_t()))
        self.DeclareVectorOutputPort("heightmap_noisy", HEIGHTMAP_POINTS, self.CalcHeightmap)
        self.DeclareVectorOutputPort("heightmap_info", HEIGHTMAP_INFO_SIZE, self.CalcHeightmapInfo)

    def classify(self, msg) -> int:
        if msg.seq == 0 and msg.utime == 0:
            return STATE_NONE
        if msg.num_points != HEIGHTMAP_POINTS or len(msg.heights) != HEIGHTMAP_POINTS:
            return STATE_JOINT_COUNT
        h = np.asarray(msg.heights, float)
        if not np.all(np.isfinite(h)) or np.any(np.abs(h) > self._max):
            return STATE_INVALID
        return STATE_OK

    def CalcHeightmap(self, context, output: BasicVector):
        msg = self._message.Eval(context)
        ok = self.classify(msg) == STATE_OK
        output.SetFromVector(np.asarray(msg.heights, float) if ok else np.zeros(HEIGHTMAP_POINTS))

    def CalcHeightmapInfo(self, context, output: BasicVector):
        msg = self._message.Eval(context)
        output.SetFromVector([float(self.classify(msg)), float(msg.seq)])
