#!/usr/bin/env bash
# CPU cost of the `auto` models against a coupled tutorial's hand-chosen ones, as a ratio in
# one run: two copies of tutorials/TUTORIAL, the second with
#   voidFractionModel auto; autoProps { alphaMin A; } momCoupleModel auto; fluidVelocityModel auto;
# appended to CFD/constant/couplingProperties (later entries replace earlier ones), each run
# by the tutorial's own `./Allclean; ./Allrun` (no arguments) at the same time, pinned to
# cores 0 and 1, then again with the cores swapped; ROUNDS rounds. Prints each pair's total
# CPU (the solver log's `Time per phase`, CFD/log.cfdemSolverVOF), the ratio auto / shipped,
# the coupling and LIGGGHTS phases, and the mean ratio. Pinned, swapped pairs because one pair
# of the same build scattered by 10 points on the 2-core VM (docs/stability.md, "Cheaper
# weighing").
# Usage: benchmarks/auto_cost.sh [TUTORIAL (default denseBedEntry) [ROUNDS (default 3)]]
# ALPHA_MIN=a sets autoProps' alphaMin (default 0.3, as the tutorials' own alphaMin).
# CFDEM_SOLVER=path runs that build in place of this one.
set -euo pipefail
cd "$(dirname "$0")/.."
tutorial="${1:-denseBedEntry}"
rounds="${2:-3}"
[ -d "tutorials/$tutorial/CFD" ] || { echo "tutorials/$tutorial/CFD not found: give a coupled tutorial" >&2; exit 2; }
. benchmarks/common.sh
PATH="$(dirname "$ours"):$PATH"
export PATH

for v in shipped auto; do
    mkdir -p "$work/$v"
    git ls-files "tutorials/$tutorial" tutorials/scripts | tar cf - -T - | tar xf - -C "$work/$v"
done
printf 'voidFractionModel auto;\nautoProps { alphaMin %s; }\nmomCoupleModel auto;\nfluidVelocityModel auto;\n' \
    "${ALPHA_MIN:-0.3}" >> "$work/auto/tutorials/$tutorial/CFD/constant/couplingProperties"

phase() { # variant phase-pattern -> CPU seconds of that phase
    grep -A9 'per phase' "$work/$1/tutorials/$tutorial/CFD/log.cfdemSolverVOF" |
        awk -v k="$2" '$0 ~ k { print $(NF-1) }' | head -n 1
}
run() { # variant core
    (cd "$work/$1/tutorials/$tutorial" && ./Allclean >/dev/null 2>&1 &&
        taskset -c "$2" ./Allrun >allrun.out 2>&1)
}

ratios=()
printf '%-6s %-8s %10s %10s %8s %14s %14s\n' round cores shipped auto ratio coupling LIGGGHTS
for r in $(seq 1 "$rounds"); do
    for cores in "0 1" "1 0"; do
        set -- $cores
        run shipped "$1" & a=$!
        run auto "$2" & b=$!
        wait "$a" && wait "$b" || { echo "a run failed: see $work/*/tutorials/$tutorial/allrun.out" >&2; trap - EXIT; exit 1; }
        s=$(phase shipped '^  total'); u=$(phase auto '^  total')
        ratio=$(awk -v s="$s" -v u="$u" 'BEGIN { printf "%+.2f", 100 * (u / s - 1) }')
        ratios+=("$ratio")
        printf '%-6s %-8s %10s %10s %7s%% %6s/%-7s %6s/%-7s\n' "$r" "$1,$2" "$s" "$u" "$ratio" \
            "$(phase auto coupling)" "$(phase shipped coupling)" "$(phase auto LIGGGHTS)" "$(phase shipped LIGGGHTS)"
    done
done
grep -h '^auto:' "$work/auto/tutorials/$tutorial/CFD/log.cfdemSolverVOF" || true
printf '%s\n' "${ratios[@]}" | awk '{ s += $1; n++ } END { printf "mean ratio auto / shipped: %+.2f %% over %d pairs\n", s / n, n }'
