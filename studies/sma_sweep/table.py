"""A finished study's summary as a markdown table, one row per grid point, ready to paste
into a document (`sma-sweep table DIR`), so the figures there are printed, not retyped."""

from .plots import point_label

HEADER = ("| grid point | runs | success | settling p5 / p50 / p95 (s) | overshoot p50 / p95 (deg) "
          "| final error p50 (deg) | failed runs |")
RULE = "|---|---:|---:|---|---|---:|---:|"


def _fmt(x, digits):
    return "-" if x is None else f"{x:.{digits}g}"


def _spread(metric, keys, digits):
    if metric is None:
        return " / ".join("-" for _ in keys)
    return " / ".join(_fmt(metric[k], digits) for k in keys)


def row(group):
    """One table row of a `per_grid_point` entry of summary.json."""
    m = group["metrics"]
    success = "-" if group["success_rate"] is None else f"{group['success_rate']:.1%}"
    final = m["final_error"]["p50"] if m["final_error"] else None
    return (f"| {point_label(group['point'])} | {group['runs']} | {success} "
            f"| {_spread(m['settling_time'], ('p5', 'p50', 'p95'), 3)} "
            f"| {_spread(m['overshoot'], ('p50', 'p95'), 2)} "
            f"| {_fmt(final, 2)} | {group['failed_runs']} |")


def markdown(summary):
    """The whole table, with a line saying what ran and how fast."""
    t = summary["timing"]
    head = (f"{summary['runs']} runs ({summary['draws']} draws x {summary['grid_points']} grid "
            f"points), engine {summary['engine']}, {t['workers']} workers: "
            f"{t['samples_per_s']:.2f} samples/s, {t['per_run_s'] * 1e3:.1f} ms per run")
    return "\n".join([head, "", HEADER, RULE] + [row(g) for g in summary["per_grid_point"]])
