#!/usr/bin/env python3
"""Draws the nine-scenario GAIL recipes' trade between distance on the six and success on
the obstacle scenarios, one point per measured checkpoint.

usage: bench/tuning/tradeoff.py [RECIPES_CSV [OUT_SVG]]
Defaults: bench/tuning/obstacle_recipes.csv, docs/images/obstacle_tradeoff.svg. x is the
min-dist ratio on the tuning variants, y the mean success over pillar_corridor, doorway and
hall_boxes. The dashed lines are gail_socnav's distance (trained without obstacles: the
target) and the shipped gail_socnav_obstacles' obstacle success; a recipe meeting both
would lie above and to the right of both.
"""
import csv
import os
import sys
from xml.sax.saxutils import escape

WIDTH, HEIGHT = 760, 470
LEFT, RIGHT, TOP, BOTTOM = 70, 250, 40, 60
X_RANGE = (1.00, 1.18)
Y_RANGE = (0.40, 1.00)
COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#ff7f0e", "#17becf", "#bcbd22"]
OBSTACLE_SCENARIOS = ("pillar_corridor", "doorway", "hall_boxes")


def read_recipes(path):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    if not rows:
        sys.exit(f"{path}: no recipe rows")
    for i, row in enumerate(rows, start=1):
        try:
            row["x"] = float(row["min_dist_ratio"])
            row["y"] = sum(float(row[s]) for s in OBSTACLE_SCENARIOS) / len(OBSTACLE_SCENARIOS)
        except (KeyError, TypeError, ValueError):
            sys.exit(f"{path}: recipe row {i} ({row.get('recipe')}): min_dist_ratio and {', '.join(OBSTACLE_SCENARIOS)} must be numbers")
    return rows


def to_px(x, y):
    px = LEFT + (x - X_RANGE[0]) / (X_RANGE[1] - X_RANGE[0]) * (WIDTH - LEFT - RIGHT)
    py = HEIGHT - BOTTOM - (y - Y_RANGE[0]) / (Y_RANGE[1] - Y_RANGE[0]) * (HEIGHT - TOP - BOTTOM)
    return px, py


def text(x, y, s, size=12, anchor="start", extra=""):
    return f'<text x="{x:.1f}" y="{y:.1f}" font-size="{size}" text-anchor="{anchor}" {extra}>{escape(s)}</text>'


def axes():
    out = []
    x0, y0 = to_px(X_RANGE[0], Y_RANGE[0])
    x1, y1 = to_px(X_RANGE[1], Y_RANGE[1])
    out.append(f'<rect x="{x0}" y="{y1}" width="{x1 - x0}" height="{y0 - y1}" fill="none" stroke="#333"/>')
    for k in range(10):
        v = X_RANGE[0] + k * 0.02
        if v > X_RANGE[1] + 1e-9:
            break
        px, _ = to_px(v, Y_RANGE[0])
        out.append(f'<line x1="{px:.1f}" y1="{y0}" x2="{px:.1f}" y2="{y0 + 5}" stroke="#333"/>')
        out.append(text(px, y0 + 19, f"{v:.2f}", anchor="middle"))
    for k in range(7):
        v = Y_RANGE[0] + k * 0.1
        _, py = to_px(X_RANGE[0], v)
        out.append(f'<line x1="{x0 - 5}" y1="{py:.1f}" x2="{x0}" y2="{py:.1f}" stroke="#333"/>')
        out.append(text(x0 - 8, py + 4, f"{v:.1f}", anchor="end"))
    out.append(text((x0 + x1) / 2, HEIGHT - 18, "min-dist ratio over BC on the six tuning variants (50 seeds each)", anchor="middle"))
    out.append(text(18, (y0 + y1) / 2, "mean success, pillar / doorway / hall (50 seeds)", anchor="middle",
                    extra=f'transform="rotate(-90 18 {(y0 + y1) / 2:.1f})"'))
    return out


def reference_lines(rows):
    out = []
    target = next((r for r in rows if r["recipe"].startswith("gail_socnav (")), None)
    shipped = next((r for r in rows if r["recipe"].startswith("gail_socnav_obstacles")), None)
    if target and shipped:
        (x0, y0), (x1, y1) = to_px(target["x"], shipped["y"]), to_px(X_RANGE[1], Y_RANGE[1])
        out.append(f'<rect x="{x0:.1f}" y="{y1:.1f}" width="{x1 - x0:.1f}" height="{y0 - y1:.1f}" fill="#2ca02c" fill-opacity="0.12"/>')
    if target:
        px, _ = to_px(target["x"], 0)
        _, top = to_px(0, Y_RANGE[1])
        _, bottom = to_px(0, Y_RANGE[0])
        out.append(f'<line x1="{px:.1f}" y1="{top}" x2="{px:.1f}" y2="{bottom}" stroke="#888" stroke-dasharray="5,4"/>')
        out.append(text(px - 4, top + 14, f"without obstacles {target['x']:.3f}", size=11, anchor="end", extra='fill="#555"'))
    if shipped:
        _, py = to_px(0, shipped["y"])
        left, _ = to_px(X_RANGE[0], 0)
        right, _ = to_px(X_RANGE[1], 0)
        out.append(f'<line x1="{left}" y1="{py:.1f}" x2="{right}" y2="{py:.1f}" stroke="#888" stroke-dasharray="5,4"/>')
        out.append(text(left + 4, py - 7, f"shipped run's obstacle success {shipped['y']:.2f}", size=11, extra='fill="#555"'))
    return out


def points_and_legend(rows):
    out, families = [], []
    for r in rows:
        if r["recipe"] not in families:
            families.append(r["recipe"])
    for r in rows:
        colour = COLOURS[families.index(r["recipe"]) % len(COLOURS)]
        px, py = to_px(min(max(r["x"], X_RANGE[0]), X_RANGE[1]), min(max(r["y"], Y_RANGE[0]), Y_RANGE[1]))
        shape = (f'<circle cx="{px:.1f}" cy="{py:.1f}" r="5"' if r["seed"] == "1"
                 else f'<rect x="{px - 4.5:.1f}" y="{py - 4.5:.1f}" width="9" height="9"')
        out.append(f'{shape} fill="{colour}" fill-opacity="0.8" stroke="#222" stroke-width="0.5">'
                   f'<title>{escape(r["recipe"])}, seed {r["seed"]}, {escape(r["checkpoint"])}: '
                   f'{r["x"]:.3f}, {r["y"]:.2f}</title></{"circle" if r["seed"] == "1" else "rect"}>')
    lx = WIDTH - RIGHT + 18
    for k, name in enumerate(families):
        y = TOP + 10 + 20 * k
        out.append(f'<circle cx="{lx}" cy="{y}" r="5" fill="{COLOURS[k % len(COLOURS)]}" stroke="#222" stroke-width="0.5"/>')
        out.append(text(lx + 10, y + 4, name, size=11))
    y = TOP + 10 + 20 * len(families) + 10
    out.append(text(lx - 5, y + 4, "circle: seed 1, square: seed 2", size=11, extra='fill="#555"'))
    return out


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    src = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "obstacle_recipes.csv")
    dst = sys.argv[2] if len(sys.argv) > 2 else os.path.normpath(os.path.join(here, "..", "..", "docs", "images", "obstacle_tradeoff.svg"))
    rows = read_recipes(src)
    body = axes() + reference_lines(rows) + points_and_legend(rows)
    title = text(LEFT, 24, "Nine-scenario GAIL: distance kept on the six against obstacles learnt", size=14,
                 extra='font-weight="bold"')
    svg = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" '
           f'font-family="sans-serif"><rect width="100%" height="100%" fill="white"/>{title}'
           + "".join(body) + "</svg>\n")
    with open(dst, "w") as f:
        f.write(svg)
    print(f"{len(rows)} checkpoints -> {dst}")


if __name__ == "__main__":
    main()
