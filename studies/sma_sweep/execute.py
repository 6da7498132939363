"""Runs a study's samples on dask.distributed and collects every sample exactly once.

- Cluster: a LocalCluster of one single-threaded worker process per core (or `workers`) on
  127.0.0.1, or the running scheduler at `scheduler` (workers started with `dask worker`
  need sma-sweep installed, nothing else: the FMUs come from this client).
- The FMUs go to the workers in an FmuBundle plugin (bytes); the task arguments are a RunSpec
  and a batch of (sample id, values), plain data.
- Batches: about four per worker, at most `MAX_BATCH` samples each, so a task lasts seconds
  and the scheduler's per-task cost (milliseconds) stays a small share.
- A worker that dies loses its running task; the scheduler runs it again on another worker.
  Results are stored by batch index and every sample id is checked to appear exactly once.
"""

import logging
import math
import os
import time

from distributed import Client, LocalCluster, as_completed
from tqdm import tqdm

from . import batch as batch_task
from . import bundle, container_fmu, design, runspec

MAX_BATCH = 50


def cores():
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def fmu_files(study):
    """{bundle file name: bytes} for the study's engine."""
    if study.engine == "container":
        return {"container.fmu": container_fmu.build(study)}
    files = {}
    for component, path in study.fmu_paths.items():
        with open(path, "rb") as f:
            files[f"{component}.fmu"] = f.read()
    return files


def batches(samples, n_workers, size=None):
    if size is None:
        size = max(1, min(MAX_BATCH, math.ceil(len(samples) / (4 * max(1, n_workers)))))
    return [samples[i:i + size] for i in range(0, len(samples), size)]


def local_cluster(n_workers):
    return LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                        host="127.0.0.1", dashboard_address=None, silence_logs=logging.ERROR)


class Outcome:
    """What run() collected: rows and trajectories by sample id, and how long it took."""

    def __init__(self, samples, rows, trajectories, timing):
        self.samples = samples
        self.rows = rows
        self.trajectories = trajectories
        self.timing = timing


def run(study, workers=None, scheduler=None, progress=True, batch_size=None, on_batch_done=None):
    """Runs every sample of `study`; returns an Outcome. `on_batch_done(client, n_done)` is
    called after each finished batch (the tests kill a worker from it)."""
    t_start = time.perf_counter()
    samples = design.samples(study)
    files = fmu_files(study)
    key = bundle.key_of(files)
    spec = runspec.make(study, study.engine, key)
    t_built = time.perf_counter()
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        cluster = local_cluster(workers or cores())
        client = Client(cluster)
    try:
        plugin = bundle.FmuBundle(files)
        client.register_plugin(plugin, name=plugin.name)
        t_shipped = time.perf_counter()
        n_workers = len(client.scheduler_info(n_workers=-1)["workers"])
        parts = batches([(s.id, s.values) for s in samples], n_workers, batch_size)
        futures = {client.submit(batch_task.run_batch, spec, part, pure=False,
                                 key=f"sma-sweep-{key}-{i}-{os.getpid()}-{time.time_ns()}"): i
                   for i, part in enumerate(parts)}
        results = {}
        bar = tqdm(total=len(samples), unit="sample", disable=not progress, smoothing=0.05,
                   desc=study.name, dynamic_ncols=True)
        try:
            for future in as_completed(futures):
                i = futures[future]
                if i in results:
                    raise RuntimeError(f"batch {i} came back twice")
                results[i] = future.result()
                bar.update(len(parts[i]))
                if on_batch_done is not None:
                    on_batch_done(client, len(results))
        finally:
            bar.close()
        t_done = time.perf_counter()
        client.unregister_worker_plugin(plugin.name)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    rows, trajectories = {}, {}
    for i in sorted(results):
        for row, phi in zip(results[i]["rows"], results[i]["trajectories"]):
            if row["sample"] in rows:
                raise RuntimeError(f"sample {row['sample']} was counted twice")
            rows[row["sample"]] = row
            trajectories[row["sample"]] = phi
    missing = sorted({s.id for s in samples} - set(rows))
    if missing:
        raise RuntimeError(f"samples lost: {missing[:10]}")
    busy = sum(r["seconds"] for r in results.values())
    first = [r["first_run_s"] for r in results.values() if r["first_run_s"] is not None]
    steady = [r["seconds"] / len(parts[i]) for i, r in results.items() if r["first_run_s"] is None]
    per_run = sorted(steady)[len(steady) // 2] if steady else busy / len(samples)
    timing = {
        "workers": n_workers,
        "batches": len(parts),
        "batch_size": len(parts[0]),
        "build_s": t_built - t_start,
        "ship_and_unzip_s": t_shipped - t_built,
        "simulate_wall_s": t_done - t_shipped,
        "samples_per_s": len(samples) / (t_done - t_shipped),
        "worker_busy_s": busy,
        "per_run_s": per_run,
        "first_run_s": sorted(first)[len(first) // 2] if first else None,
        "instantiate_extra_s": (sorted(first)[len(first) // 2] - per_run) if first else None,
    }
    return Outcome(samples, rows, trajectories, timing)
