"""Running a protocol end to end: recipes -> process pool -> rows."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from training.evaluation.pool import run_recipes
from training.evaluation.protocols import (
    DEFAULT_ROBOTS,
    ProtocolConfig,
    aggregate,
    build_recipes,
    protocol_config,
    with_checkpoint_time_step,
)
from training.evaluation.segment import SegmentResult


@dataclass
class Evaluation:
    """The outcome of one protocol run."""

    protocol: str
    checkpoint: str
    variant: str
    robots: list
    config: ProtocolConfig
    rows: list
    segments: list[SegmentResult]


def evaluate(protocol: str, checkpoint, robots=None, config: ProtocolConfig | None = None, workers: int = 1,
             progress: bool = True) -> Evaluation:
    """Run `protocol` for the controller in `checkpoint` on `robots` (default: the protocol's), at
    config's physics step, by default the one the checkpoint trained at."""
    from systems.checkpoint import load_checkpoint

    config = protocol_config(protocol) if config is None else config
    checkpoint = Path(checkpoint)
    networks, _, _ = load_checkpoint(checkpoint)  # refuses a bad checkpoint before any worker starts
    config = with_checkpoint_time_step(config, checkpoint)  # the report names the step it ran at
    robots = list(DEFAULT_ROBOTS[protocol] if robots is None else robots)
    recipes = build_recipes(protocol, config, str(checkpoint), robots)
    results = run_recipes(recipes, workers=workers, progress=progress, description=f"evaluate {protocol}")
    return Evaluation(protocol, str(checkpoint), networks.variant_name, [r.strip().lower() for r in robots],
                      config, aggregate(protocol, results), results)
