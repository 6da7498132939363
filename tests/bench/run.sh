#!/usr/bin/env bash
# One run of the LMI benchmark: Rust (cargo bench) then cvxpy on the same problem data; ends
# with the README table in markdown. `bash tests/bench/run.sh --readme` also writes it there.
set -euo pipefail
cd "$(dirname "$0")/../.."
export OPENBLAS_NUM_THREADS=1
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"
cargo bench -p sma-tune --bench solve_times
.venv/bin/python tests/bench/lmi_cvxpy.py "$@" "$CARGO_TARGET_DIR/tmp/sma-tune-bench.json"
