"""Worker processes: one BLAS/OpenMP thread each, the pool gives the parallelism.

OpenBLAS and OpenMP read their thread counts when numpy / torch are imported, and
a forkserver or spawn child imports them while unpickling its target, before any
of its own code runs. So the variables must already be in the environment the
child inherits: :func:`single_threaded_children` sets them while processes start
(the forkserver, started with the first child, keeps that environment for every
later child) and restores the parent's afterwards.
"""

import contextlib
import multiprocessing
import os

WORKER_ENVIRONMENT = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


@contextlib.contextmanager
def single_threaded_children():
    saved = {k: os.environ.get(k) for k in WORKER_ENVIRONMENT}
    os.environ.update(WORKER_ENVIRONMENT)
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def process_context():
    """forkserver where available (no inherited Drake or torch state), else spawn."""
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
