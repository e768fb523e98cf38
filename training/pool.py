"""Where rollout workers run: local processes (default) or Ray actors, with the same contract.

``pool.collect(requests)`` sends request i to worker i and returns their
results in order. A worker that dies (killed, out of memory, a segfault in the
simulator) or raises is *replaced*: a fresh worker is built from the same
recipe with ``generation + 1`` (new random streams, environments rebuilt) and
the request is sent again; the event goes to ``pool.events`` and the ``log``
callback. Only after ``max_restarts`` replacements in one run does the pool
give up with an error.
"""

import multiprocessing as mp
import os
import signal
import time
import traceback
from dataclasses import replace

from training.processes import WORKER_ENVIRONMENT, single_threaded_children
from training.vector_worker import worker_class
from training.worker import RolloutRequest, RolloutResult, WorkerSpec


class WorkerFailed(RuntimeError):
    pass


def _worker_main(connection, spec: WorkerSpec) -> None:
    # One BLAS thread per worker comes from the environment it was started in (training/processes.py).
    # Ctrl-C reaches the whole process group; the trainer decides when to stop (after its iteration,
    # training/commands/train.py), so a worker must not die in the middle of that iteration's rollout.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        try:
            worker = worker_class(spec)(spec)
        except Exception:  # noqa: BLE001 - any failure to build is reported to the pool, which replaces us
            connection.send(("error", traceback.format_exc()))
            return
        connection.send(("ready", os.getpid()))
        while True:
            request = connection.recv()
            if request is None:
                return
            try:
                result = ("ok", worker.collect(request))
            except Exception:  # noqa: BLE001 - whatever a simulation raises, the pool replaces this worker
                # A worker that raised may hold broken simulations: report, then exit to be replaced.
                connection.send(("error", traceback.format_exc()))
                return
            connection.send(result)
    except (EOFError, BrokenPipeError, ConnectionResetError):
        return  # the trainer is gone (finished, interrupted or killed): nothing left to answer


class _Base:
    def __init__(self, specs: list[WorkerSpec], timeout_s: float = 900.0, max_restarts: int = 20, log=print):
        self.specs = list(specs)
        self.timeout_s = float(timeout_s)
        self.max_restarts = int(max_restarts)
        self.log = log
        self.events: list[dict] = []
        self.restarts = 0

    def _replaced(self, i: int, reason: str) -> None:
        self.restarts += 1
        self.specs[i] = replace(self.specs[i], generation=self.specs[i].generation + 1)
        event = {"time": time.time(), "worker": i, "generation": self.specs[i].generation,
                 "reason": reason.strip().splitlines()[-1][:300] if reason.strip() else "unknown"}
        self.events.append(event)
        self.log(f"worker {i} replaced (generation {event['generation']}): {event['reason']}")
        if self.restarts > self.max_restarts:
            raise WorkerFailed(f"runner.max_worker_restarts ({self.max_restarts}) exceeded; last failure of "
                               f"worker {i}:\n{reason}")

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class ProcessPool(_Base):
    """Workers as ``multiprocessing`` processes (forkserver start: no inherited Drake or torch state)."""

    def __init__(self, specs, timeout_s=900.0, max_restarts=20, log=print, start_method: str = "forkserver"):
        super().__init__(specs, timeout_s, max_restarts, log)
        self._context = mp.get_context(start_method)  # see training/processes.py for the default
        self._processes: list = [None] * len(self.specs)
        self._connections: list = [None] * len(self.specs)
        for i in range(len(self.specs)):
            self._start(i)

    @property
    def pids(self) -> list[int]:
        return [p.pid for p in self._processes]

    def _start(self, i: int) -> None:
        parent, child = self._context.Pipe()
        process = self._context.Process(target=_worker_main, args=(child, self.specs[i]), daemon=True,
                                        name=f"ppal-rollout-{i}")
        with single_threaded_children():
            process.start()
        child.close()
        self._processes[i], self._connections[i] = process, parent

    def _stop(self, i: int) -> None:
        process, connection = self._processes[i], self._connections[i]
        if connection is not None:
            connection.close()
        if process is not None and process.is_alive():
            process.kill()
        if process is not None:
            process.join(timeout=5)

    def _receive(self, i: int, deadline: float):
        """('ok', result) / ('ready', pid) / ('error', text) from worker i, or ('died', why)."""
        process, connection = self._processes[i], self._connections[i]
        while True:
            try:
                if connection.poll(0.2):
                    return connection.recv()
            except (EOFError, OSError) as error:
                return "died", f"connection lost ({type(error).__name__}); exit code {process.exitcode}"
            if not process.is_alive():
                # Drain a message written just before exiting.
                try:
                    if connection.poll(0):
                        return connection.recv()
                except (EOFError, OSError):
                    pass
                return "died", f"process exited with code {process.exitcode}"
            if time.monotonic() > deadline:
                return "died", f"no answer within runner.worker_timeout_s = {self.timeout_s} s"

    def collect(self, requests: list[RolloutRequest], after_dispatch=None) -> list[RolloutResult]:
        """Results of `requests` (one per worker). `after_dispatch(pool)` runs once all are sent."""
        if len(requests) != len(self.specs):
            raise ValueError(f"collect: {len(requests)} requests for {len(self.specs)} workers")
        for i, request in enumerate(requests):
            self._send(i, request)
        if after_dispatch is not None:
            after_dispatch(self)
        results = []
        for i, request in enumerate(requests):
            while True:
                kind, payload = self._receive(i, time.monotonic() + self.timeout_s)
                if kind == "ready":
                    continue
                if kind == "ok":
                    results.append(payload)
                    break
                self._stop(i)
                self._replaced(i, payload)
                self._start(i)
                self._send(i, request)
        return results

    def _send(self, i: int, request) -> None:
        try:
            self._connections[i].send(request)
        except (BrokenPipeError, OSError):
            pass  # the receive loop notices the dead process and replaces it

    def close(self) -> None:
        for i, connection in enumerate(self._connections):
            try:
                connection.send(None)
            except (BrokenPipeError, OSError, AttributeError):
                pass
        for i in range(len(self._processes)):
            process = self._processes[i]
            if process is not None:
                process.join(timeout=10)
            self._stop(i)


class RayPool(_Base):
    """Workers as Ray actors (one CPU each), on a local Ray instance or a cluster (``address``)."""

    def __init__(self, specs, timeout_s=900.0, max_restarts=20, log=print, address: str = "", num_cpus=None):
        super().__init__(specs, timeout_s, max_restarts, log)
        try:
            import ray
        except ImportError as error:
            raise ValueError("runner.backend 'ray' needs Ray: pip install -e '.[distributed]'") from error
        self._ray = ray
        if not ray.is_initialized():
            env = {"env_vars": dict(WORKER_ENVIRONMENT)}
            if address:
                ray.init(address=address, runtime_env=env, log_to_driver=False)
            else:
                ray.init(num_cpus=num_cpus or len(self.specs), runtime_env=env, log_to_driver=False,
                         include_dashboard=False)
            self._owns_ray = True
        else:
            self._owns_ray = False
        self._actor_class = ray.remote(num_cpus=1, max_restarts=0)(worker_class(self.specs[0]))
        self._actors = [self._actor_class.remote(spec) for spec in self.specs]

    def collect(self, requests: list[RolloutRequest], after_dispatch=None) -> list[RolloutResult]:
        ray = self._ray
        if len(requests) != len(self.specs):
            raise ValueError(f"collect: {len(requests)} requests for {len(self.specs)} workers")
        futures = [actor.collect.remote(r) for actor, r in zip(self._actors, requests)]
        if after_dispatch is not None:
            after_dispatch(self)
        results = []
        for i, request in enumerate(requests):
            while True:
                try:
                    results.append(ray.get(futures[i], timeout=self.timeout_s))
                    break
                except (ray.exceptions.RayActorError, ray.exceptions.RayTaskError,
                        ray.exceptions.GetTimeoutError) as error:
                    ray.kill(self._actors[i], no_restart=True)
                    self._replaced(i, f"{type(error).__name__}: {error}")
                    self._actors[i] = self._actor_class.remote(self.specs[i])
                    futures[i] = self._actors[i].collect.remote(request)
        return results

    def close(self) -> None:
        for actor in self._actors:
            self._ray.kill(actor, no_restart=True)
        self._actors = []
        if self._owns_ray:
            self._ray.shutdown()


def make_pool(backend: str, specs, timeout_s: float, max_restarts: int, log=print, ray_address: str = ""):
    if backend == "process":
        return ProcessPool(specs, timeout_s, max_restarts, log)
    if backend == "ray":
        return RayPool(specs, timeout_s, max_restarts, log, address=ray_address)
    raise ValueError(f"runner.backend: must be 'process' or 'ray', got {backend!r}")
