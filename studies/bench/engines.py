"""Benchmark of sma-sweep's inner loop and of its scaling (a bench script, not a test).

Part 1, per run, the two-FMU loop (SmaPid + SmaFinger, 20 s at 1 ms), every engine side by side
in this one process, each checked against the reference (tests/cosim/fmpy_master via
closed_loop.py, a fresh fmpy-scripted loop per run):
- fmpy_master, libcosim_master, ecos_master: the project's scripted masters, fresh per run;
- container + simulate_fmu: the sweep's container FMU run by fmpy.simulate_fmu, fresh per run;
- sweep fmpy / sweep container: sma-sweep's loops, instances reused (fmi2Reset), as on a worker.
Part 2, a study of --samples draws on a LocalCluster of 1 worker, then of 2 workers.

Prints Markdown tables ready to paste. The machine may be shared: the figures of one
invocation are comparable with each other, not with another day's.

    .venv/bin/python studies/bench/engines.py [--dist dist] [--runs 5] [--samples 24]
"""

import argparse
import os
import statistics
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests"))

import numpy as np  # noqa: E402

from sma_sweep import bundle, container_fmu, execute, runspec, study  # noqa: E402

STUDY = """
name = "bench"
system = "two_fmu"
dist = "{dist}"
samples = {samples}
seed = 1
stop_time = 20.0
step = 0.001
engine = "{engine}"
[vary]
"finger.A_s" = {{ dist = "uniform", delta = 2.0 }}
"finger.delay" = {{ dist = "uniform", low = 0.3, high = 0.5 }}
"""
A_S, DELAY, PHI_REF = 66.0, 0.45, 10.0


def load(tmp, dist, engine, samples):
    path = os.path.join(tmp, f"bench_{engine}.toml")
    with open(path, "w") as f:
        f.write(STUDY.format(dist=dist, samples=samples, engine=engine))
    return study.load(path)


def timed(fn, runs):
    times, result = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return times, result


def per_run_table(dist, runs, tmp):
    from cosim import ecos_master, libcosim_master
    from cosim.closed_loop import closed_loop
    from cosim.fmpy_master import Component, Connection
    from fmpy import simulate_fmu

    finger = {"phi0": 32.0, "T_phi0": 23.0, "T_wire0": 23.0, "A_s": A_S, "delay": DELAY}
    components = [Component("pid", os.path.join(dist, "SmaPid.fmu"), {"phi_ref": PHI_REF}),
                  Component("finger", os.path.join(dist, "SmaFinger.fmu"), finger)]
    connections = [Connection("pid", "T_cmd", "finger", "T_wire"), Connection("finger", "phi", "pid", "phi")]
    record = [("finger", "phi"), ("pid", "T_cmd")]

    rows = []
    t, ref = timed(lambda: closed_loop(dist, PHI_REF, 20.0, 1e-3, finger_start={"A_s": A_S, "delay": DELAY}), runs)
    reference = ref["finger.phi"]
    rows.append(("fmpy_master (reference)", t, None, reference))
    t, r = timed(lambda: libcosim_master.simulate(components, connections, 20.0, 1e-3, record), runs)
    rows.append(("libcosim_master", t, None, r["finger.phi"]))
    t, r = timed(lambda: ecos_master.simulate(components, connections, 20.0, 1e-3, record), runs)
    rows.append(("ecos_master", t, None, r["finger.phi"]))

    values = {"finger.A_s": A_S, "finger.delay": DELAY}
    s = load(tmp, dist, "container", 1)
    data = container_fmu.build(s)
    fmu = os.path.join(tmp, "container.fmu")
    with open(fmu, "wb") as f:
        f.write(data)
    t, r = timed(lambda: simulate_fmu(fmu, stop_time=20.0, output_interval=1e-3, output=["phi"],
                                      start_values={"finger.A_s": A_S, "finger.delay": DELAY}), runs)
    rows.append(("container + simulate_fmu", t, None, r["phi"]))

    for engine in ("fmpy", "container"):
        s = load(tmp, dist, engine, 1)
        files = execute.fmu_files(s)
        root = bundle.unzip_all(files, os.path.join(tmp, f"bundle_{engine}"))
        spec = runspec.make(s, engine, bundle.key_of(files))
        if engine == "container":
            from sma_sweep.loop_container import ContainerLoop as Loop
        else:
            from sma_sweep.loop_fmpy import FmpyLoop as Loop
        loop = Loop(spec, root)
        t0 = time.perf_counter()
        phi, _ = loop.run(values)
        first = time.perf_counter() - t0
        t, (phi, _) = timed(lambda: loop.run(values), runs)
        loop.close()
        rows.append((f"sweep {engine} (reused instances)", t, first, phi))

    base = statistics.median(rows[0][1])
    print(f"Per run, two-FMU loop 20 s at 1 ms, median of {runs} runs (one process, side by side):\n")
    print("| engine | s per run | runs/s per core | vs fmpy_master | first run (set-up included) | max abs(phi - reference) |")
    print("|---|---:|---:|---:|---:|---:|")
    for name, t, first, phi in rows:
        med = statistics.median(t)
        diff = float(np.max(np.abs(np.asarray(phi) - reference))) if len(phi) == len(reference) else float("nan")
        first_txt = f"{first:.3f} s" if first is not None else "(every run fresh)"
        print(f"| {name} | {med:.3f} | {1 / med:.1f} | {base / med:.1f}x | {first_txt} | {diff:.3g} |")
    return base


def scaling(dist, samples, tmp, base):
    s = load(tmp, dist, "container", samples)
    results = {}
    for workers in (1, 2):
        outcome = execute.run(s, workers=workers, progress=False)
        results[workers] = outcome.timing
    one, two = results[1]["samples_per_s"], results[2]["samples_per_s"]
    print(f"\nStudy of {samples} samples, container engine, LocalCluster (measured one after the other):\n")
    print("| workers | samples/s | per run on a worker | set-up: ship + unzip | first run extra (instantiate) |")
    print("|---:|---:|---:|---:|---:|")
    for w, t in results.items():
        extra = t["instantiate_extra_s"]
        print(f"| {w} | {t['samples_per_s']:.2f} | {t['per_run_s'] * 1e3:.1f} ms | {t['ship_and_unzip_s']:.2f} s | "
              f"{extra * 1e3:.1f} ms |" if extra is not None else "|")
    print(f"\n2 workers / 1 worker: {two / one:.2f}x; 1 worker vs one fmpy_master loop per core: "
          f"{one * base:.1f}x (fmpy_master {1 / base:.2f} runs/s)")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dist", default="dist")
    parser.add_argument("--runs", type=int, default=5, help="runs per engine in part 1")
    parser.add_argument("--samples", type=int, default=24, help="samples of the study in part 2")
    args = parser.parse_args()
    print(f"machine: {execute.cores()} cores, load average {os.getloadavg()[0]:.1f} at the start\n")
    with tempfile.TemporaryDirectory(prefix="sma-sweep-bench-") as tmp:
        base = per_run_table(args.dist, args.runs, tmp)
        scaling(args.dist, args.samples, tmp, base)
    print(f"\nload average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
