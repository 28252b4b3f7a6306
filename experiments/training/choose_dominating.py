#!/usr/bin/env python3
"""Issue 10 item 6: picks, on the TRAINING scenes only, the baked-sh configuration to hold
against the shipped one (order 2, 16 rays, miss bias 6, no window, no saturation) on hero, and
writes the hero experiment config with both.

The candidates are the order-2 SH rows of the training sweep: the shipped lookup shader and
coefficient count, so the same runtime cost (rays, miss_bias and saturate change the bake
only). A candidate must dominate the shipped row on EVERY training scene, on both errors
against exact visibility: the per-vertex transmittance MAE (t_mae) and the image relMSE
(relmse_vis), each no higher. Among those, the lowest mean t_mae (each scene weighs the same)
is chosen. (Until 2026-12-23 the rule was the lowest mean t_mae alone: it chose 32 rays,
which lowered hero's MAE and raised its relMSE, results/baked-dominating/README.md.)

    choose_dominating.py TRAINING_RESULTS_CSV OUT_CONFIG_JSON
"""
import csv
import json
import sys
from collections import defaultdict

SHIPPED = {"rays": "16", "order": "2", "miss_bias": "6", "saturate": "0", "window": "none", "basis": "sh"}
DEFAULTS = {"miss_bias": "6", "saturate": "0", "window": "none", "basis": "sh"}


def params(p):
    d = dict(DEFAULTS)
    d.update(kv.split("=", 1) for kv in p.split())
    # 6 and 6.0 are one value.
    for k in ("miss_bias", "saturate"):
        d[k] = f"{float(d[k]):g}"
    return d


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
            per[r["params"]][r["scene"]] = (float(r["t_mae"]), float(r["relmse_vis"]))
        except (KeyError, ValueError):
            sys.exit(f"{path}: row without a numeric t_mae and relmse_vis: {r}")
    scenes = sorted({s for v in per.values() for s in v})
    full = {p: v for p, v in per.items() if len(v) == len(scenes)}
    order2 = {p: v for p, v in full.items() if params(p)["order"] == "2" and params(p)["basis"] == "sh"}
    shipped = [p for p in order2 if all(params(p)[k] == SHIPPED[k] for k in SHIPPED)]
    if not shipped:
        sys.exit(f"{path}: no shipped row (order 2, 16 rays, miss bias 6) measured on every scene {scenes}")
    ship = order2[shipped[0]]
    mean = lambda v: sum(x[0] for x in v.values()) / len(v)
    dominates = lambda v: all(v[s][0] <= ship[s][0] and v[s][1] <= ship[s][1] for s in scenes) and v != ship
    print(f"training scenes: {', '.join(scenes)}; per scene t_mae / relmse_vis; D: dominates the shipped row on all")
    for p in sorted(order2, key=lambda p: mean(order2[p])):
        v = order2[p]
        cells = "  ".join(f"{v[s][0]:.4f}/{v[s][1]:.5f}" for s in scenes)
        tag = "  (shipped)" if p in shipped else ("  D" if dominates(v) else "")
        print(f"  {p:46s} {cells}  mean {mean(v):.4f}{tag}")
    cands = [p for p in order2 if p not in shipped and dominates(order2[p])]
    if not cands:
        sys.exit("no order-2 configuration dominates the shipped one on every training scene")
    best = min(cands, key=lambda p: mean(order2[p]))
    print(f"chosen: {best} (mean t_mae {mean(order2[best]):.4f} against the shipped {mean(ship):.4f})")
    bp = params(best)
    sweep = {"rays": [int(bp["rays"])], "order": [2], "miss_bias": [float(bp["miss_bias"])],
             "saturate": [float(bp["saturate"])]}
    if bp["window"] != "none":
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
