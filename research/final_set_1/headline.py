#!/usr/bin/python3
"""The README's headline table: one row per scenario from the main evaluation (reference
BC) and, where given, the critic evaluation (reference gail_socnav).

usage: research/final_set_1/headline.py MAIN_EVAL_DIR [CRITIC_EVAL_DIR]
"""
import json
import sys

from tables import paired


def rate(x, key):
    spread = x.get("training_seeds")
    return spread[key]["mean"] if spread else x["rates"][key]


def main():
    main_s = json.load(open(f"{sys.argv[1]}/summary.json"))
    critic_s = json.load(open(f"{sys.argv[2]}/summary.json")) if len(sys.argv) > 2 else None
    head = ("| scenario | success bc / gail_socnav / gail_paper / expert | collisions gail_socnav "
            "| d min-dist gail_socnav - bc, m | d min-dist gail_socnav last - bc, m | travel-time ratio gail_socnav / bc "
            "| d min-dist gail_paper - bc, m |")
    if critic_s:
        head += " d min-dist gail_socnav - no_critic, m |"
    print(head)
    print("|" + " --- |" * (head.count("|") - 1))
    for sc in main_s["scenarios"]:
        r = main_s["results"][sc]
        succ = " / ".join(f"{rate(r[m], 'success'):.2f}" for m in ("bc", "gail_socnav", "gail_paper", "expert"))
        row = (f"| {sc} | {succ} | {rate(r['gail_socnav'], 'collision'):.2f} "
               f"| {paired(r['gail_socnav']['paired']['min_dist_m'], 3)} "
               f"| {paired(r['gail_socnav_last']['paired']['min_dist_m'], 3)} "
               f"| {r['gail_socnav']['ratios']['travel_time']:.3f} "
               f"| {paired(r['gail_paper']['paired']['min_dist_m'], 3)} |")
        if critic_s:
            c = critic_s["results"][sc]["no_critic"]["paired"]["min_dist_m"]
            flipped = {k: (-v if k in ("mean", "min", "max") else v) for k, v in c.items()}
            if c.get("ci95_low") is not None:
                flipped["ci95_low"], flipped["ci95_high"] = -c["ci95_high"], -c["ci95_low"]
            row += f" {paired(flipped, 3)} |"
        print(row)


if __name__ == "__main__":
    main()
