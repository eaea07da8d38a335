#!/usr/bin/env python3
"""The tuning score of the policies in an evaluation of the tuning variants.

usage: bench/tuning/score.py EVAL_DIR
Reads EVAL_DIR/random/summary.json (randomized seeds of bench/tuning/scenarios) and prints,
per policy, the mean over scenarios of success, collision, the min-dist and travel-time
ratios over the first policy (BC in evaluate.sh), how many scenarios meet the targets, and
a tuning score simpler than train-gail's best.pt score (src/gail/config.cpp):
success - collision + 0.2 (min-dist ratio - 1) - 0.2 (travel-time ratio - 1).
"""
import json
import math
import sys


def main():
    folder = sys.argv[1]
    s = json.load(open(f"{folder}/random/summary.json"))
    r = s["results"]
    policies = s["policies"] if "policies" in s else list(next(iter(r.values())).keys())
    print(f"| policy | success | collision | min-dist ratio | travel-time ratio | score | ratios > 1 (min-dist) | travel <= 1.05 |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for p in policies:
        succ, coll, md, tt, md_up, tt_ok = [], [], [], [], 0, 0
        for sc in s["scenarios"]:
            x = r[sc][p]
            succ.append(x["rates"]["success"])
            coll.append(x["rates"]["collision"])
            m, t = x["ratios"].get("min_dist"), x["ratios"].get("travel_time")
            if m is not None and math.isfinite(m):
                md.append(m)
                md_up += m > 1
            if t is not None and math.isfinite(t):
                tt.append(t)
                tt_ok += t <= 1.05
        mean = lambda v: sum(v) / len(v) if v else float("nan")
        score = mean(succ) - mean(coll) + 0.2 * (mean(md) - 1) - 0.2 * (mean(tt) - 1)
        print(f"| {p} | {mean(succ):.3f} | {mean(coll):.3f} | {mean(md):.3f} | {mean(tt):.3f} | {score:.4f} | "
              f"{md_up}/{len(s['scenarios'])} | {tt_ok}/{len(s['scenarios'])} |")


main()
