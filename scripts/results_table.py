#!/usr/bin/env python3
"""Prints the README's Results table from a pipeline run's evaluation summaries.

usage: scripts/results_table.py runs/paper
Per scenario: GAIL's min-dist and travel-time ratios over BC (the paper's Fig. 7), and
the success and collision rates of the expert, BC and GAIL, on the test seeds and on the
randomized seeds.
"""
import json
import sys


def table(path, title):
    s = json.load(open(path))
    r = s["results"]
    rows = [f"**{title}**", "",
            "| scenario | min-dist GAIL/BC | travel time GAIL/BC | min-dist m: BC / GAIL / expert | "
            "success: expert / BC / GAIL | collision: expert / BC / GAIL |",
            "| --- | --- | --- | --- | --- | --- |"]
    for sc in s["scenarios"]:
        g, b, e = r[sc]["gail"], r[sc]["bc"], r[sc]["expert"]
        fmt = lambda v: "–" if v is None else f"{v:.3f}"
        md = lambda x: fmt(x["metrics"]["min_dist_m"].get("mean"))
        rows.append(
            f"| {sc} | {fmt(g['ratios'].get('min_dist'))} | {fmt(g['ratios'].get('travel_time'))} | "
            f"{md(b)} / {md(g)} / {md(e)} | "
            f"{e['rates']['success']:.2f} / {b['rates']['success']:.2f} / {g['rates']['success']:.2f} | "
            f"{e['rates']['collision']:.2f} / {b['rates']['collision']:.2f} / {g['rates']['collision']:.2f} |")
    return "\n".join(rows)


run = sys.argv[1]
print(table(f"{run}/eval/summary.json", "test seeds (10 per scenario)"))
print()
print(table(f"{run}/eval/random/summary.json", "randomized seeds"))
