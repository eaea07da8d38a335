"""Per-variant expert gap and min-dist of every policy in an evaluation's summary.json
(the randomized seeds: EVAL_DIR/random/summary.json), as a Markdown table."""
import json
import sys

summary = json.load(open(sys.argv[1] + "/random/summary.json"))
results = summary["results"]
scenarios = list(results)
policies = list(results[scenarios[0]])
print("| policy | " + " | ".join(f"{s} gap / md" for s in scenarios) + " | mean gap |")
print("| --- |" + " --- |" * (len(scenarios) + 1))
for p in policies:
    cells, gaps = [], []
    for s in scenarios:
        m = results[s][p]["metrics"]
        gap = m.get("expert_gap", {}).get("mean", float("nan"))
        gaps.append(gap)
        cells.append(f"{gap:.4f} / {m['min_dist_m']['mean']:.3f}")
    print(f"| {p} | " + " | ".join(cells) + f" | {sum(gaps) / len(gaps):.4f} |")
