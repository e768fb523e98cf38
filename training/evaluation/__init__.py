"""Evaluation protocols of the paper: SR* (success, sweeps, stairs) and tracking RMSE.

``evaluate(protocol, checkpoint, robots, config, workers)`` runs a protocol over
the process pool; ``write_evaluation(evaluation, out_dir)`` writes JSON, CSV,
PNG plots and a Markdown report. See docs/evaluation.md.
"""

from training.evaluation.criterion import SuccessCriterion, judge_tracking
from training.evaluation.pool import run_recipes
from training.evaluation.protocols import (
    DEFAULT_ROBOTS,
    PROTOCOLS,
    ProtocolConfig,
    StairsGridConfig,
    SuccessConfig,
    SweepConfig,
    TrackingConfig,
    aggregate,
    build_recipes,
    protocol_config,
    segment_seed,
    with_checkpoint_time_step,
)
from training.evaluation.report import write_evaluation
from training.evaluation.run import Evaluation, evaluate
from training.evaluation.segment import SegmentRecipe, SegmentResult, add_payload, run_segment

__all__ = [
    "DEFAULT_ROBOTS", "PROTOCOLS", "Evaluation", "ProtocolConfig", "SegmentRecipe", "SegmentResult",
    "StairsGridConfig", "SuccessConfig", "SuccessCriterion", "SweepConfig", "TrackingConfig", "add_payload",
    "aggregate", "build_recipes", "evaluate", "judge_tracking", "protocol_config", "run_recipes", "run_segment",
    "segment_seed", "with_checkpoint_time_step", "write_evaluation",
]
