"""sma-sweep: Monte Carlo and parameter sweeps of the sma-fmu loops on dask.distributed.

    sma-sweep run STUDY.toml [--samples N] [--workers N | --scheduler tcp://HOST:PORT] [--out DIR]
    sma-sweep plot DIR
    sma-sweep table DIR
"""

import argparse
import os
import sys

from . import execute, output, plots, study as study_mod, table


def failed(g):
    return f", {g['failed_runs']} failed" if g["failed_runs"] else ""


def _run(args):
    try:
        study = study_mod.load(args.study, dist=args.dist, samples=args.samples, engine=args.engine)
    except study_mod.StudyError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    out = args.out or os.path.join("out", "sweep", study.name)
    outcome = execute.run(study, workers=args.workers, scheduler=args.scheduler,
                          progress=not args.quiet, batch_size=args.batch_size)
    df, data = output.write(study, outcome, out)
    written = plots.draw(out)
    t = data["timing"]
    print(f"{data['runs']} runs ({data['draws']} draws x {data['grid_points']} grid points) on "
          f"{t['workers']} workers, engine {study.engine}: {t['samples_per_s']:.2f} samples/s, "
          f"{t['per_run_s'] * 1e3:.1f} ms per run")
    for g in data["per_grid_point"]:
        print(f"  {plots.point_label(g['point'])}: success {g['success_rate']:.1%} of {g['runs']}"
              f"{failed(g)}")
    print(f"wrote {os.path.join(out, output.RESULTS)}, {output.SUMMARY}, " + ", ".join(os.path.basename(p) for p in written))
    return 0


def _plot(args):
    for path in plots.draw(args.dir):
        print(f"wrote {path}")
    return 0


def _table(args):
    _, data, _ = output.read(args.dir)
    print(table.markdown(data))
    return 0


def parser():
    p = argparse.ArgumentParser(prog="sma-sweep", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a study")
    run.add_argument("study", help="study file (TOML)")
    run.add_argument("--samples", type=int, help="number of random draws (overrides the study's)")
    where = run.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, help="local worker processes (default: one per core)")
    where.add_argument("--scheduler", help="address of a running dask scheduler, tcp://HOST:PORT")
    run.add_argument("--out", help="output folder (default: out/sweep/<study name>)")
    run.add_argument("--dist", help="folder with the FMUs (overrides the study's dist)")
    run.add_argument("--engine", choices=study_mod.ENGINES,
                     help="inner loop (overrides the study's; default container)")
    run.add_argument("--batch-size", type=int, help="samples per task (default: about 4 tasks per worker)")
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.set_defaults(func=_run)
    plot = sub.add_parser("plot", help="redraw the plots of a finished study")
    plot.add_argument("dir", help="the study's output folder")
    plot.set_defaults(func=_plot)
    tab = sub.add_parser("table", help="print a finished study's summary as a markdown table")
    tab.add_argument("dir", help="the study's output folder")
    tab.set_defaults(func=_table)
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
