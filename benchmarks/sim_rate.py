"""Control steps per second of the simulation Diagram vs the bare MultibodyPlant.

For each reference robot standing on flat ground: our Diagram (plant, SceneGraph,
q_des -> desired-state gain, exported ports) held at its standing targets, next to
a bare MultibodyPlant of the same SDFormat model and ground whose desired-state
port is fed by a ConstantVectorSource, in the same run. A control step is 0.01 s
of simulated time (100 Hz control); physics runs at 5 ms.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.plant import AddMultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from benchmarks.common import machine, median_seconds, parser, report
from diagrams.plant_setup import add_morphology
from diagrams.simulation import SimulationConfig, _plant_config, make_simulation_diagram
from diagrams.standing import standing_joint_targets
from models.reference_robots import REFERENCE_ROBOTS, reference_robot
from models.terrain.base import FlatTerrain

CONTROL_PERIOD = 0.01


def timed_control_rate(diagram, set_state, seconds: float, repeats: int) -> float:
    """Control steps/s of `diagram` from a context prepared by `set_state` (median of `repeats`)."""
    def once():
        context = diagram.CreateDefaultContext()
        set_state(context)
        simulator = Simulator(diagram, context)
        simulator.Initialize()
        simulator.AdvanceTo(seconds)

    once()  # warm-up: first-call allocations
    return (seconds / CONTROL_PERIOD) / median_seconds(once, repeats)


def bare_plant(morphology, config: SimulationConfig, terrain=None):
    """A MultibodyPlant of the same model and terrain, PD targets from a ConstantVectorSource."""
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(_plant_config(config), builder)
    instance = add_morphology(plant, morphology)
    (FlatTerrain() if terrain is None else terrain).add_to_plant(plant)
    plant.Finalize()
    desired = np.concatenate([standing_joint_targets(morphology), np.zeros(12)])
    source = builder.AddSystem(ConstantVectorSource(desired))
    builder.Connect(source.get_output_port(), plant.get_desired_state_input_port(instance))
    return builder.Build(), plant, instance


def main(argv=None) -> None:
    p = parser(__doc__.splitlines()[0])
    p.add_argument("--seconds", type=float, default=4.0, help="simulated seconds per timed run")
    p.add_argument("--robots", default=",".join(REFERENCE_ROBOTS), help="comma-separated robots")
    args = p.parse_args(argv)
    config = SimulationConfig()
    rows = {}
    for name in args.robots.split(","):
        m = reference_robot(name)
        sim = make_simulation_diagram(m, config)
        targets = standing_joint_targets(m)

        def set_ours(context, sim=sim, targets=targets):
            sim.set_spawn_state(context)
            sim.diagram.GetInputPort("joint_position_command").FixValue(context, targets)

        ours = timed_control_rate(sim.diagram, set_ours, args.seconds, args.repeats)
        diagram, plant, instance = bare_plant(m, config)
        q0 = sim.spawn_positions()

        def set_bare(context, diagram=diagram, plant=plant, instance=instance, q0=q0):
            plant.SetPositions(plant.GetMyMutableContextFromRoot(context), instance, q0)

        bare = timed_control_rate(diagram, set_bare, args.seconds, args.repeats)
        rows[name] = {"diagram_steps_per_s": ours, "bare_plant_steps_per_s": bare, "ratio": ours / bare}
    report({"benchmark": "sim_rate", "control_period_s": CONTROL_PERIOD, "time_step_s": config.time_step,
            "simulated_seconds_per_run": args.seconds, "repeats": args.repeats, "robots": rows,
            "machine": machine()}, args.json)


if __name__ == "__main__":
    main()
