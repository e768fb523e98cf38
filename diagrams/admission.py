"""The admission test: a sampled robot joins the training set only if it can stand.

A sample is admitted if, from its nominal pose over flat ground and held by
the joint PD (with the static standing targets), it stays collision-free — no
non-foot contact with the ground and no self-collision — for 2 s, and its base
stays up (above half its nominal height, tilt under 30 degrees). Rejected
samples are redrawn and counted.
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.analysis import Simulator

from diagrams.monitor import RunStats, run_monitored
from diagrams.simulation import SimulationConfig, make_simulation_diagram
from diagrams.standing import standing_joint_targets
from models.morphology import Morphology
from models.reference_robots import reference_robot
from models.sampling import MorphologySamplingConfig, sample_morphology


def stand_test(morphology: Morphology, seconds: float = 2.0, config: SimulationConfig | None = None,
               terrain=None) -> RunStats:
    """Hold the nominal pose for `seconds`; `.fell` is False when the sample is admissible."""
    sim = make_simulation_diagram(morphology, config, terrain)
    context = sim.diagram.CreateDefaultContext()
    sim.set_spawn_state(context)
    sim.diagram.GetInputPort("joint_position_command").FixValue(context, standing_joint_targets(morphology))
    simulator = Simulator(sim.diagram, context)
    simulator.Initialize()
    return run_monitored(sim, simulator, seconds)


def admitted_samples(
    robot: str,
    n: int = 30,
    seed: int = 0,
    config: MorphologySamplingConfig | None = None,
    sr: float = 1.0,
    max_draws: int | None = None,
) -> tuple[list[Morphology], int]:
    """`n` admitted configurations of reference `robot` and how many draws were rejected.

    Draws come from one generator seeded with `seed`, so the same arguments give
    the same list. Sample k is named ``{robot}_s{seed}_{k}``.
    """
    if n < 0:
        raise ValueError(f"n: must be >= 0, got {n}")
    reference = reference_robot(robot)
    rng = np.random.default_rng(seed)
    max_draws = 20 * max(n, 1) if max_draws is None else max_draws
    admitted, rejected = [], 0
    while len(admitted) < n:
        if len(admitted) + rejected >= max_draws:
            raise RuntimeError(f"admission: only {len(admitted)} of {n} samples of {robot} admitted in {max_draws} draws")
        candidate = sample_morphology(reference, rng, config, sr, name=f"{reference.name}_s{seed}_{len(admitted)}")
        if not stand_test(candidate).fell:
            admitted.append(candidate)
        else:
            rejected += 1
    return admitted, rejected
