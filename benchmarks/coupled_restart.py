#!/usr/bin/env python3
"""A coupled tutorial stopped and restarted (issue 11): pouring1 by default.

    benchmarks/coupled_restart.py [--tutorial pouring1] [--restart 1] [--solver PATH]

The tutorial (and tutorials/scripts) is copied to a temporary folder, set to
writePrecision 17 and run by its Allrun to its end (the uninterrupted run). A copy of the
finished case without the time directories after --restart is run again from --restart
(startFrom latestTime) to the end. Printed: the largest |d level| of the centre probe over
every step after the restart and at the write times, whether the particle count is equal at
every step, the final levels; then the tutorial's validate is run on the restarted run (its
surfaceElevation series up to the restart time from the uninterrupted run, then the
restarted run's).
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import kill_restart as kr  # noqa: E402


def series(path):
    """{time: (level, nParticles)} of a surfaceElevation.dat."""
    names, rows = None, {}
    for line in open(path):
        if line.startswith("#"):
            names = line[1:].split()
            continue
        v = line.split()
        if v:
            rows[round(float(v[0]), 9)] = (float(v[1]), int(float(v[names.index("nParticles")])))
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tutorial", default="pouring1")
    ap.add_argument("--restart", default="1")
    ap.add_argument("--solver", default=os.path.join(kr.REPO, "target/release/cfdemSolverVOF"))
    args = ap.parse_args()
    root = tempfile.mkdtemp(prefix="coupled_restart.")
    full = os.path.join(root, "full")
    for d in [args.tutorial, "scripts"]:
        shutil.copytree(os.path.join(kr.REPO, "tutorials", d), os.path.join(full, d))
    case = os.path.join(full, args.tutorial)
    kr.set_entry(os.path.join(case, "CFD/system/controlDict"), "writePrecision", "17")
    env = dict(kr.ENV, CFDEM_SOLVER=args.solver)
    with open(os.path.join(root, "log.Allrun"), "w") as log:
        subprocess.run(["nice", "-n", "15", "./Allrun"], cwd=case, env=env, stdout=log,
                       stderr=subprocess.STDOUT, check=True)
    again = os.path.join(root, "restarted")
    shutil.copytree(full, again)
    cfd = os.path.join(again, args.tutorial, "CFD")
    for t in kr.times(cfd):
        if float(t) > float(args.restart) + 1e-9:
            shutil.rmtree(os.path.join(cfd, t))
    kr.set_entry(os.path.join(cfd, "system/controlDict"), "startFrom", "latestTime")
    elevation = os.path.join(cfd, "postProcessing/surfaceElevation")
    start = kr.times(cfd)[-1]
    shutil.rmtree(os.path.join(elevation, start), ignore_errors=True)
    assert kr.run(args.solver, cfd, "log.restart") == 0, "the restart failed"

    ref = series(os.path.join(elevation, "0/surfaceElevation.dat"))
    new = series(os.path.join(elevation, start, "surfaceElevation.dat"))
    steps = sorted(new)
    d_level = max(abs(ref[t][0] - new[t][0]) for t in steps)
    writes = [t for t in steps if abs(t * 10 - round(t * 10)) < 1e-6]
    d_write = max(abs(ref[t][0] - new[t][0]) for t in writes)
    counts = sum(ref[t][1] != new[t][1] for t in steps)
    end = steps[-1]
    print(f"{args.tutorial} restarted from {start} s, {len(steps)} steps to {end} s")
    print(f"max |d level| every step {d_level:.1e} m, at the {len(writes)} write times {d_write:.1e} m")
    print(f"particle count differs at {counts} of {len(steps)} steps; at the end {ref[end][1]} and {new[end][1]}")
    print(f"final level {ref[end][0]} m (uninterrupted) and {new[end][0]} m (restarted)")

    # validate the restarted run: its series, led by the uninterrupted one's up to the restart
    path = os.path.join(elevation, "0/surfaceElevation.dat")
    lines = open(path).read().splitlines(keepends=True)
    head = [l for l in lines if l.startswith("#") or (l.split() and float(l.split()[0]) <= float(start) + 1e-9)]
    tail = [l for l in open(os.path.join(elevation, start, "surfaceElevation.dat")) if not l.startswith("#")]
    open(path, "w").write("".join(head + tail))
    out = subprocess.run(["./validate"], cwd=os.path.join(again, args.tutorial), env=env,
                         capture_output=True, text=True)
    print("".join(l + "\n" for l in out.stdout.splitlines() if l.startswith(("CHECK", "validation"))))
    print(f"(runs in {root})")
    return out.returncode


if __name__ == "__main__":
    sys.exit(main())
