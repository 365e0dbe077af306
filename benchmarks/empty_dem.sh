#!/usr/bin/env bash
# Cost of an empty DEM: the upstream damBreak (fixed deltaT 0.001, to END_TIME) run by
# cfdemSolverVOF as a pure VOF case and as a coupled case whose DEM/ script creates no
# particles, alternately. Usage: benchmarks/empty_dem.sh [repeats (3)] [END_TIME (1)]
set -euo pipefail
cd "$(dirname "$0")/.."
repeats="${1:-3}"; end="${2:-1}"
. benchmarks/common.sh

mkdir -p "$work/pure" "$work/coupled"
for c in pure coupled; do
    prepare_dam_break "$work/$c/CFD" coarse \
        -e 's/^adjustTimeStep .*/adjustTimeStep  no;/' -e "s/^endTime .*/endTime $end;/"
done
mkdir -p "$work/coupled/DEM"
cat > "$work/coupled/CFD/constant/couplingProperties" <<'DICT'
FoamFile { version 2.0; format ascii; class dictionary; object couplingProperties; }
couplingInterval 100;
voidFractionModel centre;
forceModels (DiFeliceDrag gradPForce);
momCoupleModel implicit;
liggghtsScript "../DEM/in.liggghts_run";
DICT
cat > "$work/coupled/DEM/in.liggghts_run" <<'DEM'
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block 0 0.584 0 0.584 0 0.0146 units box
create_box 1 domain
neighbor 0.002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5e6
fix m2 all property/global poissonsRatio peratomtype 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-5
fix gravi all gravity 9.81 vector 0.0 -1.0 0.0
fix integr all nve/sphere
fix cfd all couple/cfd couple_every 100 mpi
fix cfd2 all couple/cfd/force
DEM

run_once() { # case -> seconds
    fresh_copy "$work/$1"
    seconds "$work/run/CFD" "$ours" || { echo "run failed: $1" >&2; exit 1; }
}

printf '%-6s %12s %12s %8s\n' run pure_s emptyDEM_s ratio
sp=0; sc=0
for i in $(seq 1 "$repeats"); do
    p=$(run_once pure); c=$(run_once coupled)
    sp=$(awk -v a="$sp" -v b="$p" 'BEGIN { print a + b }'); sc=$(awk -v a="$sc" -v b="$c" 'BEGIN { print a + b }')
    printf '%-6s %12.3f %12.3f %8.3f\n' "$i" "$p" "$c" "$(awk -v a="$c" -v b="$p" 'BEGIN { print a / b }')"
done
printf '%-6s %12.3f %12.3f %8.3f\n' total "$sp" "$sc" "$(awk -v a="$sc" -v b="$sp" 'BEGIN { print a / b }')"
