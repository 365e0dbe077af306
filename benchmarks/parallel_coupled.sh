#!/bin/bash
# Coupled run on 1 rank and on 2 (mpirun -np 2 cfdemSolverVOF -parallel), one after the
# other, on the case of tests/parallel_coupled.rs (tests/cases/pouringSmall with 108 grains
# created on a lattice, decomposed simple (2 1 1)), with the case's own solver tolerances.
# Prints the wall time per CFD step of each phase (postProcessing/timers) and the ratio
# np1 / np2, and the largest particle position difference between the two runs.
#
#   benchmarks/parallel_coupled.sh [END_TIME] [WORK_DIR]     (defaults 0.2, a temp dir)
#
# Needs the release build (cargo build --release --bins) and mpirun (openmpi-bin).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
end=${1:-0.2}
work=${2:-$(mktemp -d)}
mkdir -p "$work"
export WM_PROJECT_DIR=${WM_PROJECT_DIR:-/usr/share/openfoam}
export PATH="$here/target/release:$PATH"
command -v mpirun > /dev/null || { echo "mpirun not found: run ./scripts/setup.sh" >&2; exit 1; }

rm -rf "$work/np1" "$work/np2"
cp -r "$here/tests/cases/pouringSmall" "$work/np1"
python3 - "$work/np1" "$end" <<'EOF'
import sys, re
case, end = sys.argv[1], sys.argv[2]
p = case + "/DEM/in.liggghts_run"
s = open(p).read()
i, j = s.index("fix             pts1"), s.index("fix             integr")
grid = (0.005, 0.0105, 0.016, 0.0215, 0.027, 0.0325)
g = "".join(f"create_atoms    1 single {x} {y} {z} units box\n"
            for z in (0.05, 0.0555, 0.061) for y in grid for x in grid)
g += "set             group all diameter 0.004 density 2600\n" \
     "velocity        all set 0.1 0 0 units box\n"
open(p, "w").write(s[:i] + g + s[j:])
c = case + "/CFD/system/controlDict"
t = open(c).read()
t = re.sub(r"\nendTime\s+[^;]*;", f"\nendTime         {end};", t)
t = re.sub(r"\nwriteInterval\s+[^;]*;", f"\nwriteInterval   {end};", t)
open(c, "w").write(t)
EOF
cd "$work/np1/CFD"
rm -f system/surfaceElevation
cp 0/alpha.water.orig 0/alpha.water
blockMesh > log.blockMesh
setFields > log.setFields
printf 'FoamFile { version 2.0; format ascii; class dictionary; object decomposeParDict; }\nnumberOfSubdomains 2;\nmethod simple;\ncoeffs { n (2 1 1); }\n' > system/decomposeParDict
cp -r "$work/np1" "$work/np2"
(cd "$work/np2/CFD" && decomposePar > log.decomposePar)

(cd "$work/np1/CFD" && cfdemSolverVOF > log.cfdemSolverVOF)
(cd "$work/np2/CFD" && mpirun --allow-run-as-root -np 2 cfdemSolverVOF -parallel > log.cfdemSolverVOF)

python3 - "$work" <<'EOF'
import sys
work = sys.argv[1]
def timers(path):
    out = {}
    # "  name  <wall> s  <share> %" (and, since main's CPU timers, "  <cpu> s" after it)
    for line in open(path):
        parts = line.split()
        if "%" in parts:
            i = parts.index("%")
            out[" ".join(parts[:i - 3])] = float(parts[i - 3])
    return out
def steps(log):
    return sum(1 for l in open(log) if l.startswith("Time = "))
def track(path):
    d = {}
    for l in open(path):
        if l.startswith("#") or not l.strip():
            continue
        w = l.split()
        d[(w[0], w[1])] = [float(x) for x in w[2:5]]
    return d
a = timers(f"{work}/np1/CFD/postProcessing/timers/0/timers.dat")
b = timers(f"{work}/np2/CFD/processor0/postProcessing/timers/0/timers.dat")
n = steps(f"{work}/np1/CFD/log.cfdemSolverVOF")
m = steps(f"{work}/np2/CFD/log.cfdemSolverVOF")
print(f"{n} CFD steps (np1), {m} (np2); ms per step; ratio np1/np2 (> 1: np2 faster)")
for k in a:
    if k in b and a[k] > 0:
        print(f"  {k:40s} np1 {1e3 * a[k] / n:9.3f}  np2 {1e3 * b[k] / m:9.3f}  ratio {a[k] / n / (b[k] / m):6.3f}")
ta = track(f"{work}/np1/CFD/postProcessing/particles/0/particleTrack.dat")
tb = track(f"{work}/np2/CFD/processor0/postProcessing/particles/0/particleTrack.dat")
worst = max(max(abs(x - y) for x, y in zip(ta[k], tb[k])) for k in ta)
print(f"particle positions np2 - np1: max |dx| = {worst:.3e} m over {len(ta)} rows ({len(tb)} in np2)")
EOF
