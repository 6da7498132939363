#!/usr/bin/env python3
"""cvxpy (Clarabel backend) solves of the same LMI problems as `cargo bench -p sma-tune`.

Reads the problem data and the Rust results from <target>/tmp/sma-tune-bench.json (written by
the Rust bench), builds the same factor-form LQR LMIs (paper eqs. 15-17, lmi-tuning note §3.1)
in original units, solves with Clarabel at the same tolerance (1e-10), verifies like the Rust
side (eigenvalues + one Lyapunov solve per vertex), and prints times side by side with the
maximum relative gain difference.

Timing per run = problem construction + cvxpy canonicalisation + solve + verification, the
same scope as the Rust figure (set-up + solve + verification). Median over the same number of
runs. Usage: .venv/bin/python tests/bench/lmi_cvxpy.py [--readme] [path/to/sma-tune-bench.json]

It ends with the README's table in markdown; --readme writes it into README.md.
"""
import argparse
import glob
import json
import os
import sys
import time

import cvxpy as cp
import numpy as np
import scipy.linalg as sl

TOL = 1e-10
README_TABLE = "lmi-bench"
OBJECTIVES = {"min_gamma": "min γ", "min_trace": "min trace"}


def find_json(path=None):
    if path:
        return path
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    cands = []
    if os.environ.get("CARGO_TARGET_DIR"):
        cands.append(os.path.join(os.environ["CARGO_TARGET_DIR"], "tmp", "sma-tune-bench.json"))
    cands += glob.glob(os.path.join(root, "target*", "tmp", "sma-tune-bench.json"))
    cands = [c for c in cands if os.path.exists(c)]
    if not cands:
        sys.exit("no sma-tune-bench.json found; run `cargo bench -p sma-tune` first")
    return max(cands, key=os.path.getmtime)


def psd_factor(m):
    try:
        return np.linalg.cholesky(m)
    except np.linalg.LinAlgError:
        w, v = np.linalg.eigh(m)
        return v @ np.diag(np.sqrt(np.clip(w, 0, None)))


def solve_case(case, form="per_vertex"):
    """Build, solve and verify one case; returns (K, bound, solve_time_s, status).

    form "per_vertex": one (2n+m) factor-form cone per vertex (lmi-tuning note §3.1);
    form "shared": the quadratic part bounded once by a slack Z, an n×n cone per vertex
    (what the Rust side uses for more than one vertex; same feasible set of P̃, Y).
    """
    verts = [(np.array(v["A"]), np.array(v["B"])) for v in case["vertices"]]
    Q, R = np.array(case["Q"]), np.array(case["R"])
    n, m = verts[0][1].shape
    Qh, Rh = psd_factor(Q), psd_factor(R)
    P = cp.Variable((n, n), symmetric=True)
    Y = cp.Variable((m, n))
    cons = [P >> 1e-9 * np.eye(n)]
    if form == "shared":
        Z = cp.Variable((n, n), symmetric=True)
        M = cp.bmat([
            [Z, P @ Qh, Y.T @ Rh],
            [Qh.T @ P, np.eye(n), np.zeros((n, m))],
            [Rh.T @ Y, np.zeros((m, n)), np.eye(m)],
        ])
        cons.append(0.5 * (M + M.T) >> 0)
    for A, B in verts:
        top = A @ P + P @ A.T + B @ Y + Y.T @ B.T
        if form == "shared":
            lin = top + Z
            cons.append(0.5 * (lin + lin.T) << 0)
            continue
        M = cp.bmat([
            [top, P @ Qh, Y.T @ Rh],
            [Qh.T @ P, -np.eye(n), np.zeros((n, m))],
            [Rh.T @ Y, np.zeros((m, n)), -np.eye(m)],
        ])
        cons.append(0.5 * (M + M.T) << 0)
    if case["objective"] == "min_gamma":
        x0 = np.array(case["x0"]).reshape(n, 1)
        g = cp.Variable((1, 1))
        blk = cp.bmat([[g, x0.T], [x0, P]])
        cons.append(0.5 * (blk + blk.T) >> 0)
        obj = cp.Minimize(g[0, 0])
    else:
        W = np.array(case["W"])
        X = cp.Variable((n, n), symmetric=True)
        blk = cp.bmat([[X, np.eye(n)], [np.eye(n), P]])
        cons.append(0.5 * (blk + blk.T) >> 0)
        obj = cp.Minimize(cp.trace(W @ X))
    prob = cp.Problem(obj, cons)
    prob.solve(solver=cp.CLARABEL, tol_gap_abs=TOL, tol_gap_rel=TOL, tol_feas=TOL)
    if prob.status != cp.OPTIMAL:
        return None, None, prob.solver_stats.solve_time, prob.status
    K = -Y.value @ np.linalg.inv(P.value)
    bound = prob.value
    # Verification, as on the Rust side.
    for A, B in verts:
        Acl = A - B @ K
        if np.max(np.linalg.eigvals(Acl).real) >= 0:
            return K, bound, prob.solver_stats.solve_time, "unstable vertex"
        Pk = sl.solve_continuous_lyapunov(Acl.T, -(Q + K.T @ R @ K))
        cost = (x0.T @ Pk @ x0)[0, 0] if case["objective"] == "min_gamma" else np.trace(W @ Pk)
        if cost > bound * (1 + 1e-6):
            return K, bound, prob.solver_stats.solve_time, "cost above bound"
    return K, bound, prob.solver_stats.solve_time, prob.status


def time_case(case, form, runs):
    times, solver_times = [], []
    out = None
    for i in range(runs + 1):
        t0 = time.perf_counter()
        out = solve_case(case, form)
        dt = time.perf_counter() - t0
        if i > 0:  # the first run warms cvxpy's caches
            times.append(dt)
            solver_times.append(out[2])
    return out, float(np.median(times)) * 1e3, float(np.median(solver_times)) * 1e3


def markdown_row(case, rust_ms, medians, dks):
    """One README row: case, Rust time, both cvxpy times with their ratio, max gain difference."""
    n = len(case["vertices"])
    what = f"{OBJECTIVES.get(case['objective'], case['objective'])}, {n} vert{'ex' if n == 1 else 'ices'}"
    cells = [f"{m:.3g} ms ({m / rust_ms:.1f}×)" if m is not None else "failed" for m in medians]
    dk = f"{max(dks):.0e}".replace("e-0", "e-") if dks else "—"
    return f"| {what} | {rust_ms:.3g} ms | {cells[0]} | {cells[1]} | {dk} |"


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("json", nargs="?", help="the Rust bench's sma-tune-bench.json")
    parser.add_argument("--readme", action="store_true",
                        help="also write the markdown table into README.md (between its markers)")
    args = parser.parse_args()
    path = find_json(args.json)
    data = json.load(open(path))
    runs = data["runs"]
    print(f"data: {path}")
    print(f"cvxpy {cp.__version__}, Clarabel backend, tol {TOL:g}, median of {runs} runs; "
          f"Rust side: OPENBLAS_NUM_THREADS={data['openblas_threads']}")
    print("times in ms, each including problem set-up, solve and verification; (solver) = Clarabel's own time")
    hdr = (f"{'case':<13} {'vert':>4} {'Rust':>7} {'form':>6} | {'cvxpy':>7} {'(solver)':>8} {'x':>5} {'dK':>8} |"
           f" {'cvxpy':>7} {'(solver)':>8} {'x':>5} {'dK':>8} | {'bound Rust':>14} {'bound cvxpy':>14}")
    print(f"{'':<33} | {'cvxpy, per-vertex form':^32} | {'cvxpy, shared-quadratic form':^32} |")
    print(hdr)
    worst = 0.0
    rows = []
    for case in data["cases"]:
        rust = case["rust"]
        Kr = np.array(rust["K"])
        cols = []
        medians, dks = [], []
        bound_c = float("nan")
        for form in ("per_vertex", "shared"):
            (K, bound, _, status), med, med_solver = time_case(case, form, runs)
            if K is None or status != cp.OPTIMAL:
                cols.append(f"{med:>7.2f} {med_solver:>8.2f} {'':>5} {status:>8}")
                medians.append(None)
                continue
            dk = float(np.max(np.abs(K - Kr) / np.abs(Kr)))
            worst = max(worst, dk)
            bound_c = bound
            medians.append(med)
            dks.append(dk)
            cols.append(f"{med:>7.2f} {med_solver:>8.2f} {med / rust['median_ms']:>4.1f}x {dk:>8.1e}")
        rows.append(markdown_row(case, rust["median_ms"], medians, dks))
        form_r = {"PerVertex": "pv", "SharedQuadratic": "shared"}.get(rust.get("formulation", ""), "?")
        print(f"{case['name']:<13} {len(case['vertices']):>4} {rust['median_ms']:>7.3f} {form_r:>6} | "
              f"{cols[0]} | {cols[1]} | {rust['bound']:>14.7e} {bound_c:>14.7e}")
    print(f"max relative gain difference Rust vs cvxpy over all cases: {worst:.2e}")
    markdown = "\n".join(["| case | Rust | cvxpy (per-vertex form) | cvxpy (same shared form) | max ΔK |",
                           "|---|---|---|---|---|"] + rows)
    print()
    print(markdown)
    if args.readme:
        sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        import readme_table  # tests/readme_table.py
        readme_table.write(README_TABLE, markdown)


if __name__ == "__main__":
    main()
