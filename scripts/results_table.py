#!/usr/bin/env python3
"""Prints the results tables (README, docs/results.md) from an evaluation folder or a pipeline run.

usage: scripts/results_table.py [--compact] RUN_OR_EVAL_DIR
Per scenario and policy: the min-dist and travel-time ratios over the reference (BC; the
paper's Fig. 7), success, collisions, min-dist and travel time, on the test seeds and on
the randomized seeds. --compact prints one row per scenario, the policies side by side.
A pipeline run's folder (with eval/) or an evaluation's own folder (with summary.json)
both work.
"""
import json
import os
import sys


def fmt(v, digits=3):
    return "–" if v is None else f"{v:.{digits}f}"


def obstacle_rate(x):
    return x["rates"].get("obstacle_collision", 0.0)  # summaries before obstacles have none


def any_obstacle_collision(s):
    return any(obstacle_rate(x) > 0 for sc in s["results"].values() for x in sc.values())


def long_table(s):
    r, ref = s["results"], s["reference_policy"]
    obstacles = any_obstacle_collision(s)
    rows = ["| scenario | policy | min-dist ratio | travel-time ratio | success | collision |"
            + (" obstacle collision |" if obstacles else "") + " min-dist m | travel time s |",
            "| --- | --- | --- | --- | --- | --- |" + (" --- |" if obstacles else "") + " --- | --- |"]
    for sc in s["scenarios"]:
        for p in s["policies"]:
            x = r[sc].get(p)
            if x is None:
                continue
            m = x["metrics"]
            rows.append(f"| {sc if p == ref else ''} | {p} | {fmt(x['ratios'].get('min_dist'))} | "
                        f"{fmt(x['ratios'].get('travel_time'))} | {x['rates']['success']:.2f} | "
                        f"{x['rates']['collision']:.2f} | " + (f"{obstacle_rate(x):.2f} | " if obstacles else "") +
                        f"{fmt(m['min_dist_m'].get('mean'))} | {fmt(m['travel_time_s'].get('mean'), 2)} |")
    return rows


def compact_table(s):
    r, ref = s["results"], s["reference_policy"]
    others = [p for p in s["policies"] if p != ref]
    ratio_heads = " / ".join(p for p in others)
    all_heads = " / ".join(s["policies"])
    obstacles = any_obstacle_collision(s)
    rows = [f"| scenario | min-dist ratio: {ratio_heads} | travel-time ratio: {ratio_heads} | "
            f"success: {all_heads} | collision: {all_heads} |" + (f" obstacle collision: {all_heads} |" if obstacles else ""),
            "| --- | --- | --- | --- | --- |" + (" --- |" if obstacles else "")]
    for sc in s["scenarios"]:
        x = r[sc]
        ratio = lambda k: " / ".join(fmt(x[p]["ratios"].get(k), 2) for p in others)
        rate = lambda k: " / ".join(f"{x[p]['rates'].get(k, 0.0):.2f}" for p in s["policies"])
        rows.append(f"| {sc} | {ratio('min_dist')} | {ratio('travel_time')} | {rate('success')} | {rate('collision')} |"
                    + (f" {rate('obstacle_collision')} |" if obstacles else ""))
    return rows


args = [a for a in sys.argv[1:] if a != "--compact"]
table = compact_table if "--compact" in sys.argv else long_table
folder = args[0]
if os.path.exists(f"{folder}/eval/summary.json"):
    folder = f"{folder}/eval"
for path, title in [(f"{folder}/summary.json", "test seeds (10 per scenario)"),
                    (f"{folder}/random/summary.json", "randomized seeds")]:
    if os.path.exists(path):
        print("\n".join([f"**{title}**", ""] + table(json.load(open(path)))) + "\n")
