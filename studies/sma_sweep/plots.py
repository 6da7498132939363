"""The study's pictures, drawn from the output folder alone (so `sma-sweep plot DIR` can redraw
them): success rate against each varied parameter, the angle's 5/50/95 % envelope, and a
success map over two parameters. One curve, panel or map per grid point (e.g. per strategy
and reference), since those are the comparisons a study is made for.
"""

import os

import numpy as np

from . import output

BINS = 10
MAP_BINS = 8
FILES = ("success_by_parameter.png", "envelope.png", "success_map.png")


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def point_label(point):
    return ", ".join(f"{k} = {v:g}" if isinstance(v, float) else f"{k} = {v}" for k, v in point.items()) or "all runs"


def _bins(n, most):
    """Bins per axis for n points: about 10 points per bin, between 2 and `most`."""
    return int(np.clip(round(n / 10), 2, most))


def _binned(x, ok, bins):
    """Bin centres and success rates of the non-empty bins."""
    edges = np.linspace(np.min(x), np.max(x), bins + 1)
    index = np.clip(np.digitize(x, edges) - 1, 0, bins - 1)
    centers = 0.5 * (edges[:-1] + edges[1:])
    full = [b for b in range(bins) if np.any(index == b)]
    return centers[full], np.array([ok[index == b].mean() for b in full])


def success_by_parameter(df, summary, path):
    plt = _plt()
    varied = [v for v in summary["plots"]["varied"] if v["name"] not in summary["plots"]["grid"]]
    varied = varied or summary["plots"]["varied"]
    n = max(1, len(varied))
    cols = min(3, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.2 * rows), squeeze=False)
    for ax, v in zip(axes.flat, varied):
        for g in summary["per_grid_point"]:
            part = df[df["grid"] == g["grid"]]
            x = part[v["name"]].to_numpy()
            ok = part["success"].to_numpy(dtype=float)
            if v["kind"] in ("list", "grid") or len(np.unique(x)) <= BINS:
                values = np.unique(x)
                rate = [ok[x == u].mean() for u in values]
                ax.plot(values.astype(float), rate, "o-", label=point_label(g["point"]))
            else:
                centers, rate = _binned(x.astype(float), ok, _bins(len(x), BINS))
                ax.plot(centers, rate, "o-", label=point_label(g["point"]))
        ax.set_xlabel(v["name"])
        ax.set_ylabel("success rate")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(varied):]:
        ax.set_visible(False)
    axes.flat[0].legend(fontsize=7)
    fig.suptitle(f"{summary['study']}: success rate against each varied parameter "
                 f"({summary['runs']} runs)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def envelope(df, summary, traj, path):
    plt = _plt()
    points = summary["per_grid_point"]
    cols = min(2, len(points))
    rows = (len(points) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(6 * cols, 3.6 * rows), squeeze=False, sharey=True)
    time, phi, ids = traj["time"], traj["phi"], traj["sample"]
    grid_of = dict(zip(df["sample"], df["grid"]))
    for ax, g, target in zip(axes.flat, points, summary["plots"]["targets"]):
        mask = np.array([grid_of[i] == g["grid"] for i in ids])
        runs = phi[mask]
        runs = runs[~np.isnan(runs).any(axis=1)]
        if len(runs):
            p5, p50, p95 = np.percentile(runs, [5, 50, 95], axis=0)
            ax.fill_between(time, p5, p95, alpha=0.3, label="5-95 %")
            ax.plot(time, p50, label="median")
        if target is not None:
            ax.axhline(target, color="k", linestyle=":", linewidth=0.8, label="reference")
        ax.set_title(f"{point_label(g['point'])} ({len(runs)} runs)", fontsize=9)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("angle φ (deg)")
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[len(points):]:
        ax.set_visible(False)
    axes.flat[0].invert_yaxis()
    axes.flat[0].legend(fontsize=7)
    fig.suptitle(f"{summary['study']}: angle envelope")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _map_pair(summary):
    if summary["plots"]["map"]:
        return summary["plots"]["map"]
    names = [v["name"] for v in summary["plots"]["varied"] if v["kind"] not in ("list", "grid")]
    if len(names) < 2:
        names = [v["name"] for v in summary["plots"]["varied"] if v["name"] not in summary["plots"]["grid"]]
    return names[:2] if len(names) >= 2 else None


def success_map(df, summary, path):
    plt = _plt()
    pair = _map_pair(summary)
    if pair is None:
        return False
    xname, yname = pair
    points = summary["per_grid_point"]
    cols = min(2, len(points))
    rows = (len(points) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.2 * rows), squeeze=False,
                             layout="constrained")
    x_all, y_all = df[xname].to_numpy(float), df[yname].to_numpy(float)
    bins = int(np.clip(round(np.sqrt(len(df) / len(points) / 4)), 2, MAP_BINS))
    xe = np.linspace(x_all.min(), x_all.max(), bins + 1)
    ye = np.linspace(y_all.min(), y_all.max(), bins + 1)
    image = None
    for ax, g in zip(axes.flat, points):
        part = df[df["grid"] == g["grid"]]
        x, y = part[xname].to_numpy(float), part[yname].to_numpy(float)
        ok = part["success"].to_numpy(float)
        total, _, _ = np.histogram2d(x, y, bins=[xe, ye])
        good, _, _ = np.histogram2d(x, y, bins=[xe, ye], weights=ok)
        with np.errstate(invalid="ignore", divide="ignore"):
            rate = np.where(total > 0, good / total, np.nan)
        image = ax.pcolormesh(xe, ye, rate.T, vmin=0, vmax=1, cmap="RdYlGn", shading="flat", alpha=0.8)
        # the runs themselves on top: dots succeeded, crosses did not
        good_runs = ok > 0.5
        ax.scatter(x[good_runs], y[good_runs], s=6, c="k", marker="o", linewidths=0, label="success")
        ax.scatter(x[~good_runs], y[~good_runs], s=10, c="k", marker="x", linewidths=0.6, label="failure")
        ax.set_xlabel(xname)
        ax.set_ylabel(yname)
        ax.set_title(point_label(g["point"]), fontsize=9)
    for ax in list(axes.flat)[len(points):]:
        ax.set_visible(False)
    fig.colorbar(image, ax=axes.ravel().tolist(), label="success rate")
    fig.suptitle(f"{summary['study']}: success map")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def draw(out_dir):
    """Draws every plot from the files in out_dir; returns the paths written."""
    df, summary, traj = output.read(out_dir)
    paths = [os.path.join(out_dir, f) for f in FILES]
    success_by_parameter(df, summary, paths[0])
    envelope(df, summary, traj, paths[1])
    written = paths[:2]
    if success_map(df, summary, paths[2]):
        written.append(paths[2])
    return written
