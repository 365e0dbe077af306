#!/usr/bin/env bash
# Instruction counts (valgrind callgrind: repeatable whatever else the machine runs) of
# cfdemSolverVOF and interFoam on the upstream damBreak and damBreakFine, to END_TIME
# (default 0.1 s: callgrind runs ~50x slower). Usage: benchmarks/instructions.sh [END_TIME]
set -euo pipefail
cd "$(dirname "$0")/.."
end="${1:-0.1}"
export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
command -v valgrind >/dev/null || { echo "valgrind is needed (apt-get install valgrind)" >&2; exit 1; }
cargo build --release --bin cfdemSolverVOF >/dev/null
ours="$PWD/target/release/cfdemSolverVOF"
upstream=/usr/share/doc/openfoam-examples/examples/multiphase/interFoam/laminar/damBreak/damBreak
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

count() { # case-dir solver -> instructions
    local d="$work/run"
    rm -rf "$d"; cp -r "$1" "$d"
    (cd "$d" && valgrind --tool=callgrind --callgrind-out-file=/dev/null "$2" >/dev/null 2>callgrind.err || true
     sed -n 's/.*Collected : \([0-9]*\).*/\1/p' callgrind.err)
}

printf '%-14s %16s %16s %8s\n' case interFoam ours ratio
for c in damBreak damBreakFine; do
    d="$work/$c"
    cp -r "$upstream" "$d"; chmod -R u+w "$d"
    (
        cd "$d"
        if [ "$c" = damBreakFine ]; then
            sed -i -e s/"23 8"/"46 10"/g -e s/"19 8"/"40 10"/g \
                -e s/"23 42\(.*\) 1 1)"/"46 76\1 2 1)"/g -e s/"4 42\(.*\) 1 1)"/"4 76\1 2 1)"/g \
                -e s/"19 42\(.*\) 1 1)"/"40 76\1 2 1)"/g system/blockMeshDict
            sed -i -e s/"\(deltaT[ \t]*\) 0.001;"/"\1 5e-04;"/g system/controlDict
        fi
        sed -i -e s/"^endTime .*"/"endTime $end;"/ system/controlDict
        cp 0/alpha.water.orig 0/alpha.water
        blockMesh >/dev/null 2>&1 && setFields >/dev/null 2>&1
    )
    r=$(count "$d" "$(command -v interFoam)")
    o=$(count "$d" "$ours")
    printf '%-14s %16s %16s %8.3f\n' "$c" "$r" "$o" "$(awk -v a="$o" -v b="$r" 'BEGIN { print a / b }')"
done
