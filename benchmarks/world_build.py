"""Training-world cost: memory and build time of one rollout world per terrain family and SR.

A vectorized rollout worker builds its K worlds into plants of ``robots_per_plant``
robots (training/vector_plant.py RobotGroupPlant) and rebuilds them all at every
redraw, so what a world costs bounds how many environments a worker can hold
and how long a redraw stalls collection. Anchored terrain geometry costs memory
and time quadratic in its count per plant (Drake keeps a collision-filter entry
per geometry pair), so the box count is reported next to both.

Each case runs in its own fresh process (the resident-set growth of a process
that already built other plants is not that of the case): it builds
``--plants`` plants of ANYmal C on terrains of one family drawn at one SR
(seeds 0, 1, ...) and reports resident memory and wall time per world (per
robot). Flat ground, in the same run, is the baseline.
"""

from __future__ import annotations

import multiprocessing
import time

import numpy as np

from benchmarks.common import machine, parser, report

KINDS = ("flat", "slope", "stairs", "hilly")


def _resident_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096 / 1e6


def _case(kind: str, sr: float, plants: int, robots_per_plant: int, queue) -> None:
    from diagrams.simulation import SimulationConfig
    from models.reference_robots import reference_robot
    from models.terrain import make_terrain
    from training.vector_plant import RobotGroupPlant

    robot = reference_robot("anymal_c")
    terrains = [[make_terrain(kind, sr, seed=p * robots_per_plant + i) for i in range(robots_per_plant)]
                for p in range(plants)]
    boxes = []
    before, start, keep = _resident_mb(), time.perf_counter(), []
    for group in terrains:
        keep.append(RobotGroupPlant([robot] * robots_per_plant, group, SimulationConfig()))
        boxes.append(keep[-1].plant.num_collision_geometries())  # the robots' own included
    seconds, memory = time.perf_counter() - start, _resident_mb() - before
    worlds = plants * robots_per_plant
    queue.put({"kind": kind, "sr": sr, "mb_per_world": memory / worlds, "build_s_per_world": seconds / worlds,
               "collision_geometries_per_plant": float(np.mean(boxes))})


def measure(kind: str, sr: float, plants: int, robots_per_plant: int) -> dict:
    ctx = multiprocessing.get_context("spawn")
    queue = ctx.Queue()
    process = ctx.Process(target=_case, args=(kind, sr, plants, robots_per_plant, queue))
    process.start()
    result = queue.get()
    process.join()
    return result


def main(argv=None) -> None:
    p = parser(__doc__.splitlines()[0])
    p.add_argument("--sr", type=float, nargs="+", default=[0.1, 0.5], help="terrain sampling ranges to measure")
    p.add_argument("--plants", type=int, default=8, help="plants built per case")
    p.add_argument("--robots-per-plant", type=int, default=2, help="robots (and terrains) per plant, as env.robots_per_plant")
    args = p.parse_args(argv)
    if args.plants < 1 or args.robots_per_plant < 1:
        p.error("--plants and --robots-per-plant: must be >= 1")
    cases = [measure(kind, sr, args.plants, args.robots_per_plant) for sr in args.sr for kind in KINDS]
    for case in cases:
        flat = next(c for c in cases if c["kind"] == "flat" and c["sr"] == case["sr"])
        case["mb_vs_flat"] = case["mb_per_world"] / flat["mb_per_world"]
        case["build_s_vs_flat"] = case["build_s_per_world"] / flat["build_s_per_world"]
    report({"benchmark": "world_build", "robot": "anymal_c", "plants": args.plants,
            "robots_per_plant": args.robots_per_plant, "cases": cases, "machine": machine()}, args.json)


if __name__ == "__main__":
    main()
