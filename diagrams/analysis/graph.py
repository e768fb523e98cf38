"""The Diagram's graph: Drake's Graphviz description rendered with pydot (SVG and PNG)."""

from __future__ import annotations

from pathlib import Path


def diagram_dot(diagram, max_depth: int | None = None) -> str:
    """Drake's Graphviz (dot) text of `diagram`, expanded `max_depth` levels (None: all)."""
    if max_depth is None:
        return diagram.GetGraphvizString()
    if not (isinstance(max_depth, int) and max_depth >= 0):
        raise ValueError(f"max_depth: must be an integer >= 0 or None, got {max_depth!r}")
    return diagram.GetGraphvizString(max_depth=max_depth)


def write_diagram_graph(diagram, out_dir, stem: str = "diagram", max_depth: int | None = None) -> dict:
    """Write `stem`.dot, `stem`.svg and `stem`.png of `diagram` to `out_dir`; their paths.

    Rendering needs Graphviz's ``dot`` program (pydot calls it); without it only
    the .dot file is written and the others are reported as None.
    """
    import pydot

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    text = diagram_dot(diagram, max_depth)
    paths = {"dot": out / f"{stem}.dot", "svg": out / f"{stem}.svg", "png": out / f"{stem}.png"}
    paths["dot"].write_text(text)
    graphs = pydot.graph_from_dot_data(text)
    if not graphs:
        raise RuntimeError("pydot could not parse Drake's Graphviz output")
    result = {"dot": str(paths["dot"]), "svg": None, "png": None, "renderer": None}
    try:
        graphs[0].write_svg(str(paths["svg"]))
        graphs[0].write_png(str(paths["png"]))
        result.update(svg=str(paths["svg"]), png=str(paths["png"]), renderer="graphviz dot")
    except (FileNotFoundError, OSError, AssertionError) as error:  # no `dot` executable
        result["renderer"] = f"not rendered: {error}"
    return result
