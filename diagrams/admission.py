"""The admission test: a sampled robot joins the training set only if it can stand.

A sample is admitted if, from its nominal pose over flat ground and held by
the joint PD (with the static standing targets), it stays collision-free — no
non-foot contact with the ground and no self-collision — for 2 s, and its base
stays up (above half its nominal height, tilt under 30 degrees). Rejected
samples are redrawn and counted.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import Simulator

from diagrams.contacts import summarize_contacts
from diagrams.simulation import SimulationConfig, make_simulation_diagram
from diagrams.standing import standing_joint_targets
from models.kinematics import nominal_standing_height
from models.morphology import Morphology
from models.reference_robots import reference_robot
from models.sampling import MorphologySamplingConfig, sample_morphology


@dataclass(frozen=True)
class StandResult:
    admitted: bool
    reason: str  # "ok" or what failed first
    final_base_height: float  # above the spawn ground, m
    nominal_height: float
    min_base_height: float
    max_tilt_deg: float


def tilt_deg(quat_wxyz: np.ndarray) -> float:
    """Angle between the base z axis and the world z axis, degrees."""
    w, x, y, _ = quat_wxyz / np.linalg.norm(quat_wxyz)
    cos_tilt = 1.0 - 2.0 * (x * x + y * y)
    return float(np.degrees(np.arccos(np.clip(cos_tilt, -1.0, 1.0))))


def stand_test(
    morphology: Morphology,
    seconds: float = 2.0,
    config: SimulationConfig | None = None,
    terrain=None,
    check_period: float = 0.05,
) -> StandResult:
    """Hold the nominal pose for `seconds`; check contacts and posture every `check_period`."""
    sim = make_simulation_diagram(morphology, config, terrain)
    context = sim.diagram.CreateDefaultContext()
    sim.set_spawn_state(context)
    sim.diagram.GetInputPort("joint_position_command").FixValue(context, standing_joint_targets(morphology))
    simulator = Simulator(sim.diagram, context)
    simulator.Initialize()
    ground = sim.terrain.spawn_height()
    nominal = nominal_standing_height(morphology)
    state_port = sim.diagram.GetOutputPort("robot_state")
    contacts_port = sim.diagram.GetOutputPort("contact_results")
    min_h, max_tilt, reason = np.inf, 0.0, "ok"
    t = 0.0
    while t < seconds - 1e-9:
        t = min(seconds, t + check_period)
        simulator.AdvanceTo(t)
        x = state_port.Eval(context)
        if not np.all(np.isfinite(x)):
            reason = "non-finite state"
            break
        h = float(x[6] - ground)
        min_h, max_tilt = min(min_h, h), max(max_tilt, tilt_deg(x[:4]))
        summary = summarize_contacts(contacts_port.Eval(context), sim.indices)
        if summary.non_foot_ground:
            reason = "non-foot ground contact"
        elif summary.self_collision:
            reason = "self-collision"
        elif h < 0.5 * nominal:
            reason = "base dropped below half its nominal height"
        elif max_tilt > 30.0:
            reason = "base tilted over 30 degrees"
        if reason != "ok":
            break
    x = state_port.Eval(context)
    return StandResult(reason == "ok", reason, float(x[6] - ground), nominal, float(min_h), max_tilt)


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
        if stand_test(candidate).admitted:
            admitted.append(candidate)
        else:
            rejected += 1
    return admitted, rejected
