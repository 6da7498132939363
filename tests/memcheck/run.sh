#!/usr/bin/env bash
# Valgrind memcheck of every FMU in dist/ (FMI 2.0, cycles.c) and dist/fmi3/ (FMI 3.0,
# cycles3.c), or in $SMA_FMU_DIST and $SMA_FMU_DIST/fmi3: CYCLES life cycles each, asserting
# 0 errors and 0 bytes definitely lost; prints one summary line per FMU and one markdown
# table (FMI 3.0 rows named "<model> (FMI 3.0)") ready to paste.
#
#     bash tests/memcheck/run.sh [CYCLES]        (default 1000)
set -euo pipefail
cd "$(dirname "$0")/../.."
cycles=${1:-1000}
dist=${SMA_FMU_DIST:-dist}
command -v valgrind >/dev/null || { echo "error: valgrind is not installed" >&2; exit 1; }
if ! ls "$dist"/*.fmu "$dist"/fmi3/*.fmu >/dev/null 2>&1; then
  cargo run --release -p packaging -- --no-demo
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
flags=(-std=c11 -O1 -g -Wall -Wextra -Werror)
cc "${flags[@]}" -o "$work/cycles" tests/memcheck/cycles.c tests/memcheck/fmu.c \
  tests/memcheck/common.c -ldl -lm
cc "${flags[@]}" -o "$work/cycles3" tests/memcheck/cycles3.c tests/memcheck/fmu3.c \
  tests/memcheck/common.c -ldl -lm

rows=()
status=0
# check DRIVER FMU LABEL KEY: runs DRIVER on the extracted FMU under valgrind, prints its line
# and appends its table row; KEY names the files in $work.
check() {
  local driver=$1 fmu=$2 name=$3 key=$4
  local dir="$work/$key" log="$work/$key.valgrind" out="$work/$key.out"
  python3 -m zipfile -e "$fmu" "$dir"
  local start=$SECONDS rc=0
  valgrind --tool=memcheck --leak-check=full --errors-for-leak-kinds=definite \
    --error-exitcode=99 --log-file="$log" "$work/$driver" "$dir" "$cycles" >"$out" || rc=$?
  local secs=$((SECONDS - start)) errors lost in_use
  errors=$(sed -n 's/.*ERROR SUMMARY: \([0-9,]*\) errors.*/\1/p' "$log" | tail -1 | tr -d ,)
  lost=$(sed -n 's/.*definitely lost: \([0-9,]*\) bytes.*/\1/p' "$log" | tail -1 | tr -d ,)
  # with no leak at all valgrind prints "All heap blocks were freed" and no LEAK SUMMARY
  if [[ -z $lost ]] && grep -q "All heap blocks were freed" "$log"; then lost=0; fi
  in_use=$(sed -n 's/.*in use at exit: \([0-9,]*\) bytes in \([0-9,]*\) blocks.*/\1 bytes in \2 blocks/p' "$log" | tail -1)
  echo "$name: $(cat "$out"); valgrind: ${errors:-?} errors, ${lost:-?} bytes definitely lost, in use at exit ${in_use:-?}, exit $rc, ${secs} s"
  if [[ $rc -ne 0 || $errors != 0 || $lost != 0 ]]; then
    echo "error: memcheck of $name failed; valgrind log:" >&2
    cat "$log" >&2
    status=1
  fi
  rows+=("| $name | $cycles | ${errors:-?} | ${lost:-?} B | ${in_use:-?} |")
}

for fmu in "$dist"/*.fmu; do
  name=$(basename "$fmu" .fmu)
  check cycles "$fmu" "$name" "fmi2-$name"
done
fmi3=("$dist"/fmi3/*.fmu)
if [[ ! -f ${fmi3[0]} ]]; then
  echo "error: no FMI 3.0 FMUs in $dist/fmi3" >&2
  status=1
else
  for fmu in "${fmi3[@]}"; do
    name=$(basename "$fmu" .fmu)
    check cycles3 "$fmu" "$name (FMI 3.0)" "fmi3-$name"
  done
fi

echo
echo "| FMU | cycles | memcheck errors | definitely lost | in use at exit |"
echo "|---|---|---|---|---|"
printf '%s\n' "${rows[@]}"
exit $status
