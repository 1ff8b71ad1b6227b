#!/usr/bin/env python3
"""Plan every bundled problem for a few seeds and keep the plans; or compare two such sets.

A change that should not change what the planner does (a refactor, a reformat) is checked by
planning before and after it and comparing: every plan file must be the same but for the
times measured while planning (stats.*_time_s, stats.threads).

  scripts/same_plans.py plan DIR [--tangle build/tangle] [--seeds 1 2 3]
  scripts/same_plans.py compare DIR_BEFORE DIR_AFTER

`plan` runs the lazy strategy on every problem `tangle problems --json` lists and the paper
strategy on the paper's ring-card problems too (those whose class is ring_card), and writes
DIR/<problem>_<strategy>_<seed>.json (a failed plan is written as its exit code and output).
`compare` exits 1 and names each pair that differs, with the first differing field.
"""
import argparse
import json
import os
import subprocess
import sys

MEASURED = ("_time_s", "threads")


def problems(tangle):
    out = subprocess.run([tangle, "problems", "--json"], check=True, capture_output=True, text=True).stdout
    data = json.loads(out)
    for cls in data["classes"]:
        for p in cls["problems"]:
            yield cls["name"], p["name"]


def plan_all(args):
    os.makedirs(args.dir, exist_ok=True)
    for cls, name in problems(args.tangle):
        strategies = ["lazy", "paper"] if cls == "ring_card" else ["lazy"]
        for strategy in strategies:
            for seed in args.seeds:
                out = os.path.join(args.dir, f"{name}_{strategy}_{seed}.json")
                r = subprocess.run([args.tangle, "plan", f"{cls}/{name}", "--seed", str(seed), "--strategy", strategy,
                                    "-q", "-o", out], capture_output=True, text=True)
                if r.returncode != 0:
                    with open(out, "w") as f:
                        json.dump({"exit": r.returncode, "output": r.stdout + r.stderr}, f)
                print(f"{name} {strategy} {seed}: exit {r.returncode}", flush=True)


def normalized(path):
    with open(path) as f:
        plan = json.load(f)
    stats = plan.get("stats", {})
    for key in list(stats):
        if key.endswith(MEASURED):
            del stats[key]
    return plan


def first_difference(a, b, where=""):
    if type(a) is not type(b):
        return where or "/"
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{where}/{k}"
            d = first_difference(a[k], b[k], f"{where}/{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where} (length {len(a)} vs {len(b)})"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{where}[{i}]")
            if d:
                return d
        return None
    return None if a == b else where


def compare(args):
    names = sorted(set(os.listdir(args.before)) | set(os.listdir(args.after)))
    bad = 0
    for name in names:
        pa, pb = os.path.join(args.before, name), os.path.join(args.after, name)
        if not (os.path.exists(pa) and os.path.exists(pb)):
            print(f"{name}: only in one set")
            bad += 1
            continue
        d = first_difference(normalized(pa), normalized(pb))
        if d:
            print(f"{name}: differs at {d}")
            bad += 1
    print(f"{len(names) - bad} of {len(names)} plans the same")
    return 1 if bad else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("plan")
    p.add_argument("dir")
    p.add_argument("--tangle", default="build/tangle")
    p.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    c = sub.add_parser("compare")
    c.add_argument("before")
    c.add_argument("after")
    args = parser.parse_args()
    if args.command == "plan":
        plan_all(args)
        return 0
    return compare(args)


if __name__ == "__main__":
    sys.exit(main())
