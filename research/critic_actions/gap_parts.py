"""Where a policy's closed-loop expert gap lies: the mean of (action - expert label) and of
its size, forward and lateral, over every step of an evaluation's trajectories.

    /usr/bin/python3 research/critic_actions/gap_parts.py EVAL_DIR/random/trajectories
"""
import json
import pathlib
import sys

import numpy as np

root = pathlib.Path(sys.argv[1])
print("| policy | steps | gap | forward bias | forward size | lateral bias | lateral size |")
print("| --- | --- | --- | --- | --- | --- | --- |")
for folder in sorted(p for p in root.iterdir() if p.is_dir()):
    d = []
    for f in folder.rglob("*.json"):
        for s in json.load(open(f))["steps"]:
            if "action" in s and "expert_action" in s:
                d.append(np.subtract(s["action"], s["expert_action"]))
    if not d:
        continue
    d = np.array(d)
    print(f"| {folder.name} | {len(d)} | {np.linalg.norm(d, axis=1).mean():.4f} | {d[:, 0].mean():+.4f} | "
          f"{np.abs(d[:, 0]).mean():.4f} | {d[:, 1].mean():+.4f} | {np.abs(d[:, 1]).mean():.4f} |")
