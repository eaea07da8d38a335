#!/usr/bin/env python3
"""A GAIL run's held-out evaluations, one row each, from its metrics.csv.

usage: bench/tuning/held_out.py RUN_DIR [RUN_DIR ...]
"""
import csv
import sys

cols = [("W", "wasserstein"), ("AUC", "critic_auc"), ("depth", "depth_sensitivity"), ("action", "action_sensitivity"),
        ("entropy", "entropy"), ("samp.coll", "collision_rate"), ("success", "eval_success_rate"),
        ("collision", "eval_collision_rate"), ("md ratio", "eval_min_dist_ratio"), ("tt ratio", "eval_travel_time_ratio"),
        ("score", "eval_score")]
for run in sys.argv[1:]:
    print(f"== {run}")
    print("iter " + " ".join(f"{c[0]:>9}" for c in cols))
    for r in csv.DictReader(open(f"{run}/metrics.csv")):
        if not r["eval_score"]:
            continue
        print(f"{r['iteration']:>4} " + " ".join(f"{float(r[k]):9.3f}" if r.get(k) else f"{'-':>9}" for _, k in cols))
