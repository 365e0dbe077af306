#!/usr/bin/env bash
# Parallel speed-up, the OpenFOAM way: wall time of np 1 and np 2 (decomposePar simple
# (2 1 1), mpirun -np 2 ... -parallel) for cfdemSolverVOF and for interFoam on the same case,
# run alternately (ours np 1, ours np 2, interFoam np 1, interFoam np 2, repeated) on fresh
# copies. Cases: damBreakFine (7700 cells, to 0.4 s) and damBreakWithObstacle (the static
# 32^3 mesh, to OBSTACLE_END s, default 0.1). Meaningful only with 2 free cores: the load
# average at each set's start is printed beside it.
# Usage: benchmarks/parallel_speed.sh [repeats (default 3)] [cases (default both)]
set -euo pipefail
cd "$(dirname "$0")/.."
repeats="${1:-3}"
cases="${2:-damBreakFine damBreakWithObstacle}"
. benchmarks/common.sh

end_of() {
    case "$1" in damBreakFine) echo 0.4 ;; *) echo "${OBSTACLE_END:-0.1}" ;; esac
}

decompose() { # DIR: decomposeParDict simple (2 1 1) and decomposePar
    cat > "$1/system/decomposeParDict" <<'DICT'
FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }
numberOfSubdomains 2;
method simple;
coeffs { n (2 1 1); }
DICT
    (cd "$1" && decomposePar > /dev/null 2>&1)
}

mpi=(mpirun --allow-run-as-root -np 2)
par_solver=""
on_two_ranks() { "${mpi[@]}" "$par_solver" -parallel; }

run_np() { # CASE SOLVER NP -> wall seconds
    fresh_copy "$work/$1"
    if [ "$3" = 2 ]; then
        decompose "$work/run"
        par_solver="$2"
        seconds "$work/run" on_two_ranks
    else
        seconds "$work/run" "$2"
    fi
}

printf '%-21s %4s %6s %9s %9s %7s %9s %9s %7s\n' case set load ours_np1 ours_np2 ratio if_np1 if_np2 ratio
for c in $cases; do
    prepare "$c" "$work/$c" "$(end_of "$c")"
    for i in $(seq 1 "$repeats"); do
        load=$(cut -d' ' -f1 /proc/loadavg)
        o1=$(run_np "$c" "$ours" 1); o2=$(run_np "$c" "$ours" 2)
        i1=$(run_np "$c" interFoam 1); i2=$(run_np "$c" interFoam 2)
        printf '%-21s %4s %6s %9s %9s %7s %9s %9s %7s\n' "$c" "$i" "$load" "$o1" "$o2" \
            "$(awk -v a="$o1" -v b="$o2" 'BEGIN { printf "%.2f", a / b }')" "$i1" "$i2" \
            "$(awk -v a="$i1" -v b="$i2" 'BEGIN { printf "%.2f", a / b }')"
    done
done
echo "ratio: np 1 wall / np 2 wall (the speed-up; above 1 is faster on 2 ranks)"
