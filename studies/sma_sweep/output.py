"""The files a study writes into its output folder.

- results.parquet: one row per sample, by sample id: sample, draw, grid, every varied
  parameter, the metrics, success, error. It holds only what the samples determine, so the
  same study and seed give the same file whatever the cluster.
- trajectories.npz: time and the angle of every sample every record_interval (NaN rows for
  failed runs), for the envelope plot.
- summary.json: counts, success rates (overall and per grid point), metric percentiles, the
  timing of this run, and what the plots need.
- study.toml: a copy of the study file.
"""

import json
import math
import os

import numpy as np
import pandas as pd

from . import metrics
from .design import grid_points

RESULTS = "results.parquet"
TRAJECTORIES = "trajectories.npz"
SUMMARY = "summary.json"
STUDY_COPY = "study.toml"


def frame(study, outcome):
    names = [p.name for p in study.varied]
    records = []
    for s in outcome.samples:
        row = outcome.rows[s.id]
        record = {"sample": s.id, "draw": s.draw, "grid": s.grid}
        record.update({n: s.values[n] for n in names})
        record.update({m: row[m] for m in metrics.NAMES})
        record["success"] = row["success"]
        record["error"] = row["error"]
        records.append(record)
    df = pd.DataFrame.from_records(records)
    for p in study.varied:
        df[p.name] = df[p.name].astype({"Real": "float64", "Integer": "int64", "Boolean": "bool"}.get(p.type, "object"))
    df["error"] = df["error"].astype("string")
    return df


def _percentiles(series):
    values = series.dropna().to_numpy()
    if values.size == 0:
        return None
    p5, p50, p95 = np.percentile(values, [5, 50, 95])
    return {"p5": float(p5), "p50": float(p50), "p95": float(p95)}


def summary(study, df, timing):
    points = grid_points(study)
    per_grid = []
    for g, point in enumerate(points):
        part = df[df["grid"] == g]
        ok = part[part["error"].isna()]
        per_grid.append({
            "grid": g, "point": point, "runs": len(part),
            "success_rate": float(part["success"].mean()) if len(part) else None,
            "failed_runs": int(part["error"].notna().sum()),
            "metrics": {m: _percentiles(ok[m]) for m in metrics.NAMES},
            "unsettled": int(ok["settling_time"].isna().sum()),
        })
    return {
        "study": study.name,
        "system": study.system.name,
        "engine": study.engine,
        "seed": study.seed,
        "draws": study.samples,
        "grid_points": len(points),
        "runs": len(df),
        "successes": int(df["success"].sum()),
        "success_rate": float(df["success"].mean()),
        "failed_runs": int(df["error"].notna().sum()),
        "stop_time": study.stop_time,
        "step": study.step,
        "settling_band": study.settling_band,
        "max_settling_time": study.max_settling_time,
        "max_overshoot": study.max_overshoot,
        "per_grid_point": per_grid,
        "timing": timing,
        "plots": {
            "varied": [{"name": p.name, "kind": p.dist.kind, "type": p.type} for p in study.varied],
            "grid": [p.name for p in study.varied if p.dist.is_grid],
            "map": list(study.plot_map) if study.plot_map else None,
            "record_interval": study.record_interval,
            "targets": [_target(study, point) for point in points],
            "schedule": study.schedule,
        },
    }


def _target(study, point):
    from .systems import REFERENCE

    if study.schedule:
        return study.schedule[-1][1]
    name = f"{REFERENCE[0]}.{REFERENCE[1]}"
    if name in point:
        return point[name]
    value = study.starts.get(REFERENCE[0], {}).get(REFERENCE[1])
    return value


def write(study, outcome, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    df = frame(study, outcome)
    df.to_parquet(os.path.join(out_dir, RESULTS), engine="pyarrow", index=False)
    ids = [s.id for s in outcome.samples]
    phi = np.array([outcome.trajectories[i] for i in ids])
    time = np.arange(phi.shape[1]) * study.record_interval
    np.savez_compressed(os.path.join(out_dir, TRAJECTORIES), time=time, phi=phi, sample=np.array(ids))
    data = summary(study, df, outcome.timing)
    with open(os.path.join(out_dir, SUMMARY), "w") as f:
        json.dump(data, f, indent=2, default=_json_default)
        f.write("\n")
    with open(os.path.join(out_dir, STUDY_COPY), "w") as f:
        f.write(study.text)
    return df, data


def _json_default(x):
    if isinstance(x, float) and math.isnan(x):
        return None
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    raise TypeError(f"cannot write {type(x)} to JSON")


def read(out_dir):
    df = pd.read_parquet(os.path.join(out_dir, RESULTS))
    with open(os.path.join(out_dir, SUMMARY)) as f:
        data = json.load(f)
    traj = np.load(os.path.join(out_dir, TRAJECTORIES))
    return df, data, traj
