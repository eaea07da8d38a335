"""A policy's open-loop expert gap: the mean distance between its action and the expert's
label on a data set's held-out robot-perspective pairs, per scenario, to set beside the
closed-loop expert gap of `socnav evaluate` (the same distance in the policy's own states).

    PYTHONPATH=build/python /usr/bin/python3 research/critic_actions/open_loop_gap.py DATA.h5 CHECKPOINT...
"""
import sys

import h5py
import numpy as np
import socnav

data = h5py.File(sys.argv[1], "r")
split, perspective, scenario = data["split"][:], data["perspective"][:], data["scenario"][:]
names = [n.decode() if isinstance(n, bytes) else str(n) for n in data.attrs.get("scenario_names", [])]
rows = np.nonzero((split == 1) & (perspective == 0))[0]
depth, force, label = data["depth"][rows], data["desired_force"][rows], data["action"][rows]
print(f"{sys.argv[1]}: {len(rows)} held-out robot pairs")
for path in sys.argv[2:]:
    policy = socnav.load_policy(path)
    action = np.concatenate([policy.act(depth[i:i + 256], force[i:i + 256]) for i in range(0, len(rows), 256)])
    gap = np.linalg.norm(action - label, axis=1)
    per = {names[s] if s < len(names) else str(s): gap[scenario[rows] == s].mean() for s in np.unique(scenario[rows])}
    print(path, f"mean {gap.mean():.4f}", " ".join(f"{k} {v:.4f}" for k, v in per.items()))
