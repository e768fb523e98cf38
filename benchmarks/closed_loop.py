"""Closed-loop control steps/s (PPAL) vs the bare plant, and the controller tick alone.

For a1 (default) on flat ground and on stairs (SR 0.5): the full closed-loop Diagram
(plant with PD, heightmap sensor, command source, observation history, estimator,
policy, privileged observation) next to a bare MultibodyPlant of the same model and
terrain held by a ConstantVectorSource, in the same run. Then the controller tick
alone: one policy discrete update (observation history + estimator + actor) plus the
JointPdController torque evaluation, timed over many ticks (p50 / p99 in µs).
"""

from __future__ import annotations

import time

import numpy as np
from pydrake.systems.analysis import Simulator

from benchmarks.common import machine, parser, report
from benchmarks.sim_rate import bare_plant, timed_control_rate
from diagrams.closed_loop import make_closed_loop
from diagrams.controller import make_controller
from diagrams.simulation import SimulationConfig, make_simulation_diagram
from models.reference_robots import reference_robot
from models.terrain.factory import make_terrain
from systems.joint_pd_controller import JointPdController
from systems.networks import make_networks


def controller_tick_us(morphology, networks, ticks: int) -> dict:
    controller = make_controller(networks, "ppal", morphology.nominal_q)
    pd = JointPdController(morphology)
    # The policy and history update on *periodic* events, which CalcForcedDiscreteVariableUpdate does
    # not run: a Simulator step of one control period processes exactly one tick of each.
    simulator = Simulator(controller)
    context = simulator.get_mutable_context()
    simulator.Initialize()
    pd_context = pd.CreateDefaultContext()
    qn = np.asarray(morphology.nominal_q)
    rng = np.random.default_rng(0)
    controller.GetInputPort("velocity_command").FixValue(context, [0.5, 0.0, 0.0])
    times = np.empty(ticks)
    for k in range(ticks):
        proprio = np.concatenate([[1, 0, 0, 0], rng.normal(0, 0.1, 3), qn + rng.normal(0, 0.05, 12),
                                  rng.normal(0, 0.5, 12)])
        controller.GetInputPort("proprioception").FixValue(context, proprio)
        controller.GetInputPort("heightmap_noisy").FixValue(context, 0.3 + rng.normal(0, 0.02, 108))
        pd.GetInputPort("joint_positions").FixValue(pd_context, proprio[7:19])
        pd.GetInputPort("joint_velocities").FixValue(pd_context, proprio[19:31])
        start = time.perf_counter()
        simulator.AdvanceTo((k + 1) * 0.01)  # the tick at k * 0.01: history + estimator + actor
        q_des = controller.GetOutputPort("joint_position_command").Eval(context)
        pd.GetInputPort("joint_position_command").FixValue(pd_context, q_des)
        pd.GetOutputPort("joint_torques").Eval(pd_context)
        times[k] = time.perf_counter() - start
    return {"ticks": ticks, "p50_us": float(np.percentile(times, 50) * 1e6), "p99_us": float(np.percentile(times, 99) * 1e6)}


def main(argv=None) -> None:
    p = parser(__doc__.splitlines()[0])
    p.add_argument("--robot", default="a1")
    p.add_argument("--seconds", type=float, default=2.0, help="simulated seconds per timed run")
    p.add_argument("--ticks", type=int, default=3000, help="controller ticks for the tick timing")
    args = p.parse_args(argv)
    m = reference_robot(args.robot)
    networks = make_networks("ppal", seed=0)
    config = SimulationConfig()
    terrains = {"flat": make_terrain("flat"), "stairs": make_terrain("stairs", sr=0.5, seed=0)}
    rows = {}
    for name, terrain in terrains.items():
        loop = make_closed_loop(m, networks, "ppal", terrain, config)
        closed = timed_control_rate(loop.diagram, lambda c, loop=loop: loop.set_initial_state(c, seed=0), args.seconds, args.repeats)
        diagram, plant, instance = bare_plant(m, config, terrain)
        q0 = make_simulation_diagram(m, config, terrain).spawn_positions()
        bare = timed_control_rate(diagram, lambda c, d=diagram, pl=plant, i=instance, q=q0:
                     pl.SetPositions(pl.GetMyMutableContextFromRoot(c), i, q), args.seconds, args.repeats)
        rows[name] = {"closed_loop_steps_per_s": closed, "bare_plant_steps_per_s": bare, "ratio": closed / bare}
    report({"benchmark": "closed_loop", "variant": "ppal", "robot": args.robot, "terrains": rows,
            "controller_tick": controller_tick_us(m, networks, args.ticks), "repeats": args.repeats,
            "simulated_seconds_per_run": args.seconds, "machine": machine()}, args.json)


if __name__ == "__main__":
    main()
