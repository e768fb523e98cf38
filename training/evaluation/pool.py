"""A small process pool that runs evaluation recipes.

Recipes (plain dataclasses with their seed) go to worker processes started with
the ``forkserver`` method (``spawn`` where forkserver is unavailable); no
Diagram or Context is ever pickled. Each worker loads the checkpoint once and
uses one BLAS/OpenMP thread. Results come back in recipe order whatever the
completion order, so a run is reproducible for any number of workers. A tqdm
progress bar goes to stderr.
"""

from __future__ import annotations

from tqdm import tqdm

from training.evaluation.segment import SegmentRecipe, SegmentResult, _init_worker, run_segment
from training.processes import process_context, single_threaded_children


def _run_indexed(item: tuple[int, SegmentRecipe]) -> SegmentResult:
    index, recipe = item
    return run_segment(recipe, index)


def run_recipes(recipes: list[SegmentRecipe], workers: int = 1, progress: bool = True,
                description: str = "segments") -> list[SegmentResult]:
    """Run every recipe; `workers` 1 runs them in this process, more in a process pool."""
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers: must be an integer >= 1, got {workers!r}")
    recipes = list(recipes)
    results: list[SegmentResult | None] = [None] * len(recipes)
    bar = tqdm(total=len(recipes), desc=description, unit="seg", disable=not progress, leave=False)
    try:
        if workers == 1 or len(recipes) <= 1:
            for i, recipe in enumerate(recipes):
                results[i] = run_segment(recipe, i)
                bar.update()
        else:
            with single_threaded_children():
                pool = process_context().Pool(min(workers, len(recipes)), initializer=_init_worker)
            with pool:
                for result in pool.imap_unordered(_run_indexed, list(enumerate(recipes)), chunksize=1):
                    results[result.index] = result
                    bar.update()
    finally:
        bar.close()
    return results  # type: ignore[return-value]
