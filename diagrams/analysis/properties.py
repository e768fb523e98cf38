"""A table of system properties: ports and sizes, state, update rates, direct feedthrough, AutoDiff support."""

from __future__ import annotations

from pydrake.systems.framework import PortDataType


def _port(port) -> dict:
    abstract = port.get_data_type() == PortDataType.kAbstractValued
    return {"name": port.get_name(), "size": None if abstract else int(port.size()),
            "type": "abstract" if abstract else "vector"}


def update_period(system) -> float | None:
    """The period of the system's periodic discrete updates (None: none, or not one unique period)."""
    if callable(getattr(system, "time_step", None)):  # MultibodyPlant: its step is not a declared event here
        return float(system.time_step()) if system.time_step() > 0 else None
    attribute = system.GetUniquePeriodicDiscreteUpdateAttribute()
    return None if attribute is None else float(attribute.period_sec())


def supports_autodiff(system) -> bool:
    """Whether Drake can convert `system` to AutoDiffXd (what its linearisation tools need)."""
    try:
        return system.ToAutoDiffXdMaybe() is not None
    except Exception:  # noqa: BLE001 - some systems throw instead of returning None
        return False


def system_properties(diagram, context=None) -> list[dict]:
    """One dict per system of `diagram` (the Diagram itself first, then depth-first), with its path."""
    rows = []

    def visit(system, path: str, depth: int, parent_context):
        ctx = parent_context if system is diagram else system.GetMyContextFromRoot(context)
        inputs = [_port(system.get_input_port(i)) for i in range(system.num_input_ports())]
        outputs = [_port(system.get_output_port(i)) for i in range(system.num_output_ports())]
        feedthrough = []
        if not hasattr(system, "GetSystems"):  # leaf: every input -> output pair that feeds through
            for i in range(system.num_input_ports()):
                for o in range(system.num_output_ports()):
                    if system.HasDirectFeedthrough(i, o):
                        feedthrough.append([inputs[i]["name"], outputs[o]["name"]])
        groups = [int(ctx.get_discrete_state(g).size()) for g in range(ctx.num_discrete_state_groups())]
        rows.append({
            "path": path, "name": system.get_name(), "type": system.GetSystemType(), "depth": depth,
            "kind": "diagram" if hasattr(system, "GetSystems") else "leaf",
            "inputs": inputs, "outputs": outputs,
            "continuous_states": int(ctx.num_continuous_states()), "discrete_state_groups": groups,
            "discrete_states": int(sum(groups)), "abstract_states": int(ctx.num_abstract_states()),
            "update_period": None if hasattr(system, "GetSystems") else update_period(system),
            "direct_feedthrough": feedthrough if not hasattr(system, "GetSystems") else None,
            "any_direct_feedthrough": bool(system.HasAnyDirectFeedthrough()),
            "autodiff": supports_autodiff(system),
        })
        if hasattr(system, "GetSystems"):
            for child in system.GetSystems():
                visit(child, f"{path}/{child.get_name()}", depth + 1, None)

    context = diagram.CreateDefaultContext() if context is None else context
    visit(diagram, diagram.get_name(), 0, context)
    return rows


def _ports_text(ports) -> str:
    return ", ".join(f"{p['name']} ({p['size'] if p['size'] is not None else 'abstract'})" for p in ports) or "–"


def properties_markdown(rows) -> str:
    """The property table as Markdown (one row per system)."""
    lines = ["| system | type | inputs | outputs | state (cont. / discrete groups / abstract) | "
             "update period (s) | direct feedthrough | AutoDiff |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        name = "&nbsp;&nbsp;" * r["depth"] + f"`{r['name']}`"
        kind = r["type"].replace("drake::systems::", "").replace("drake::multibody::", "").replace(
            "drake::geometry::", "").replace("<double>", "")
        state = f"{r['continuous_states']} / {r['discrete_state_groups'] or '–'} / {r['abstract_states']}"
        period = "–" if r["update_period"] is None else f"{r['update_period']:g}"
        if r["direct_feedthrough"] is None:
            feed = "yes" if r["any_direct_feedthrough"] else "no"
        else:
            feed = "; ".join(f"{a}→{b}" for a, b in r["direct_feedthrough"]) or "none"
            if len(r["direct_feedthrough"]) > 6:
                feed = f"{len(r['direct_feedthrough'])} pairs"
        lines.append(f"| {name} | {kind} | {_ports_text(r['inputs'])} | {_ports_text(r['outputs'])} | {state} | "
                     f"{period} | {feed} | {'yes' if r['autodiff'] else 'no'} |")
    return "\n".join(lines)
