"""`analyse`: graph, property table, closed-loop linearisation and Hn sensitivity of one controller, as files."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from diagrams.analysis.graph import write_diagram_graph
from diagrams.analysis.linearisation import closed_loop_linearisation
from diagrams.analysis.properties import properties_markdown, system_properties
from diagrams.analysis.sensitivity import heightmap_sensitivity, plot_importance
from diagrams.commands.output import to_plain


def plot_eigenvalues(result: dict, path) -> str:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(4.2, 4.2))
    theta = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(theta), np.sin(theta), color="0.6", lw=1)
    ax.scatter(result["eigenvalues_real"], result["eigenvalues_imag"], s=12, color="tab:red")
    ax.set_aspect("equal")
    ax.set_xlabel("Re λ")
    ax.set_ylabel("Im λ")
    ax.set_title(f"closed loop, {result['variant']} on {result['robot']}: ρ = {result['spectral_radius']:.6f} "
                 f"({result['verdict']})", fontsize=9)
    fig.savefig(path, dpi=110, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    return str(path)


def analyse(networks, morphology, out_dir, checkpoint: str | None = None, settle_seconds: float = 3.0,
            sensitivity_seconds: float = 2.0, seed: int = 0, linearise: bool = True) -> dict:
    """Write the analysis of `networks` on `morphology` to `out_dir`; the result (also analysis.json)."""
    from diagrams.closed_loop import make_closed_loop

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    variant = networks.variant_name
    loop = make_closed_loop(morphology, networks, variant, seed=seed)
    graph = write_diagram_graph(loop.diagram, out, "closed_loop")
    controller_graph = write_diagram_graph(loop.controller, out, "controller")
    properties = system_properties(loop.diagram)
    linear = closed_loop_linearisation(networks, morphology, settle_seconds=settle_seconds).as_dict() \
        if linearise else None
    sensitivity = heightmap_sensitivity(networks, morphology, seconds=sensitivity_seconds, seed=seed)
    plots = {"sensitivity": plot_importance(sensitivity, loop.heightmap_sensor.scan_points(),
                                            out / "heightmap_sensitivity.png")}
    if linear is not None:
        plots["eigenvalues"] = plot_eigenvalues(linear, out / "eigenvalues.png")
    result = {"variant": variant, "robot": morphology.name, "checkpoint": checkpoint, "graph": graph,
              "controller_graph": controller_graph, "properties": properties, "linearisation": linear,
              "sensitivity": sensitivity, "plots": plots,
              "json": str(out / "analysis.json"), "report": str(out / "report.md")}
    (out / "analysis.json").write_text(json.dumps(to_plain(result), indent=1) + "\n")
    (out / "properties.md").write_text(properties_markdown(properties) + "\n")
    (out / "report.md").write_text(markdown_report(result) + "\n")
    return result


def markdown_report(result: dict) -> str:
    s = result["sensitivity"]
    lines = [f"# PPAL-Drake analysis: `{result['variant']}` on `{result['robot']}`", "",
             f"- checkpoint: `{result['checkpoint']}`" if result["checkpoint"] else
             "- checkpoint: none (freshly initialised networks)", "",
             "## Diagram", ""]
    if result["graph"]["png"]:
        lines += ["![closed loop](closed_loop.png)", "", "[SVG](closed_loop.svg) · "
                  "[controller SVG](controller.svg) · [dot](closed_loop.dot)", ""]
    else:
        lines += [f"Graph not rendered ({result['graph']['renderer']}); Graphviz source: closed_loop.dot", ""]
    lines += ["## System properties", "", properties_markdown(result["properties"]), ""]
    lin = result["linearisation"]
    if lin is not None:
        blocks = ", ".join(f"{label} ({n})" for label, n in lin["state_blocks"])
        lines += [
            "## Closed loop linearised at the standing equilibrium", "",
            f"- method: **{lin['method'].replace('_', ' ')}** (central differences, ε = {lin['epsilon']:g}); "
            f"no AutoDiff support in: {', '.join(lin['systems_without_autodiff'])}",
            f"- map over {lin['period']:g} s (control period {lin['control_period']:g} s), "
            f"{lin['state_dimension']} coordinates: {blocks}; neutral cyclic coordinates left out: "
            f"{', '.join(lin['neutral_modes'])}",
            f"- linearisation point: base {lin['base_height']:.3f} m above the ground "
            f"({'standing' if lin['standing'] else 'NOT standing'}), equilibrium residual "
            f"max |F(z*) − z*| = {lin['equilibrium_residual']:.2e}",
            f"- spectral radius **{lin['spectral_radius']:.6f}** per map step "
            f"({lin['spectral_radius_per_control_period']:.6f} per control period): **{lin['verdict']}** "
            f"(1 ± {lin['tolerance_per_control_period']:g} per control period counts as marginal); "
            f"{lin['slow_modes']} mode(s) within 1e-3 of the unit circle — standing on friction contacts, "
            "a continuum of stances is in equilibrium, so neutral modes at |λ| ≈ 1 are expected", "",
            "![eigenvalues](eigenvalues.png)", "",
            "| # | Re λ | Im λ | abs λ |", "|---|---|---|---|",
        ]
        for i, (re, im) in enumerate(zip(lin["eigenvalues_real"][:10], lin["eigenvalues_imag"][:10])):
            lines.append(f"| {i + 1} | {re:.6f} | {im:.6f} | {math.hypot(re, im):.6f} |")
        lines.append("")
    lines += [
        "## Sensitivity of the actor to heightmap noise", "",
        f"Over {s['operating_points']} operating points of a {s['seconds']:g} s run (seed {s['seed']}); "
        + ("the actor reads Hⁿ." if s["actor_reads_heightmap"] else "the actor does **not** read Hⁿ (blind)."), "",
        "| quantity | value |", "|---|---|",
        f"| mean ‖∂a/∂Hⁿ‖_F | {s['jacobian_frobenius_mean']:.4g} |",
        f"| mean ‖∂a/∂Hⁿ‖_2 | {s['jacobian_spectral_mean']:.4g} |",
        f"| RMS ‖Δa‖ per cm of uniform scan noise | {s['rms_action_per_cm']:.4g} |",
        f"| RMS ‖Δq_des‖ per cm (rad) | {s['rms_q_des_per_cm']:.4g} |",
        f"| ‖Δa‖ for a 1 cm offset of the whole scan | {s['offset_action_per_cm']:.4g} |",
        f"| Monte-Carlo mean ‖Δa‖, 1 cm noise | {s['mc_action_change_1cm']:.4g} |",
        f"| Monte-Carlo mean ‖Δa‖, 10 cm noise | {s['mc_action_change_10cm']:.4g} |",
        f"| largest ‖Δa‖ through the Diagram, 1 cm noise | {s['diagram_max_action_change_1cm']:.4g} |", "",
        "![sensitivity](heightmap_sensitivity.png)", ""]
    return "\n".join(lines)
