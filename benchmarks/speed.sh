#!/usr/bin/env bash
# Wall time of cfdemSolverVOF against interFoam on the upstream damBreak and damBreakFine
# cases, run alternately in one session (interFoam, ours, interFoam, ours, ...).
# Usage: benchmarks/speed.sh [repeats (default 3)]   Prints a table and the ratios.
set -euo pipefail
cd "$(dirname "$0")/.."
repeats="${1:-3}"
. benchmarks/common.sh

run_once() { # case solver -> seconds (a failed run is timed too)
    fresh_copy "$work/$1"
    seconds "$work/run" "$2" || true
}

printf '%-14s %-6s %12s %12s %8s\n' case run interFoam_s ours_s ratio
for c in damBreak damBreakFine; do
    if [ "$c" = damBreakFine ]; then
        prepare_dam_break "$work/$c" fine -e s/"\(endTime[ \t]*\) 1;"/"\1 0.4;"/g
    else
        prepare_dam_break "$work/$c" coarse
    fi
    sum_ref=0; sum_ours=0
    for i in $(seq 1 "$repeats"); do
        r=$(run_once "$c" interFoam)
        o=$(run_once "$c" "$ours")
        sum_ref=$(awk -v a="$sum_ref" -v b="$r" 'BEGIN { print a + b }')
        sum_ours=$(awk -v a="$sum_ours" -v b="$o" 'BEGIN { print a + b }')
        printf '%-14s %-6s %12.3f %12.3f %8.3f\n' "$c" "$i" "$r" "$o" "$(awk -v a="$o" -v b="$r" 'BEGIN { print a / b }')"
    done
    printf '%-14s %-6s %12.3f %12.3f %8.3f\n' "$c" total "$sum_ref" "$sum_ours" "$(awk -v a="$sum_ours" -v b="$sum_ref" 'BEGIN { print a / b }')"
done
