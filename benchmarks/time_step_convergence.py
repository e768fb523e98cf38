"""Does a controller's gait survive a finer physics step? Walk-phase speed against the time step.

Each controller runs the steady forward walk of ``docs/schedules/forward_walk.yaml`` (stand 1 s, then
0.6 m/s; the walk phase is read after 2 s of start) on each robot, once per physics time step and
discrete contact approximation. The numbers: the walk phase's mean forward speed, its ratio to the
same controller's speed at the baseline (5 ms, "lagged": what training and evaluation use by default),
the feet's losses of contact per second and the joint targets' dominant frequency and share of power
above 8 Hz (``foot_heights`` of ``ppal simulate --json``).

Why: a gait learnt at one step size can exploit that step's numerics. Physics that has converged does
not change with the step, so a controller whose speed collapses as the step shrinks walks by an
artefact, not by a gait a robot could use (docs/training.md, "What we learned"). MorAL's 3 Hz stride is
the reference: its speed is the same at every step tried.

    python -m benchmarks.time_step_convergence [--json] [--variants moral,moral_plus] [--robots a1]
        [--time-steps 0.005,0.001] [--approximations lagged,similar]
"""

from __future__ import annotations

from pathlib import Path

from benchmarks.common import machine, parser, report

SCHEDULE = Path(__file__).resolve().parents[1] / "docs" / "schedules" / "forward_walk.yaml"
BASELINE_TIME_STEP, BASELINE_APPROXIMATION = 0.005, "lagged"
CONTROL_PERIOD = 0.01


def walk_phase(variant: str, robot: str, time_step: float, approximation: str, seed: int = 0) -> dict:
    """One closed-loop run of the shipped `variant` on reference `robot`: the walk phase's numbers."""
    from diagrams.closed_loop import make_closed_loop
    from diagrams.command_schedule import load_schedule
    from diagrams.commands.simulate import run_recorded
    from diagrams.default_controller import resolve_networks
    from diagrams.simulation import SimulationConfig
    from diagrams.tracking import TrackingRecorder
    from models.reference_robots import reference_robot
    from models.terrain.factory import make_terrain

    schedule = load_schedule(str(SCHEDULE))
    config = SimulationConfig(time_step=time_step, control_period=CONTROL_PERIOD,
                              discrete_contact_approximation=approximation)
    networks, _ = resolve_networks(variant, None, seed, command="benchmarks.time_step_convergence")
    loop = make_closed_loop(reference_robot(robot), networks, variant, make_terrain("flat", sr=0.1, seed=seed),
                            config, seed=seed, command_schedule=schedule)
    context = loop.diagram.CreateDefaultContext()
    loop.set_initial_state(context, seed=seed)
    tracking = TrackingRecorder(loop.diagram)
    stats, feet = run_recorded(loop.diagram, loop.sim, context, config, schedule.seconds, tracking)
    until = stats.failure_time if stats.fell else float("inf")
    walk = [p for p in tracking.summary(schedule, until=until)["phases"] if p["name"] == "walk"][0]
    gait = [p for p in feet.summary(schedule, until=until)["phases"] if p["name"] == "walk"][0]
    reached = walk["mean_velocity"] is not None  # None: the robot fell before the walk phase
    return {"variant": variant, "robot": robot, "time_step": time_step, "approximation": approximation,
            "fell": bool(stats.fell), "walk_v_x": float(walk["mean_velocity"][0]) if reached else None,
            "swings_per_second": gait["swings"]["per_second"] if reached else None,
            "joint_target_dominant_hz": gait["joint_targets"]["dominant_hz"] if reached else None,
            "joint_target_power_above_8hz": gait["joint_targets"]["fraction_above_hz"] if reached else None,
            "wall_seconds": stats.wall_seconds, "simulated_seconds": stats.simulated_seconds}


def _split(text: str, cast=str) -> list:
    return [cast(v.strip()) for v in text.split(",") if v.strip()]


def main(argv=None) -> int:
    from diagrams.simulation import CONTACT_APPROXIMATIONS

    p = parser(__doc__.splitlines()[0])
    p.add_argument("--variants", default="moral,moral_plus,moral_blind,ppal", help="shipped controllers")
    p.add_argument("--robots", default="a1,anymal_c",
                   help="reference robots (MorAL, trained on A1 alone, runs on a1 only)")
    p.add_argument("--time-steps", default="0.005,0.0025,0.002,0.00125,0.001",
                   help="physics steps, s (each must divide the 10 ms control period)")
    p.add_argument("--approximations", default="lagged", help=f"discrete contact approximations {CONTACT_APPROXIMATIONS}")
    args = p.parse_args(argv)
    steps = sorted(set(_split(args.time_steps, float)) | {BASELINE_TIME_STEP}, reverse=True)
    approximations = _split(args.approximations)
    cases = [(v, r, BASELINE_TIME_STEP, BASELINE_APPROXIMATION) for v in _split(args.variants)
             for r in _split(args.robots) if v != "moral" or r == "a1"]
    cases += [(v, r, s, a) for v, r, _, _ in list(cases) for a in approximations for s in steps
              if (s, a) != (BASELINE_TIME_STEP, BASELINE_APPROXIMATION)]
    rows, baseline = [], {}
    for variant, robot, step, approximation in cases:
        row = walk_phase(variant, robot, step, approximation)
        if (step, approximation) == (BASELINE_TIME_STEP, BASELINE_APPROXIMATION):
            baseline[(variant, robot)] = row["walk_v_x"]
        base, v = baseline[(variant, robot)], row["walk_v_x"]
        row["v_x_ratio_to_baseline"] = v / base if v is not None and base is not None and abs(base) > 1e-6 else None
        rows.append(row)
    report({"benchmark": "time_step_convergence", "machine": machine(), "schedule": str(SCHEDULE.name),
            "command_v_x": 0.6, "baseline": {"time_step": BASELINE_TIME_STEP, "approximation": BASELINE_APPROXIMATION},
            "rows": rows}, args.json)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
