#!/usr/bin/env bash
# Wall and user CPU time of cfdemSolverVOF against interFoam on the upstream damBreak (to
# 1 s), damBreakFine (to 0.4 s) and damBreakWithObstacle (static mesh, to 0.5 s), run
# alternately in one session (interFoam, ours, interFoam, ours, ...).
# Usage: benchmarks/speed.sh [repeats (default 3)] [cases (default all three)]
# OBSTACLE_END=t runs damBreakWithObstacle to t s instead.
# CFDEM_SOLVER=path runs that build in place of this one. Prints each pair, the totals and
# the ratios ours/interFoam, with the smallest and largest ratio of the pairs (the spread).
set -euo pipefail
cd "$(dirname "$0")/.."
repeats="${1:-3}"
cases="${2:-damBreak damBreakFine damBreakWithObstacle}"
. benchmarks/common.sh

end_of() {
    case "$1" in damBreak) echo 1 ;; damBreakFine) echo 0.4 ;; *) echo "${OBSTACLE_END:-0.5}" ;; esac
}

run_once() { # case solver -> "wall user" (a failed run is timed too)
    fresh_copy "$work/$1"
    wall_user "$work/run" "$2" || true
}

printf '%-21s %-5s %9s %9s %9s %9s %7s %7s\n' case run if_wall ours_wall if_user ours_user wall user
for c in $cases; do
    prepare "$c" "$work/$c" "$(end_of "$c")"
    rows=""
    for i in $(seq 1 "$repeats"); do
        r=$(run_once "$c" interFoam)
        o=$(run_once "$c" "$ours")
        row="$r $o"
        rows="$rows$row"$'\n'
        awk -v c="$c" -v i="$i" '{ printf "%-21s %-5s %9.2f %9.2f %9.2f %9.2f %7.3f %7.3f\n", c, i, $1, $3, $2, $4, $3 / $1, $4 / $2 }' <<<"$row"
    done
    printf '%s' "$rows" | awk -v c="$c" '
        { rw += $1; ru += $2; ow += $3; ou += $4; w = $3 / $1; u = $4 / $2
          if (NR == 1 || w < wmin) wmin = w; if (NR == 1 || w > wmax) wmax = w
          if (NR == 1 || u < umin) umin = u; if (NR == 1 || u > umax) umax = u }
        END { printf "%-21s %-5s %9.2f %9.2f %9.2f %9.2f %7.3f %7.3f  (pairs: wall %.3f-%.3f, user %.3f-%.3f)\n",
              c, "total", rw, ow, ru, ou, ow / rw, ou / ru, wmin, wmax, umin, umax }'
done
