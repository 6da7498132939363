"""Runs the three-FMU loop (cosim/system.py) on every master and prints the final angle.

    python tests/cosim/three_fmu_loop.py [--dist dist] [--phi-ref 10] [--readme] [MASTER ...]

MASTER is any of fmpy, libcosim, ecos, ssp, container (default: all). The scripted masters
get system.components() / CONNECTIONS / RECORD directly; "ssp" writes the .ssp (cosim/ssp.py)
and runs it with fmpy's simulate_ssp; "container" builds the fmu-manipulation-toolbox
container (cosim/container.py) and runs it with fmpy's simulate_fmu. Generated files go to
--out (default out/three_fmu_loop, which git ignores).

Every run returns a structured array with `time` and one "<component>.<variable>" column per
recorded pair. The scripted masters and the container have rows t = 0, h, ..., T;
simulate_ssp has rows t = h, ..., T (it does not record the initial state).

It prints the README's runner table as markdown too; --readme writes it into README.md.
"""

import argparse
import os
import sys

import numpy as np

if __package__ in (None, ""):
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    from cosim import bounds, container, ecos_master, fmpy_master, libcosim_master, ssp, system
else:
    from . import bounds, container, ecos_master, fmpy_master, libcosim_master, ssp, system
import readme_table  # noqa: E402  (tests/readme_table.py; tests/ is on the path either way)

MASTERS = ("fmpy", "libcosim", "ecos", "ssp", "container")
DEFAULT_OUT = os.path.join("out", "three_fmu_loop")


def _scripted(simulate_fn):
    def run(dist, out_dir, phi_ref, stop_time, step_size):
        return simulate_fn(system.components(dist, phi_ref), list(system.CONNECTIONS),
                           stop_time, step_size, list(system.RECORD))
    return run


def _ssp(dist, out_dir, phi_ref, stop_time, step_size):
    path = ssp.write_ssp(os.path.join(out_dir, "sma_loop.ssp"), dist, phi_ref, stop_time)
    return ssp.simulate(path, stop_time, step_size)


def _container(dist, out_dir, phi_ref, stop_time, step_size):
    path = container.build(dist, os.path.join(out_dir, "container"), phi_ref, step_size)
    return container.simulate(path, stop_time, step_size)


RUNNERS = {
    "fmpy": _scripted(fmpy_master.simulate),
    "libcosim": _scripted(libcosim_master.simulate_in_subprocess),
    "ecos": _scripted(ecos_master.simulate_in_subprocess),
    "ssp": _ssp,
    "container": _container,
}


def run(master, dist, out_dir=DEFAULT_OUT, phi_ref=system.PHI_REF_DEG,
        stop_time=system.STOP_TIME, step_size=system.STEP_SIZE):
    """One run of the loop on `master`; see the module docstring for the result."""
    return RUNNERS[master](str(dist), str(out_dir), phi_ref, stop_time, step_size)


def on_grid(result, reference, name):
    """`result[name]` and `reference[name]` at the times both have (the grid is k*h)."""
    k = np.searchsorted(reference["time"], result["time"] - 1e-9 * (reference["time"][1]))
    if not np.allclose(reference["time"][k], result["time"], rtol=0, atol=1e-9):
        raise ValueError("the runs are not on the same time grid")
    return result[name], reference[name][k]


def max_difference(result, reference, name="finger.phi"):
    a, b = on_grid(result, reference, name)
    return float(np.max(np.abs(a - b)))


def bound(master, reference, dist, step_size):
    """The derived bound on max |phi - phi_fmpy| for `master` (cosim/bounds.py), deg."""
    n_steps = len(reference) - 1
    if master == "libcosim":
        return bounds.libcosim_bound(reference, n_steps, step_size)
    if master == "ssp":
        return bounds.ssp_bound(reference, dist, n_steps, step_size)
    return 0.0


def table(results, phi_ref, dist, step_size):
    reference = results.get("fmpy")
    lines = [f"phi_ref = {phi_ref:g} deg, h = {step_size:g} s",
             "master      final angle (deg)   max |phi - phi_fmpy| (deg)   derived bound (deg)"]
    for master, result in results.items():
        diff = limit = ""
        if reference is not None:
            diff = f"{max_difference(result, reference):.3g}"
            limit = f"{bound(master, reference, dist, step_size):.3g}"
        lines.append(f"{master:10s}  {result['finger.phi'][-1]:17.4f}   {diff:>26s}   {limit:>19s}")
    return "\n".join(lines)


# The "what runs" column of the README table.
DESCRIPTIONS = {
    "fmpy": "`tests/cosim/fmpy_master.py`",
    "libcosim": "`libcosim_master.py`, in a subprocess",
    "ecos": "`ecos_master.py`, in a subprocess",
    "ssp": "the `.ssp`, run by `fmpy.ssp.simulate_ssp`",
    "container": "the fmu-manipulation-toolbox container, run by `fmpy.simulate_fmu`",
}
README_TABLE = "three-fmu-loop"


def _deg(x):
    """An angle difference as the README writes it: 0, 0.23°, 1.5e-13°."""
    if x == 0:
        return "0"
    mantissa, _, exponent = f"{x:.2g}".partition("e")
    return f"{mantissa}e{int(exponent)}°" if exponent else f"{mantissa}°"


def markdown_table(results, dist, step_size):
    """The README's runner table: final angle, max difference from fmpy and its bound."""
    reference = results.get("fmpy")
    lines = ["| runner | what runs | φ(20 s) | max \\|Δφ\\| | bound |", "|---|---|---|---|---|"]
    for master, result in results.items():
        diff = limit = "—"
        if reference is not None and master != "fmpy":
            diff = _deg(max_difference(result, reference))
            limit = _deg(bound(master, reference, dist, step_size))
        lines.append(f"| `{master}` | {DESCRIPTIONS[master]} | {result['finger.phi'][-1]:.4f}° "
                     f"| {diff} | {limit} |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("masters", nargs="*", metavar="MASTER",
                        help=f"any of {', '.join(MASTERS)} (default: all)")
    system.add_run_arguments(parser, DEFAULT_OUT, "folder for the .ssp and the container")
    parser.add_argument("--readme", action="store_true",
                        help="also write the markdown table into README.md (between its markers)")
    args = parser.parse_args()
    unknown = sorted(set(args.masters) - set(MASTERS))
    if unknown:
        parser.error(f"unknown master {', '.join(unknown)}; choose from {', '.join(MASTERS)}")
    masters = args.masters or list(MASTERS)
    results = {m: run(m, args.dist, args.out, args.phi_ref, args.stop_time, args.step)
               for m in masters}
    print(table(results, args.phi_ref, args.dist, args.step))
    markdown = markdown_table(results, args.dist, args.step)
    print()
    print(markdown)
    if args.readme:
        defaults = (args.phi_ref, args.stop_time, args.step) == (
            system.PHI_REF_DEG, system.STOP_TIME, system.STEP_SIZE)
        if masters != list(MASTERS) or not defaults:
            parser.error("--readme needs all five runners and the default experiment")
        readme_table.write(README_TABLE, markdown)


if __name__ == "__main__":
    main()
