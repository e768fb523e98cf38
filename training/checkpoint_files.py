"""How a run directory names its checkpoints: RUN_DIR/checkpoints/<prefix>_<N, 6 digits>.pt.

``model`` files hold the networks (systems/checkpoint.py), ``state`` files what a resume needs
besides (training/runner.py). One place spells the name, so writers (the runner, distillation) and
readers (resume, export) cannot drift apart.
"""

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
