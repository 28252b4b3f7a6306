#!/usr/bin/env python3
"""Chooses the accuracy-only parameter defaults on the TRAINING scenes.

Reads the results.csv of `strandlab experiment experiments/configs/training.json` (the
training scenes: small, small-backlit, training-long; never the evaluation suite) and, for
every (method, parameter) swept there, the value with the lowest per-vertex transmittance
MAE against exact visibility, averaged over the training scenes (each scene weighs the
same). These parameters change accuracy, not cost (a bias, an offset, a layer spacing), so
the error alone decides; cost knobs are swept in the evaluation instead.
Writes a Markdown table to stdout.
Usage: choose_defaults.py RESULTS_DIR
"""
import csv
import pathlib
import sys
from collections import defaultdict


def parse_params(s):
    if s == "default":
        return {}
    out = {}
    for kv in s.split(" "):
        k, _, v = kv.partition("=")
        out[k] = v
    return out


def main(folder):
    path = pathlib.Path(folder) / "results.csv"
    if not path.exists():
        sys.exit(f"{path}: not found (run strandlab experiment experiments/configs/training.json)")
    rows = list(csv.DictReader(open(path)))
    if not rows:
        sys.exit(f"{path}: no rows")
    for col in ("scene", "method", "params", "t_mae", "t_bias"):
        if col not in rows[0]:
            sys.exit(f"{path}: missing column '{col}'")
    scenes = sorted({r["scene"] for r in rows})
    # A sweep block of the config is the set of rows of one method that name the same
    # parameters; its swept parameter is the one whose value varies inside it (the others
    # are held: rays, or a value chosen in an earlier step of the search).
    blocks = defaultdict(list)
    for i, r in enumerate(rows):
        p = parse_params(r["params"])
        try:
            mae, bias = float(r["t_mae"]), float(r["t_bias"])
        except ValueError:
            sys.exit(f"{path}: row {i + 2}: t_mae/t_bias is not a number")
        blocks[(r["method"], tuple(sorted(p)))].append((p, r["scene"], mae, bias))
    # (method, swept parameter, held values) -> value -> scene -> (t_mae, t_bias)
    groups = defaultdict(lambda: defaultdict(dict))
    for (method, keys), members in blocks.items():
        for k in keys:
            if len({p[k] for p, _, _, _ in members}) < 2:
                continue
            for p, scene, mae, bias in members:
                held = " ".join(f"{h}={p[h]}" for h in keys if h != k)
                groups[(method, k, held)][p[k]][scene] = (mae, bias)
    print(f"Training scenes: {', '.join(scenes)} (device: {rows[0].get('device', '?')}).\n")
    print("| method | parameter | held | value | mean transmittance MAE | mean bias | per scene MAE | chosen |")
    print("|---|---|---|---|---|---|---|---|")
    for (method, key, held), values in sorted(groups.items()):
        complete = {v: s for v, s in values.items() if len(s) == len(scenes)}
        if not complete:
            continue
        mean = {v: sum(m for m, _ in s.values()) / len(s) for v, s in complete.items()}
        best = min(mean, key=mean.get)
        for v in sorted(complete, key=float):
            s = complete[v]
            per = ", ".join(f"{sc} {s[sc][0]:.4f}" for sc in scenes)
            b = sum(x for _, x in s.values()) / len(s)
            print(f"| {method} | {key} | {held} | {v} | {mean[v]:.4f} | {b:+.4f} | {per} | {'**yes**' if v == best else ''} |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/training/search")
