"""How a run directory names its checkpoints: RUN_DIR/checkpoints/<prefix>_<N, 6 digits>.pt.

``model`` files hold the networks (systems/checkpoint.py), ``state`` files what a resume needs
besides (training/runner.py). One place spells the name, so writers (the runner, distillation) and
readers (resume, export) cannot drift apart; what a resume does to a run's metrics.jsonl lives here
too.
"""

import json
import re
from pathlib import Path


def checkpoint_file(directory, iteration: int, prefix: str = "model") -> Path:
    """DIRECTORY/<prefix>_<iteration, zero-padded to 6 digits>.pt."""
    return Path(directory) / f"{prefix}_{int(iteration):06d}.pt"


def checkpoint_iteration(path, prefix: str = "model") -> int | None:
    """N of a checkpoint file named <prefix>_N.pt, else None (temporary files of atomic writes too)."""
    match = re.fullmatch(rf"{prefix}_(\d+)\.pt", Path(path).name)
    return int(match.group(1)) if match else None


def checkpoint_iterations(directory, prefix: str) -> list[int]:
    """Sorted N of the <prefix>_N.pt files in `directory`."""
    found = (checkpoint_iteration(p, prefix) for p in Path(directory).glob(f"{prefix}_*.pt"))
    return sorted(i for i in found if i is not None)


def latest_checkpoint(run_dir) -> int | None:
    """The newest iteration with both a model and a state file in RUN_DIR/checkpoints."""
    directory = Path(run_dir) / "checkpoints"
    models = set(checkpoint_iterations(directory, "model"))
    iterations = [i for i in checkpoint_iterations(directory, "state") if i in models]
    return iterations[-1] if iterations else None


def state_beside(model_path) -> Path | None:
    """The state_N.pt beside a run's model_N.pt (optimiser, curricula, RNGs), None if there is none."""
    i = checkpoint_iteration(model_path)
    state = None if i is None else checkpoint_file(Path(model_path).parent, i, "state")
    return state if state is not None and state.is_file() else None


def truncate_metrics(path, iteration: int) -> None:
    """Drop the lines of metrics.jsonl `path` past `iteration`, the checkpoint a run resumes from (a
    crash can leave some), so the record reads as one run; tmp + rename."""
    path = Path(path)
    if not path.exists():
        return
    kept = [line for line in path.read_text().splitlines()
            if line.strip() and json.loads(line).get("iteration", 0) <= iteration]
    tmp = path.with_suffix(".jsonl.tmp")
    tmp.write_text("".join(line + "\n" for line in kept))
    tmp.replace(path)
