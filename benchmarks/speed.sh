#!/usr/bin/env bash
# Wall time of cfdemSolverVOF against interFoam on the upstream damBreak and damBreakFine
# cases, run alternately in one session (interFoam, ours, interFoam, ours, ...).
# Usage: benchmarks/speed.sh [repeats (default 3)]   Prints a table and the ratios.
set -euo pipefail
cd "$(dirname "$0")/.."
repeats="${1:-3}"
export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
cargo build --release --bin cfdemSolverVOF >/dev/null
ours="$PWD/target/release/cfdemSolverVOF"
upstream=/usr/share/doc/openfoam-examples/examples/multiphase/interFoam/laminar/damBreak/damBreak
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

prepare() { # name fine?
    local d="$work/$1"
    cp -r "$upstream" "$d"; chmod -R u+w "$d"
    (
        cd "$d"
        if [ "$2" = fine ]; then
            sed -i -e s/"23 8"/"46 10"/g -e s/"19 8"/"40 10"/g \
                -e s/"23 42\(.*\) 1 1)"/"46 76\1 2 1)"/g -e s/"4 42\(.*\) 1 1)"/"4 76\1 2 1)"/g \
                -e s/"19 42\(.*\) 1 1)"/"40 76\1 2 1)"/g system/blockMeshDict
            sed -i -e s/"\(deltaT[ \t]*\) 0.001;"/"\1 5e-04;"/g -e s/"\(endTime[ \t]*\) 1;"/"\1 0.4;"/g \
                system/controlDict
        fi
        cp 0/alpha.water.orig 0/alpha.water
        blockMesh >/dev/null 2>&1 && setFields >/dev/null 2>&1
    )
}

run_once() { # case solver -> seconds
    local d="$work/run"
    rm -rf "$d"; cp -r "$work/$1" "$d"
    local t0 t1
    t0=$(date +%s.%N)
    (cd "$d" && "$2" >/dev/null 2>&1)
    t1=$(date +%s.%N)
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.4f", b - a }'
}

printf '%-14s %-6s %12s %12s %8s\n' case run interFoam_s ours_s ratio
for c in damBreak damBreakFine; do
    prepare "$c" "$([ $c = damBreakFine ] && echo fine || echo coarse)"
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
