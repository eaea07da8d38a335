#!/usr/bin/python3
"""Per real-crowd scene and mode: success, robot-caused collision rate, min-dist (m) and
travel time (s) of each policy (a method: the mean over its training seeds' checkpoints),
and the pedestrian-caused collision rate beside it.

usage: research/real_crowds/table.py EVAL_DIR [POLICY ...]
"""
import sys

sys.path.insert(0, __file__.rsplit("/", 2)[0] + "/baselines_final")
import json  # noqa: E402

from table import value  # noqa: E402


def main():
    s = json.load(open(f"{sys.argv[1]}/summary.json"))
    policies = sys.argv[2:] or ["expert", "orca", "dwa", "bc", "gail_socnav", "gail_quick", "straight"]
    print("cells: success / robot-caused collisions (pedestrian-caused), min-dist, travel time\n")
    print("| scenario | " + " | ".join(policies) + " |")
    print("|" + " --- |" * (len(policies) + 1))
    for sc in s["scenarios"]:
        cells = []
        for p in policies:
            v = {k: value(s["results"], sc, p, k) for k in
                 ("success", "robot_caused_collisions", "pedestrian_caused_collisions", "min_dist_m", "travel_time_s")}
            t = "–" if v["travel_time_s"] is None else f"{v['travel_time_s']:.1f} s"
            cells.append(f"{v['success']:.2f} / {v['robot_caused_collisions']:.2f} "
                         f"({v['pedestrian_caused_collisions']:.2f}), {v['min_dist_m']:.2f} m, {t}")
        print(f"| {sc} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
