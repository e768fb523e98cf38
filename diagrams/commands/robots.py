"""`ppal robots`: the reference robots with their role, mass, stance and descriptor."""

from __future__ import annotations

from diagrams.commands.output import add_json_flag, emit


def register(subparsers) -> None:
    p = subparsers.add_parser("robots", help="list the reference robots",
                              description="List each reference robot: role (train/test), total mass, nominal "
                                          "standing height, nominal foot positions and descriptor o_m.")
    p.add_argument("--save-yaml", metavar="DIR", default=None,
                   help="also write each reference robot's morphology to DIR/<name>.yaml: a starting point for "
                        "your own robot, which ppal simulate --robot and ppal evaluate --robots accept")
    add_json_flag(p)
    p.set_defaults(func=run)


def robot_summary(name: str) -> dict:
    from models.descriptor import DESCRIPTOR_NAMES, descriptor
    from models.heightmap_grid import scan_grid_for
    from models.kinematics import foot_positions, nominal_standing_height
    from models.morphology import LEG_NAMES
    from models.reference_robots import REFERENCE_ROBOTS

    ref = REFERENCE_ROBOTS[name]
    m = ref.build()
    feet = foot_positions(m)
    summary = {
        "name": name,
        "display_name": ref.display_name,
        "role": ref.role,
        "total_mass": m.total_mass,
        "published_total_mass": ref.published_total_mass,
        "nominal_standing_height": nominal_standing_height(m),
        "nominal_foot_positions": {leg: feet[i].tolist() for i, leg in enumerate(LEG_NAMES)},
        "descriptor": dict(zip(DESCRIPTOR_NAMES, descriptor(m).tolist())),
        # Heightmap scan points (108 x 2) in the base frame, x-major (point k = i * 9 + j).
        "scan_grid": scan_grid_for(m).tolist(),
    }
    return summary


def run(args) -> int:
    from models.reference_robots import REFERENCE_ROBOTS

    robots = [robot_summary(n) for n in REFERENCE_ROBOTS]
    if args.save_yaml is not None:
        from pathlib import Path

        out = Path(args.save_yaml)
        out.mkdir(parents=True, exist_ok=True)
        for r in robots:
            path = out / f"{r['name']}.yaml"
            REFERENCE_ROBOTS[r["name"]].build().save_yaml(path)
            r["yaml"] = str(path)
    lines = [f"{'robot':<10} {'role':<6} {'mass kg':>8} {'stand m':>8}  foot LF (x, y, z) m"]
    for r in robots:
        lf = r["nominal_foot_positions"]["LF"]
        lines.append(f"{r['name']:<10} {r['role']:<6} {r['total_mass']:>8.3f} {r['nominal_standing_height']:>8.4f}"
                     f"  ({lf[0]:+.4f}, {lf[1]:+.4f}, {lf[2]:+.4f})")
    emit({"robots": robots}, args.json, "\n".join(lines))
    return 0
