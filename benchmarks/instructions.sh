#!/usr/bin/env bash
# Instruction counts (valgrind callgrind: repeatable whatever else the machine runs) of
# cfdemSolverVOF and interFoam on the upstream damBreak and damBreakFine to END_TIME
# (default 0.1 s: callgrind runs ~50x slower) and damBreakWithObstacle (static mesh) to
# OBSTACLE_END (default 0.02 s). CFDEM_SOLVER=path counts that build in place of this one.
# Usage: benchmarks/instructions.sh [END_TIME] [OBSTACLE_END] [cases]
set -euo pipefail
cd "$(dirname "$0")/.."
end="${1:-0.1}"
obstacle_end="${2:-0.02}"
cases="${3:-damBreak damBreakFine damBreakWithObstacle}"
command -v valgrind >/dev/null || { echo "valgrind is needed (apt-get install valgrind)" >&2; exit 1; }
. benchmarks/common.sh

count() { # case-dir solver -> instructions
    fresh_copy "$1"
    (cd "$work/run" && valgrind --tool=callgrind --callgrind-out-file=/dev/null "$2" >/dev/null 2>callgrind.err || true
     sed -n 's/.*Collected : \([0-9]*\).*/\1/p' callgrind.err)
}

printf '%-21s %6s %16s %16s %8s\n' case end interFoam ours ratio
for c in $cases; do
    e="$end"
    [ "$c" = damBreakWithObstacle ] && e="$obstacle_end"
    d="$work/$c"
    prepare "$c" "$d" "$e"
    r=$(count "$d" "$(command -v interFoam)")
    o=$(count "$d" "$ours")
    printf '%-21s %6s %16s %16s %8.4f\n' "$c" "$e" "$r" "$o" "$(awk -v a="$o" -v b="$r" 'BEGIN { print a / b }')"
done
