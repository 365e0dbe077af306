#!/usr/bin/env bash
# Instruction counts (valgrind callgrind: repeatable whatever else the machine runs) of
# cfdemSolverVOF and interFoam on the upstream damBreak and damBreakFine, to END_TIME
# (default 0.1 s: callgrind runs ~50x slower). Usage: benchmarks/instructions.sh [END_TIME]
set -euo pipefail
cd "$(dirname "$0")/.."
end="${1:-0.1}"
command -v valgrind >/dev/null || { echo "valgrind is needed (apt-get install valgrind)" >&2; exit 1; }
. benchmarks/common.sh

count() { # case-dir solver -> instructions
    fresh_copy "$1"
    (cd "$work/run" && valgrind --tool=callgrind --callgrind-out-file=/dev/null "$2" >/dev/null 2>callgrind.err || true
     sed -n 's/.*Collected : \([0-9]*\).*/\1/p' callgrind.err)
}

printf '%-14s %16s %16s %8s\n' case interFoam ours ratio
for c in damBreak damBreakFine; do
    d="$work/$c"
    prepare_dam_break "$d" "$([ "$c" = damBreakFine ] && echo fine || echo coarse)" \
        -e s/"^endTime .*"/"endTime $end;"/
    r=$(count "$d" "$(command -v interFoam)")
    o=$(count "$d" "$ours")
    printf '%-14s %16s %16s %8.3f\n' "$c" "$r" "$o" "$(awk -v a="$o" -v b="$r" 'BEGIN { print a / b }')"
done
