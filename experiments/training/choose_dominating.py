#!/usr/bin/env python3
"""Issue 10 item 6: picks, on the TRAINING scenes only, the baked-sh configuration to hold
against the shipped one (order 2, 16 rays, no window) on hero: among the order-2 rows of the
training sweep (the same lookup shader and coefficient count as the shipped method, so the
same runtime cost), the one with the lowest mean per-vertex transmittance MAE (each scene
weighs the same), and writes the hero experiment config with both.

    choose_dominating.py TRAINING_RESULTS_CSV OUT_CONFIG_JSON
"""
import csv
import json
import sys
from collections import defaultdict


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    path, out = sys.argv[1], sys.argv[2]
    try:
        rows = list(csv.DictReader(open(path)))
    except OSError as e:
        sys.exit(f"{path}: cannot read: {e}")
    per = defaultdict(dict)
    for r in rows:
        if r.get("method") != "baked-sh":
            continue
        try:
            per[r["params"]][r["scene"]] = float(r["t_mae"])
        except (KeyError, ValueError):
            sys.exit(f"{path}: row without a numeric t_mae: {r}")
    scenes = {s for v in per.values() for s in v}
    means = {p: sum(v.values()) / len(v) for p, v in per.items() if len(v) == len(scenes)}
    if not means:
        sys.exit(f"{path}: no baked-sh configuration measured on every scene")
    params = lambda p: dict(kv.split("=", 1) for kv in p.split())
    order2 = {p: m for p, m in means.items()
              if params(p).get("order") == "2" and params(p).get("basis", "sh") == "sh"}
    shipped = [p for p in order2 if params(p).get("rays") == "16" and params(p).get("window", "none") == "none"]
    best = min(order2, key=order2.get)
    print("training mean transmittance MAE (order 2):")
    for p in sorted(order2, key=order2.get):
        print(f"  {p:40s} {order2[p]:.4f}{'  <- chosen' if p == best else ''}{'  (shipped)' if p in shipped else ''}")
    if shipped and best in shipped:
        sys.exit("the shipped configuration is already the best on the training scenes: nothing to hold against it")
    bp = params(best)
    sweep = {"rays": [int(bp["rays"])], "order": [2]}
    if bp.get("window", "none") != "none":
        sweep["window"] = [bp["window"]]
    cfg = {
        "name": "baked-dominating-hero",
        "out": "../../results/baked-dominating/hero",
        "timed_frames": 15, "warmup_frames": 5, "warmup_s": 4.0, "flip": False,
        "references": {"dir": "../../results/references/full", "cache": "../../build/cache"},
        "scenes": [{"file": "../scenes/hero.json", "label": "hero"}],
        "methods": [{"name": "baked-sh", "sweep": {"rays": [16], "order": [2]}},
                    {"name": "baked-sh", "sweep": sweep}],
    }
    json.dump(cfg, open(out, "w"), indent=2)
    print(f"wrote {out}: shipped (order 2, 16 rays) and {best}")


if __name__ == "__main__":
    main()
