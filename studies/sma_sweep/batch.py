"""The task a worker runs: a batch of samples through one reused inner loop.

One loop per (worker thread, bundle), created on first use: the FMUs are instantiated once per
worker thread and reset between runs. A run an FMU refuses is recorded as failed with its
message, and the batch goes on. A run that kills the worker process takes the batch with it;
execute.py re-runs that batch's samples one by one and records the culprit with `crashed`.
"""

import contextlib
import math
import os
import threading
import time

import numpy as np

from . import bundle, metrics
from .loop_base import RunFailed

# (thread id, bundle key, engine) -> loop: one per worker thread and bundle; one dict for the
# whole process, so the plugin's teardown (on another thread) can close them all
_LOOPS = {}
_LOOPS_LOCK = threading.Lock()
# fmpy changes the process's working directory while it loads a library and then goes back to
# the one it found. Two worker threads loading at once can leave the process in the other's
# binaries folder, which goes with its bundle. One load at a time.
_LOAD_LOCK = threading.Lock()


def _loop(spec):
    key = (threading.get_ident(), spec.bundle, spec.engine)
    with _LOOPS_LOCK:
        loop = _LOOPS.get(key)
    if loop is None:
        root = bundle.DIRS.get(spec.bundle)
        if root is None:
            raise RuntimeError(f"FMU bundle {spec.bundle} is not on this worker: register the "
                               "FmuBundle plugin first")
        if spec.engine == "container":
            from .loop_container import ContainerLoop as Loop
        else:
            from .loop_fmpy import FmpyLoop as Loop
        with _LOAD_LOCK:
            loop = Loop(spec, root)
        with _LOOPS_LOCK:
            _LOOPS[key] = loop
    return loop


# loops a batch is running now (their thread owns them), and those of them to unload after it
_BUSY = set()
_RETIRED = set()


def _unload(loop):
    getattr(loop, "unload", loop.close)()


def close_loops(bundle_key):
    """Closes every loop of the bundle and unloads its libraries (the plugin's teardown). A
    loop a batch is still running (the study stopped early) is unloaded by that batch when it
    ends: freeing a library under a running FMU would crash the worker."""
    with _LOOPS_LOCK:
        mine = [_LOOPS.pop(k) for k in [k for k in _LOOPS if k[1] == bundle_key]]
        idle = [loop for loop in mine if loop not in _BUSY]
        _RETIRED.update(loop for loop in mine if loop in _BUSY)
    for loop in idle:
        _unload(loop)


@contextlib.contextmanager
def _using(loop):
    with _LOOPS_LOCK:
        _BUSY.add(loop)
    try:
        yield loop
    finally:
        with _LOOPS_LOCK:
            _BUSY.discard(loop)
            retired = loop in _RETIRED
            _RETIRED.discard(loop)
        if retired:
            _unload(loop)


def run_one(spec, loop, sample_id, values):
    """(row dict, decimated phi or None) of one sample."""
    row = {"sample": sample_id}
    try:
        phi, t_cmd = loop.run(values)
    except RunFailed as e:
        row.update(metrics.failed())
        row["error"] = str(e)
        return row, None
    target, start = spec.final_target(values)
    # the commands the plant stepped with: Jacobi hands row k to the step from t_k, Gauss-Seidel
    # the PID's new command of that step (row k + 1)
    applied = t_cmd[1:] if spec.scheme == "gauss_seidel" else t_cmd[:-1]
    row.update(metrics.compute(phi, applied, spec.step, target, start, spec.band,
                               spec.max_settling_time, spec.max_overshoot))
    row["error"] = None
    return row, phi[::spec.record_every].copy()


def crashed(spec, sample_id, error):
    """The result of a batch of one sample whose run killed its worker process: a failed row
    with `error`, a NaN trajectory, no timing."""
    row = {"sample": sample_id} | metrics.failed() | {"error": error}
    return {"rows": [row], "trajectories": np.full((1, n_points(spec)), math.nan), "seconds": 0.0,
            "cpu_seconds": 0.0, "first_run_s": None, "crashed": True}


def n_points(spec):
    return spec.n_steps // spec.record_every + 1


class _Reporter:
    """Sends the batch's progress to the client as a dask event, at most every `PERIOD_S`:
    {"batch": label, "done": samples finished, "failed": of which failed}."""

    PERIOD_S = 0.25

    def __init__(self, progress):
        self.worker = None
        if progress is not None:
            from distributed import get_worker

            try:
                self.worker = get_worker()
            except ValueError:  # not in a dask worker (a direct call): nobody to tell
                pass
            self.topic, self.label = progress
        self.last = time.monotonic()

    def __call__(self, done, failed):
        now = time.monotonic()
        if self.worker is not None and now - self.last >= self.PERIOD_S:
            self.worker.log_event(self.topic, {"batch": self.label, "done": done, "failed": failed})
            self.last = now


def run_batch(spec, batch, crash_sample=None, progress=None):
    """Runs [(sample id, values)]; returns {"rows", "trajectories", "seconds", "first_run_s"}.

    `progress` = (event topic, batch label): the worker reports finished samples on that
    topic. `crash_sample` is a test hook: the worker process exits (os._exit, as a segfaulting
    FMU would end it) when it reaches that sample id."""
    start, cpu_start = time.perf_counter(), time.process_time()
    report = _Reporter(progress)
    with _using(_loop(spec)) as loop:
        fresh = loop.runs == 0
        rows, trajectories = [], []
        failed = 0
        for i, (sample_id, values) in enumerate(batch):
            if crash_sample is not None and sample_id == crash_sample:
                os._exit(70)
            t0 = time.perf_counter()
            row, phi = run_one(spec, loop, sample_id, values)
            if i == 0 and fresh:
                first_run = time.perf_counter() - t0
            rows.append(row)
            trajectories.append(phi if phi is not None else np.full(n_points(spec), math.nan))
            failed += row["error"] is not None
            report(i + 1, failed)
    seconds, cpu_seconds = time.perf_counter() - start, time.process_time() - cpu_start
    return {"rows": rows, "trajectories": np.array(trajectories), "seconds": seconds,
            "cpu_seconds": cpu_seconds, "first_run_s": first_run if fresh else None, "crashed": False}
