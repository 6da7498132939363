#!/usr/bin/env bash
# Builds the fuzz targets (cargo-fuzz, AddressSanitizer) and runs each for SECONDS
# (default 10) from the committed seeds in fuzz/corpus/<target>/; the inputs it finds go to a
# scratch copy, so the repository is left as it was. Any crash, hang (-timeout), leak or
# over-limit memory fails the run; the input that did it is kept in fuzz/artifacts/<target>/.
# Prints executions and corpus size per target as a markdown table.
#
#     bash fuzz/run.sh [SECONDS] [TARGET ...]
#
# cargo-fuzz passes nightly-only -Z flags to rustc; on the stable toolchain RUSTC_BOOTSTRAP=1
# lets it, for these commands only.
set -euo pipefail
cd "$(dirname "$0")"
seconds=${1:-10}
shift || true
CARGO_FUZZ_VERSION=0.13.2

if ! cargo fuzz --version 2>/dev/null | grep -qF "$CARGO_FUZZ_VERSION"; then
  cargo install cargo-fuzz --locked --version "$CARGO_FUZZ_VERSION"
fi
command -v c++ >/dev/null || { echo "error: libfuzzer-sys needs a C++ compiler (g++)" >&2; exit 1; }

targets=("$@")
if ((${#targets[@]} == 0)); then
  mapfile -t targets < <(cargo fuzz list)
fi

start=$SECONDS
RUSTC_BOOTSTRAP=1 cargo fuzz build --debug-assertions
echo "== fuzz targets built in $((SECONDS - start)) s"

triple=$(rustc -vV | sed -n 's/^host: //p')
bin_dir=target/$triple/release
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rows=()
status=0
for t in "${targets[@]}"; do
  mkdir -p "$work/$t" "artifacts/$t"
  seeds=$(find "corpus/$t" -type f | wc -l)
  log="$work/$t.log"
  rc=0
  # -timeout: one input may take at most 10 s (a hang is a failure);
  # -rss_limit_mb / -malloc_limit_mb: memory is bounded per input.
  "$bin_dir/$t" "$work/$t" "corpus/$t" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 \
    -artifact_prefix="artifacts/$t/" >"$log" 2>&1 || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2 || true)
  found=$(find "$work/$t" -type f | wc -l)
  echo "$t: ${runs:-?} executions in ${seconds} s, coverage ${cov:-?} edges, corpus $seeds seeds + $found new inputs, exit $rc"
  if ((rc != 0)); then
    echo "error: fuzz target $t failed; its log:" >&2
    tail -60 "$log" >&2
    status=1
  fi
  rows+=("| $t | $seconds s | ${runs:-?} | ${cov:-?} | $seeds | $found |")
done

echo
echo "| target | time | executions | coverage (edges) | seeds | new inputs |"
echo "|---|---|---|---|---|---|"
printf '%s\n' "${rows[@]}"
exit $status
