"""Benchmark of sma-sweep's inner loop and of its scaling (a bench script, not a test).

Part 1, per run, the two-FMU loop (SmaPid + SmaFinger, 20 s at 1 ms), every engine side by side
in this one process, each checked against the reference (tests/cosim/fmpy_master via
closed_loop.py, a fresh fmpy-scripted loop per run):
- fmpy_master, libcosim_master, ecos_master: the project's scripted masters, fresh per run;
- container + simulate_fmu: the sweep's container FMU run by fmpy.simulate_fmu, fresh per run;
- sweep fmpy / sweep container: sma-sweep's loops, instances reused (fmi2Reset), as on a worker.
All engines take their start values from the one system definition (the study's resolved
starts, sma_sweep/systems.py); the largest deviation from the reference is printed and
asserted below MAX_DEVIATION_DEG.
Part 2, a study of --samples draws on a LocalCluster of 1 worker, then of 2 workers.

Prints Markdown tables ready to paste. The machine may be shared: the figures of one
invocation are comparable with each other, not with another day's.

    .venv/bin/python studies/bench/engines.py [--dist dist] [--runs 5] [--samples 48] [--rounds 2]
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
# All engines run the same system, so they agree to round-off: libcosim's nanosecond clock
# moves h by ≤ 2.3e-15 s (tests/cosim/bounds.py; 4e-13 deg measured with tracking), the
# others are exact. A start value the bench forgot shows as degrees (5.44 deg before).
MAX_DEVIATION_DEG = 1e-6


def load(tmp, dist, engine, samples):
    path = os.path.join(tmp, f"bench_{engine}.toml")
    with open(path, "w") as f:
        f.write(STUDY.format(dist=dist, samples=samples, engine=engine))
    return study.load(path)


def interleaved(engines, runs):
    """Wall time of every run, {name: [s]}: round r runs each engine once, so load changes on
    a shared machine hit every engine alike; and the last result of each."""
    times = {name: [] for name in engines}
    results = {}
    for _ in range(runs):
        for name, fn in engines.items():
            t0 = time.perf_counter()
            results[name] = fn()
            times[name].append(time.perf_counter() - t0)
    return times, results


def per_run_table(dist, runs, tmp):
    from cosim import ecos_master, libcosim_master
    from cosim.closed_loop import closed_loop
    from cosim.fmpy_master import Component, Connection
    from fmpy import simulate_fmu

    values = {"finger.A_s": A_S, "finger.delay": DELAY}
    s = load(tmp, dist, "container", 1)
    # Every engine runs the one system: the study's resolved start values (sma_sweep.systems'
    # defaults, the tracking PID's internal finger mirrored from the plant's) plus this run's
    # values, never a second hand-written copy.
    starts = run_starts(s, values)
    components = [Component(c, os.path.join(dist, fmu), starts[c]) for c, fmu in s.system.fmus.items()]
    connections = [Connection(c.src, c.src_var, c.dst, c.dst_var) for c in s.system.connections]
    record = [("finger", "phi"), ("pid", "T_cmd")]
    fmu = os.path.join(tmp, "container.fmu")
    with open(fmu, "wb") as f:
        f.write(container_fmu.build(s))
    loops, first = {}, {}
    for engine in ("fmpy", "container"):
        s = load(tmp, dist, engine, 1)
        files = execute.fmu_files(s)
        root = bundle.unzip_all(files, os.path.join(tmp, f"bundle_{engine}"))
        spec = runspec.make(s, engine, bundle.key_of(files))
        if engine == "container":
            from sma_sweep.loop_container import ContainerLoop as Loop
        else:
            from sma_sweep.loop_fmpy import FmpyLoop as Loop
        loops[engine] = Loop(spec, root)
        t0 = time.perf_counter()
        loops[engine].run(values)
        first[engine] = time.perf_counter() - t0

    engines = {
        "fmpy_master (reference)": lambda: closed_loop(dist, PHI_REF, 20.0, 1e-3, pid_start=starts["pid"],
                                                       finger_start=starts["finger"])["finger.phi"],
        "libcosim_master": lambda: libcosim_master.simulate(components, connections, 20.0, 1e-3, record)["finger.phi"],
        "ecos_master": lambda: ecos_master.simulate(components, connections, 20.0, 1e-3, record)["finger.phi"],
        "container + simulate_fmu": lambda: simulate_fmu(
            fmu, stop_time=20.0, output_interval=1e-3, output=["phi"],
            start_values=values)["phi"],
        "sweep fmpy (reused instances)": lambda: loops["fmpy"].run(values)[0],
        "sweep container (reused instances)": lambda: loops["container"].run(values)[0],
    }
    times, results = interleaved(engines, runs)
    c_loop = [container_c_loop(loops["container"]) for _ in range(runs)]
    for loop in loops.values():
        loop.close()
    reference = results["fmpy_master (reference)"]
    base_name = "fmpy_master (reference)"
    base = statistics.median(times[base_name])
    print(f"Per run, two-FMU loop 20 s at 1 ms, {runs} interleaved rounds (one process, side by side):\n")
    print("| engine | median s per run | runs/s per core | speed-up vs fmpy_master (median of rounds) "
          "| first run (set-up included) | max abs(phi - reference), deg |")
    print("|---|---:|---:|---:|---:|---:|")
    deviations = {}
    for name, t in times.items():
        med = statistics.median(t)
        ratio = statistics.median(b / x for b, x in zip(times[base_name], t))
        phi = np.asarray(results[name])
        diff = float(np.max(np.abs(phi - reference))) if len(phi) == len(reference) else float("nan")
        deviations[name] = diff
        engine = name.split()[1] if name.startswith("sweep") else None
        first_txt = f"{first[engine]:.3f} s" if engine in first else "(every run fresh)"
        print(f"| {name} | {med:.3f} | {1 / med:.1f} | {ratio:.1f}x | {first_txt} | {diff:.3g} |")
    print(f"\nThe container's own C loop, one fmi2DoStep(0, 20 s) = 20000 internal steps, nothing "
          f"recorded: median {statistics.median(c_loop) * 1e3:.1f} ms of {runs}")
    worst = max(deviations, key=lambda n: (np.isnan(deviations[n]), deviations[n]))
    print(f"Max deviation from the reference over all engines: {deviations[worst]:.3g} deg ({worst})")
    bad = {n: d for n, d in deviations.items() if not d <= MAX_DEVIATION_DEG}
    assert not bad, f"engines that do not run the reference's system (> {MAX_DEVIATION_DEG} deg): {bad}"
    return base


def run_starts(s, values):
    """Component -> {variable: start value} of one run: the study's resolved start values with
    the run's values ("component.variable") on top."""
    starts = {c: dict(v) for c, v in s.starts.items()}
    for key, value in values.items():
        component, variable = key.split(".", 1)
        starts.setdefault(component, {})[variable] = value
    return starts


def container_c_loop(loop):
    """Seconds for one doStep over the whole run on the reused container: the part of a run
    that Python's per-step calls do not add."""
    f, c = loop.f, loop.slave.component
    f["fmi2Reset"](c)
    f["fmi2SetupExperiment"](c, 0, 0.0, 0.0, 1, 20.0)
    f["fmi2EnterInitializationMode"](c)
    f["fmi2ExitInitializationMode"](c)
    t0 = time.perf_counter()
    status = f["fmi2DoStep"](c, 0.0, 20.0, 1)
    elapsed = time.perf_counter() - t0
    assert status == 0, status
    return elapsed


def scaling(dist, samples, tmp, rounds):
    s = load(tmp, dist, "container", samples)
    results = {1: [], 2: []}
    for _ in range(rounds):
        for workers in (1, 2):
            results[workers].append(execute.run(s, workers=workers, progress=False).timing)
    print(f"\nStudy of {samples} samples, container engine, LocalCluster, {rounds} interleaved rounds "
          "(samples/s over the simulation phase, after the FMUs reached the workers):\n")
    print("| workers | samples/s per round | per run on a worker | ship + unzip the FMU | first run extra (instantiate) |")
    print("|---:|---|---:|---:|---:|")
    for w, ts in results.items():
        rates = ", ".join(f"{t['samples_per_s']:.2f}" for t in ts)
        per_run = statistics.median(t["per_run_s"] for t in ts)
        ship = statistics.median(t["ship_and_unzip_s"] for t in ts)
        extra = [t["instantiate_extra_s"] for t in ts if t["instantiate_extra_s"] is not None]
        extra_txt = f"{statistics.median(extra) * 1e3:.1f} ms" if extra else "-"
        print(f"| {w} | {rates} | {per_run * 1e3:.1f} ms | {ship:.2f} s | {extra_txt} |")
    ratios = [b["samples_per_s"] / a["samples_per_s"] for a, b in zip(results[1], results[2])]
    print(f"\n2 workers / 1 worker per round: {', '.join(f'{r:.2f}x' for r in ratios)}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dist", default="dist")
    parser.add_argument("--runs", type=int, default=5, help="runs per engine in part 1")
    parser.add_argument("--samples", type=int, default=48, help="samples of the study in part 2")
    parser.add_argument("--rounds", type=int, default=2, help="1-then-2-worker rounds in part 2")
    args = parser.parse_args()
    print(f"machine: {execute.cores()} cores, load average {os.getloadavg()[0]:.1f} at the start\n")
    with tempfile.TemporaryDirectory(prefix="sma-sweep-bench-") as tmp:
        per_run_table(args.dist, args.runs, tmp)
        scaling(args.dist, args.samples, tmp, args.rounds)
    print(f"\nload average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
