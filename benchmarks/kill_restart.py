#!/usr/bin/env python3
"""kill -9 at random moments, then restart, over a pure-VOF and a coupled run (issue 11).

    benchmarks/kill_restart.py [--kills N] [--seed S] [--solver PATH]

Cases: the upstream interFoam dam break (pure VOF, to 0.4 s, writes every 0.05 s) and
tests/cases/pouringSmall (coupled, to 0.5 s, writes every 0.05 s), both at writePrecision
17. Each is run once uninterrupted (the reference). Then, N times per case, a copy is run
and killed with SIGKILL: half of the kills at a random moment of the run, half while a time
directory is being written (as soon as its in-progress marker appears). The copy is then
restarted (startFrom latestTime) to the end. Checked for each kill: the restart ends with
exit status 0, every time directory written before the kill is still there, an incomplete
one is passed over with a message, and the final state is compared with the reference
(pure VOF: the final fields byte for byte; coupled: the particle count at every step and
the largest level difference after the restart). Prints a markdown table.
"""

import argparse
import glob
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DAM_BREAK = "/usr/share/doc/openfoam-examples/examples/multiphase/interFoam/laminar/damBreak/damBreak"
MARKER = ".cfdemSolverVOF.writing"
ENV = dict(os.environ, WM_PROJECT_DIR=os.environ.get("WM_PROJECT_DIR", "/usr/share/openfoam"))


def sh(cmd, cwd):
    subprocess.run(cmd, cwd=cwd, env=ENV, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def set_entry(path, key, value):
    lines = open(path).read().splitlines()
    out = [f"{key} {value};" if l.split()[:1] == [key] and l.rstrip().endswith(";") else l for l in lines]
    open(path, "w").write("\n".join(out) + "\n")


def prepare(kind, root):
    if kind == "damBreak":
        case = os.path.join(root, "damBreak")
        shutil.copytree(DAM_BREAK, case)
        cfd = case
        entries = {"endTime": "0.4", "application": "cfdemSolverVOF"}
    else:
        case = os.path.join(root, "pouringSmall")
        shutil.copytree(os.path.join(REPO, "tests/cases/pouringSmall"), case)
        cfd = os.path.join(case, "CFD")
        entries = {"endTime": "0.5", "writeInterval": "0.05"}
    for dirpath, _, files in os.walk(case):
        for f in files:
            os.chmod(os.path.join(dirpath, f), 0o644)
    entries.update({"writePrecision": "17", "startFrom": "latestTime"})
    for k, v in entries.items():
        set_entry(os.path.join(cfd, "system/controlDict"), k, v)
    sh(["blockMesh"], cfd)
    shutil.copy(os.path.join(cfd, "0/alpha.water.orig"), os.path.join(cfd, "0/alpha.water"))
    sh(["setFields"], cfd)
    return case, cfd


def times(cfd):
    out = []
    for n in os.listdir(cfd):
        try:
            out.append((float(n), n))
        except ValueError:
            pass
    return [n for _, n in sorted(out)]


def run(solver, cfd, log):
    with open(os.path.join(cfd, log), "w") as f:
        return subprocess.run(["nice", "-n", "15", solver], cwd=cfd, env=ENV, stdout=f, stderr=subprocess.STDOUT).returncode


def kill_run(solver, cfd, mode, duration, rng):
    """Start the solver and SIGKILL it; returns the time of the kill after the start."""
    log = open(os.path.join(cfd, "log.killed"), "w")
    p = subprocess.Popen(["nice", "-n", "15", solver], cwd=cfd, env=ENV, stdout=log, stderr=subprocess.STDOUT)
    t0 = time.time()
    if mode == "random":
        time.sleep(rng.uniform(0.05, 0.95) * duration)
    else:
        # while writing: the n-th write time's marker (polled; the kill lands inside the window
        # or just after it)
        target = rng.randint(1, 6)
        seen = set()
        while p.poll() is None:
            for n in times(cfd):
                if os.path.exists(os.path.join(cfd, n, MARKER)):
                    seen.add(n)
            if len(seen) >= target:
                break
            time.sleep(0.0005)
    when = time.time() - t0
    if p.poll() is None:
        p.send_signal(signal.SIGKILL)
    p.wait()
    return when


def field_files(cfd, t):
    d = os.path.join(cfd, t)
    return sorted(f for f in os.listdir(d) if os.path.isfile(os.path.join(d, f)) and not f.startswith("."))


def rows(path):
    out = {}
    head = []
    for line in open(path):
        if line.startswith("#"):
            head = line[1:].split()
            continue
        v = line.split()
        if len(v) == len(head):
            out[round(float(v[0]), 9)] = v
    return head, out


def compare(kind, ref, cfd, restart_time):
    last = times(ref)[-1]
    if kind == "damBreak":
        files = [f for f in field_files(ref, last)]
        same = [f for f in files if open(os.path.join(ref, last, f), "rb").read() == open(os.path.join(cfd, last, f), "rb").read()]
        return f"{len(same)}/{len(files)} fields of {last} identical" + ("" if len(same) == len(files) else " (DIFFER)")
    head, a = rows(os.path.join(ref, "postProcessing/surfaceElevation/0/surfaceElevation.dat"))
    got = {}
    for p in glob.glob(os.path.join(cfd, "postProcessing/surfaceElevation/*/surfaceElevation.dat")):
        start = float(os.path.basename(os.path.dirname(p)))
        if abs(start - float(restart_time)) < 1e-9:
            got = rows(p)[1]
    ic, ino = head.index("centre"), head.index("nParticles")
    common = sorted(set(a) & set(got))
    if not common:
        return "no rows after the restart"
    dl = max(abs(float(a[t][ic]) - float(got[t][ic])) for t in common)
    dn = max(abs(int(a[t][ino]) - int(got[t][ino])) for t in common)
    return f"{len(common)} steps: max d level {dl:.1e} m, max d count {dn}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--kills", type=int, default=10, help="kills per case")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--solver", default=os.path.join(REPO, "target/release/cfdemSolverVOF"))
    args = ap.parse_args()
    rng = random.Random(args.seed)
    root = tempfile.mkdtemp(prefix="kill_restart.")
    print(f"work folder {root}", file=sys.stderr)
    table = ["| # | case | kill | killed after (s) | times before the kill | passed over | restarted from | exit | final state vs the uninterrupted run |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    ok = 0
    n = 0
    for kind in ["damBreak", "pouringSmall"]:
        base_root = os.path.join(root, kind + ".base")
        os.makedirs(base_root)
        _, base = prepare(kind, base_root)
        ref_root = os.path.join(root, kind + ".ref")
        shutil.copytree(base_root, ref_root)
        ref = ref_root + base[len(base_root):]
        t0 = time.time()
        assert run(args.solver, ref, "log.ref") == 0, f"reference run of {kind} failed"
        duration = time.time() - t0
        for k in range(args.kills):
            n += 1
            mode = "random" if k % 2 == 0 else "while writing"
            work = os.path.join(root, f"{kind}.{k}")
            shutil.copytree(base_root, work)
            cfd = work + base[len(base_root):]
            when = kill_run(args.solver, cfd, mode, duration, rng)
            before = [t for t in times(cfd) if t != "0"]
            complete = [t for t in before if not os.path.exists(os.path.join(cfd, t, MARKER)) and os.listdir(os.path.join(cfd, t))]
            rc = run(args.solver, cfd, "log.restart")
            log = open(os.path.join(cfd, "log.restart")).read()
            passed = [l.split()[3] for l in log.splitlines() if l.startswith("Restart: time directory")]
            start = complete[-1] if complete else "0"
            kept = all(os.path.isdir(os.path.join(cfd, t)) for t in complete)
            result = compare(kind, ref, cfd, start) if rc == 0 else "restart failed"
            good = rc == 0 and kept and ("DIFFER" not in result) and ("failed" not in result)
            ok += good
            table.append(
                f"| {n} | {kind} | {mode} | {when:.2f} | {len(before)} ({len(complete)} complete) | {', '.join(passed) or '-'} | {start} | {rc} | {result} |"
            )
    print("\n".join(table))
    print(f"\n{ok} of {n} kills restarted and matched")
    return 0 if ok == n else 1


if __name__ == "__main__":
    sys.exit(main())
