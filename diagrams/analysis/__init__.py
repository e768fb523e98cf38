"""Looking inside the controller with Drake: graph, system properties, linearisation, Hn sensitivity."""

from diagrams.analysis.graph import diagram_dot, write_diagram_graph
from diagrams.analysis.linearisation import (
    ClosedLoopLinearisation,
    ContinuousStateBlock,
    DiscreteGroupBlock,
    FloatingRobotBlock,
    SampledMap,
    closed_loop_linearisation,
    drake_linearisation,
    eigen_summary,
    finite_difference_jacobian,
)
from diagrams.analysis.properties import properties_markdown, supports_autodiff, system_properties
from diagrams.analysis.report import analyse
from diagrams.analysis.sensitivity import actor_heightmap_jacobian, heightmap_sensitivity

__all__ = [
    "ClosedLoopLinearisation", "ContinuousStateBlock", "DiscreteGroupBlock", "FloatingRobotBlock", "SampledMap",
    "actor_heightmap_jacobian", "analyse", "closed_loop_linearisation", "diagram_dot", "drake_linearisation",
    "eigen_summary", "finite_difference_jacobian", "heightmap_sensitivity", "properties_markdown",
    "supports_autodiff", "system_properties", "write_diagram_graph",
]
