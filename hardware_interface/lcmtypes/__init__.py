"""LCM message types of the hardware interface.

The ``*.lcm`` files here are the source of truth; ``ppal_lcm/`` holds the Python
bindings ``lcm-gen --python`` generates from them. The bindings are committed (so
an install needs no code generation step) and ``tests/test_hardware_messages.py``
regenerates them with the installed ``lcm-gen`` and fails when they differ, so
they cannot drift from the ``.lcm`` files. To regenerate after editing a type::

    lcm-gen --python --ppath hardware_interface/lcmtypes hardware_interface/lcmtypes/*.lcm
"""

from pathlib import Path

from hardware_interface.lcmtypes.ppal_lcm import (  # noqa: F401
    heightmap_t,
    joint_command_t,
    operator_command_t,
    robot_state_t,
    supervisor_status_t,
)

LCMTYPES_DIR = Path(__file__).resolve().parent
LCM_SOURCES = tuple(sorted(LCMTYPES_DIR.glob("*.lcm")))
