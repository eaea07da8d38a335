#!/usr/bin/python3
"""Markdown tables of an evaluation over training seeds (summary.json version 2).

usage: research/final_set_1/tables.py EVAL_DIR [METHOD ...]
Per scenario and method: success and collision rates (mean over training seeds), min-dist,
travel time and expert gap (mean +- the 95% t-interval half-width over training seeds),
the travel-time ratio over the reference, and the paired difference from the reference in
min-dist, travel time and expert gap with its 95% interval and reading (more / less /
tie). Then, per method, how many scenarios read more, less and tie.
"""
import json
import sys


def mean_ci(stat, digits):
    if stat is None or stat.get("mean") is None:
        return "–"
    half = None if stat.get("ci95_high") is None else (stat["ci95_high"] - stat["ci95_low"]) / 2
    return f"{stat['mean']:.{digits}f}" + ("" if half is None else f" ± {half:.{digits}f}")


def reading(stat):
    if stat is None or stat.get("ci95_low") is None:
        return "tie"
    return "more" if stat["ci95_low"] > 0 else "less" if stat["ci95_high"] < 0 else "tie"


def paired(stat, digits):
    if stat is None or stat.get("mean") is None:
        return "–"
    if stat.get("ci95_low") is None:
        return f"{stat['mean']:+.{digits}f} tie"
    return f"{stat['mean']:+.{digits}f} [{stat['ci95_low']:+.{digits}f}, {stat['ci95_high']:+.{digits}f}] {reading(stat)}"


def value(x, key, digits):
    spread = x.get("training_seeds")
    if spread:
        return mean_ci(spread.get(key), digits)
    m = x["metrics"].get(key)
    return "–" if m is None or m.get("mean") is None else f"{m['mean']:.{digits}f}"


def rate(x, key):
    spread = x.get("training_seeds")
    return f"{(spread[key]['mean'] if spread else x['rates'][key]):.2f}"


def main():
    folder, wanted = sys.argv[1], sys.argv[2:]
    s = json.load(open(f"{folder}/summary.json"))
    ref = s["reference_policy"]
    methods = wanted or [m for m in s["rows"] if "." not in m]
    print(f"seed set: {s.get('seed_set')}; reference: {ref}; intervals over training seeds (t, 95%)\n")
    print("| scenario | method | success | collision | min-dist m | travel time s | expert gap | travel-time ratio "
          "| d min-dist m | d travel time s | d expert gap |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    counts = {m: {"more": 0, "less": 0, "tie": 0} for m in methods}
    for sc in s["scenarios"]:
        for i, m in enumerate(methods):
            x = s["results"][sc].get(m)
            if x is None:
                continue
            p = x.get("paired") or {}
            if m != ref:
                counts[m][reading(p.get("min_dist_m"))] += 1
            ratio = x.get("ratios", {}).get("travel_time")
            print(f"| {sc if i == 0 else ''} | {m} | {rate(x, 'success')} | {rate(x, 'collision')} | "
                  f"{value(x, 'min_dist_m', 3)} | {value(x, 'travel_time_s', 2)} | {value(x, 'expert_gap', 3)} | "
                  f"{'–' if ratio is None else f'{ratio:.3f}'} | "
                  f"{'' if m == ref else paired(p.get('min_dist_m'), 3)} | "
                  f"{'' if m == ref else paired(p.get('travel_time_s'), 2)} | "
                  f"{'' if m == ref else paired(p.get('expert_gap'), 3)} |")
    print(f"\nmin-dist against {ref}, scenarios by the paired interval:")
    for m, c in counts.items():
        if m != ref:
            print(f"- {m}: more in {c['more']}, less in {c['less']}, tie in {c['tie']} of {len(s['scenarios'])}")


if __name__ == "__main__":
    main()
