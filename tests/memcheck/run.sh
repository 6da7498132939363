#!/usr/bin/env bash
# Valgrind memcheck of every FMU in dist/ (or $SMA_FMU_DIST): CYCLES life cycles each
# (cycles.c), asserting 0 errors and 0 bytes definitely lost; prints one summary line per FMU
# and a markdown table ready to paste.
#
#     bash tests/memcheck/run.sh [CYCLES]        (default 1000)
set -euo pipefail
cd "$(dirname "$0")/../.."
cycles=${1:-1000}
dist=${SMA_FMU_DIST:-dist}
command -v valgrind >/dev/null || { echo "error: valgrind is not installed" >&2; exit 1; }
if ! ls "$dist"/*.fmu >/dev/null 2>&1; then
  cargo run --release -p packaging -- --no-demo
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cc -std=c11 -O1 -g -Wall -Wextra -Werror -o "$work/cycles" \
  tests/memcheck/cycles.c tests/memcheck/fmu.c -ldl -lm

rows=()
status=0
for fmu in "$dist"/*.fmu; do
  name=$(basename "$fmu" .fmu)
  dir="$work/$name"
  python3 -m zipfile -e "$fmu" "$dir"
  log="$work/$name.valgrind"
  start=$SECONDS
  rc=0
  valgrind --tool=memcheck --leak-check=full --errors-for-leak-kinds=definite \
    --error-exitcode=99 --log-file="$log" "$work/cycles" "$dir" "$cycles" >"$work/$name.out" || rc=$?
  secs=$((SECONDS - start))
  errors=$(sed -n 's/.*ERROR SUMMARY: \([0-9,]*\) errors.*/\1/p' "$log" | tail -1 | tr -d ,)
  lost=$(sed -n 's/.*definitely lost: \([0-9,]*\) bytes.*/\1/p' "$log" | tail -1 | tr -d ,)
  # with no leak at all valgrind prints "All heap blocks were freed" and no LEAK SUMMARY
  if [[ -z $lost ]] && grep -q "All heap blocks were freed" "$log"; then lost=0; fi
  in_use=$(sed -n 's/.*in use at exit: \([0-9,]*\) bytes in \([0-9,]*\) blocks.*/\1 bytes in \2 blocks/p' "$log" | tail -1)
  echo "$name: $(cat "$work/$name.out"); valgrind: ${errors:-?} errors, ${lost:-?} bytes definitely lost, in use at exit ${in_use:-?}, exit $rc, ${secs} s"
  if [[ $rc -ne 0 || $errors != 0 || $lost != 0 ]]; then
    echo "error: memcheck of $name failed; valgrind log:" >&2
    cat "$log" >&2
    status=1
  fi
  rows+=("| $name | $cycles | ${errors:-?} | ${lost:-?} B | ${in_use:-?} |")
done

echo
echo "| FMU | cycles | memcheck errors | definitely lost | in use at exit |"
echo "|---|---|---|---|---|"
printf '%s\n' "${rows[@]}"
exit $status
