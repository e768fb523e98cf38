"""Keep the checkpoint of the best policy-mean probe, so a run's peak survives what comes after it.

PPO maximises the return under the exploration noise, and the noise-free policy mean, the one that
evaluation and deployment run, can peak and then fall back as the noisy rollouts go on improving.
MorAL stage 2 did that: the mean reached 0.63 of the commanded planar speed at iteration 240 and
dropped to 0.23-0.28 by iteration 340. With ``keep_checkpoints: 3`` the 240 checkpoint had long been
pruned (docs/training.md). Stable-Baselines3's ``EvalCallback`` keeps a ``best_model`` for the same
reason; rsl_rl and legged_gym keep only the periodic saves.

With ``runner.keep_best`` and ``runner.mean_probe_every`` both on, every probe is scored
(`probe_score`). When a probe beats the best so far, the runner checkpoints that iteration as usual
(model + state pair, so it can be resumed or exported) and pruning leaves that pair alone.
``RUN_DIR/checkpoints/best.json`` records which iteration it is, its score and its probe metrics;
``ppal export RUN_DIR --iteration best`` ships it.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from training.checkpoint_files import checkpoint_file

BEST_FILE = "best.json"


def probe_score(stats: dict) -> float | None:
    """One number per probe, in [0, 1]: how closely the mean tracks, discounted by its falls.

    The mean of ``1 - |1 - ratio|`` over the planar-speed and yaw-rate ratios (1 for exact tracking, 0 for
    standing still or for twice the command), times the fraction of probe environments that did not
    fall. None when the stats hold no probe (or no ratio: no command was large enough to judge)."""
    falls = stats.get("policy_mean/falls_per_env")
    ratios = [stats[k] for k in ("policy_mean/planar_speed_ratio", "policy_mean/yaw_rate_ratio") if k in stats]
    if falls is None or not ratios or not all(math.isfinite(r) for r in ratios):
        return None
    tracking = sum(max(0.0, 1.0 - abs(1.0 - r)) for r in ratios) / len(ratios)
    return tracking * max(0.0, 1.0 - falls)


class BestProbe:
    """The best-scoring probe of a run and its checkpoint (see the module docstring)."""

    def __init__(self, checkpoint_dir):
        self.path = Path(checkpoint_dir) / BEST_FILE
        self.iteration: int | None = None
        self.score = -math.inf

    def restore(self, resumed_iteration: int) -> None:
        """Read best.json after a resume from `resumed_iteration`. A best that is later than that (a
        crash left it behind) or whose checkpoint is gone is forgotten: the resumed run redoes those
        iterations and would overwrite its files."""
        record = read_best(self.path.parent)
        if record is None or record["iteration"] > resumed_iteration:
            return
        if not (checkpoint_file(self.path.parent, record["iteration"]).is_file()
                and checkpoint_file(self.path.parent, record["iteration"], "state").is_file()):
            return
        self.iteration, self.score = record["iteration"], record["score"]

    def beats(self, stats: dict) -> bool:
        score = probe_score(stats)
        return score is not None and score > self.score

    def take(self, iteration: int, stats: dict) -> None:
        """Make `iteration` the best; call before its checkpoint is written (so pruning spares it) and
        `record` after (so best.json never names a checkpoint that is not there)."""
        self.iteration, self.score = iteration, probe_score(stats)

    def record(self, stats: dict) -> None:
        probe = {k: v for k, v in stats.items() if k.startswith("policy_mean/")}
        body = json.dumps({"iteration": self.iteration, "score": self.score, "probe": probe}, indent=2) + "\n"
        tmp = self.path.with_suffix(".json.tmp")
        tmp.write_text(body)
        tmp.replace(self.path)


def read_best(checkpoint_dir) -> dict | None:
    """RUN_DIR/checkpoints/best.json as a dict (iteration, score, probe), or None if the run has none."""
    path = Path(checkpoint_dir) / BEST_FILE
    if not path.is_file():
        return None
    record = json.loads(path.read_text())
    try:
        record["iteration"], record["score"] = int(record["iteration"]), float(record["score"])
    except (KeyError, TypeError, ValueError) as error:
        raise ValueError(f"{path}: needs an integer 'iteration' and a number 'score' ({error!r})") from None
    return record
