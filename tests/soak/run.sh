#!/usr/bin/env bash
# Soak of SmaFinger: STEPS fmi2SetReal + fmi2DoStep + fmi2GetReal calls (default 10^7) on
# one instance, with RSS sampled along the way; prints a markdown table ready to paste into
# the README. A script, not a test: CI does not run it.
#
#     bash tests/soak/run.sh [STEPS]
set -euo pipefail
cd "$(dirname "$0")/../.."
steps=${1:-10000000}
dist=${SMA_FMU_DIST:-dist}
if [[ ! -f $dist/SmaFinger.fmu ]]; then
  cargo run --release -p packaging -- --no-demo
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cc -std=c11 -O2 -Wall -Wextra -Werror -o "$work/soak" tests/soak/soak.c tests/memcheck/fmu.c \
  tests/memcheck/common.c -ldl -lm
python3 -m zipfile -e "$dist/SmaFinger.fmu" "$work/SmaFinger"
"$work/soak" "$work/SmaFinger" "$steps"
