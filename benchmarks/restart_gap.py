#!/usr/bin/env python3
"""The restart gap of interFoam and of cfdemSolverVOF on the upstream dam break (issue 11).

    benchmarks/restart_gap.py [--solver PATH] [--restart 0.5] [--end 1]

Each solver runs the dam break (writePrecision 17, writes every 0.05 s) to --end without
interruption, and again from --restart (startFrom latestTime after the later times are
removed) to --end; printed per solver: whether the final alpha.water is byte for byte the
uninterrupted one, and mean and max |d alpha| over the cells.
"""

import argparse
import os
import re
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import kill_restart as kr  # noqa: E402


def internal_field(path):
    text = open(path).read()
    m = re.search(r"internalField\s+nonuniform\s+List<scalar>\s*(\d+)\s*\(", text)
    n = int(m.group(1))
    return [float(v) for v in text[m.end():].split()[:n]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--solver", default=os.path.join(kr.REPO, "target/release/cfdemSolverVOF"))
    ap.add_argument("--restart", default="0.5")
    ap.add_argument("--end", default="1")
    args = ap.parse_args()
    root = tempfile.mkdtemp(prefix="restart_gap.")
    print("| solver | restart | end | alpha.water identical | mean abs d alpha | max abs d alpha |")
    print("| --- | --- | --- | --- | --- | --- |")
    for name, exe in [("interFoam", "interFoam"), ("cfdemSolverVOF", args.solver)]:
        work = os.path.join(root, name)
        os.makedirs(work)
        _, full = kr.prepare("damBreak", work)
        kr.set_entry(os.path.join(full, "system/controlDict"), "endTime", args.end)
        kr.set_entry(os.path.join(full, "system/controlDict"), "application", name)
        again = full + ".restart"
        assert kr.run(exe, full, "log.full") == 0
        shutil.copytree(full, again)
        for t in kr.times(again):
            if float(t) > float(args.restart) + 1e-9:
                shutil.rmtree(os.path.join(again, t))
        assert kr.run(exe, again, "log.restart") == 0
        end = kr.times(full)[-1]
        a = os.path.join(full, end, "alpha.water")
        b = os.path.join(again, end, "alpha.water")
        x, y = internal_field(a), internal_field(b)
        d = [abs(u - v) for u, v in zip(x, y)]
        same = open(a, "rb").read() == open(b, "rb").read()
        print(f"| {name} | {args.restart} | {end} | {'yes' if same else 'no'} | {sum(d) / len(d):.1e} | {max(d):.1e} |")


if __name__ == "__main__":
    main()
