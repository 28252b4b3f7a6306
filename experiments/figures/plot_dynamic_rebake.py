#!/usr/bin/env python3
"""Figure and table of baked-sh's dynamic re-bake (`strandlab baked-motion --rebake-budget N`),
from its summary.json and SCENE.csv files only.

Usage: plot_dynamic_rebake.py RESULTS_DIR        (default: results/dynamic-rebake)

Writes RESULTS_DIR/plots/dynamic_rebake.png: per scene, the per-frame transmittance MAE against
the exact visibility of the same frame for the world-space rest bake, the rest bake that moves
with the hair (frame=strand), the GPU re-bake at each budget (starting from the strand bake),
and, when present, the CPU bake of each frame's own pose; the hair's mean displacement from
rest on a second axis. Prints a markdown table: mean MAE per series and, per budget, the
re-bake's GPU time over the lookup's (medians after the warm-up frames, summary.json).
"""
import argparse
import csv
import json
import math
import pathlib
import sys

from motion_axes import decorate_motion_axes


def die(msg):
    sys.exit(f"plot_dynamic_rebake.py: {msg}")


def number(path, line, col, v):
    try:
        x = float(v)
    except ValueError:
        die(f"{path} line {line}: column {col} = '{v}' is not a number")
    if not math.isfinite(x):
        die(f"{path} line {line}: column {col} = '{v}' is not finite")
    return x


def read_scene(folder, entry, keys):
    path = folder / entry.get("csv", "")
    if not entry.get("csv") or not path.is_file():
        die(f"{folder / 'summary.json'}: scene '{entry.get('scene')}' names the CSV '{entry.get('csv')}', "
            f"which is not in {folder}")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        die(f"{path}: no data rows")
    need = ["frame", "mean_displacement_m"] + [f"mae_{k}" for k in keys]
    missing = [c for c in need if c not in rows[0]]
    if missing:
        die(f"{path}: missing column(s) {', '.join(missing)}")
    out = {c: [] for c in need}
    for i, r in enumerate(rows, start=2):
        for c in need:
            v = r[c].strip()
            out[c].append(None if v == "" and c.startswith("mae_") else number(path, i, c, v))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder", nargs="?", default="results/dynamic-rebake")
    folder = pathlib.Path(ap.parse_args().folder)
    summary_path = folder / "summary.json"
    if not summary_path.is_file():
        die(f"{summary_path}: not found (run `strandlab baked-motion ... --rebake-budget N --out {folder}`)")
    try:
        summary = json.loads(summary_path.read_text())
    except json.JSONDecodeError as e:
        die(f"{summary_path}: not JSON ({e})")
    scenes = summary.get("scenes") or die(f"{summary_path}: no scenes")
    budgets = summary.get("rebake_budgets") or die(f"{summary_path}: no re-bake budgets (run with --rebake-budget N)")
    rebakes = [f"rebake{b}" for b in budgets]
    with_cpu = bool(summary.get("rebake"))
    keys = ["world", "strand"] + rebakes + (["rebaked"] if with_cpu else [])
    data = [(s, read_scene(folder, s, keys)) for s in scenes]

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    blues = plt.get_cmap("viridis")
    fig, axes = plt.subplots(1, len(data), figsize=(5.6 * len(data), 4.4), squeeze=False)
    for ax, (entry, d) in zip(axes[0], data):
        nv = entry.get("vertices", 0)
        styles = [("world", "rest bake, frame=world", "#d62728", "-"),
                  ("strand", "rest bake, frame=strand", "#1f77b4", "-")]
        for i, (b, key) in enumerate(zip(budgets, rebakes)):
            frac = f" ({b / nv:.1%} of the vertices)" if nv else ""
            styles.append((key, f"GPU re-bake, {b} vertices/frame{frac}", blues(0.25 + 0.6 * i / max(len(budgets) - 1, 1)), "-"))
        if with_cpu:
            styles.append(("rebaked", "CPU bake of each frame's pose", "#7f7f7f", ":"))
        for key, label, colour, style in styles:
            ys = d[f"mae_{key}"]
            ax.plot(d["frame"], [math.nan if y is None else y for y in ys], style, color=colour, label=label, lw=1.5)
        ax.set_title(f"{entry['scene']} ({', '.join(entry.get('effects', []))}), {nv} vertices", fontsize=10)
        decorate_motion_axes(ax, d, 6.5)
    device = next((s.get("device") for s in scenes if s.get("device")), "?")
    fig.suptitle(f"baked-sh dynamic re-bake: {summary.get('rays', '?')} rays, order {summary.get('order', '?')}, "
                 f"{device}", fontsize=10)
    fig.tight_layout()
    out = folder / "plots" / "dynamic_rebake.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"wrote {out}\n")

    def mean(ys):
        ys = [y for y in ys if y is not None]
        return sum(ys) / len(ys) if ys else math.nan

    head = ["scene", "world", "strand"] + [f"re-bake {b}/frame" for b in budgets] + (["CPU bake per frame"] if with_cpu else [])
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for entry, d in data:
        print("| " + " | ".join([f"`{entry['scene']}`"] + [f"{mean(d[f'mae_{k}']):.4f}" for k in keys]) + " |")
    print("\nre-bake GPU ms / lookup GPU ms (medians after the warm-up frames):\n")
    print("| scene | budget | fraction | re-bake / lookup | frames skipped |")
    print("|---|---|---|---|---|")
    for entry, _ in data:
        for key in rebakes:
            r = entry.get("rebake", {}).get(key)
            if not r:
                die(f"{summary_path}: scene '{entry['scene']}' has no timing of {key}")
            print(f"| `{entry['scene']}` | {r['budget']} | {r['budget_fraction']:.2%} | {r['ratio']:.1f}x | "
                  f"{r['frames_skipped_overflow']} |")


if __name__ == "__main__":
    main()
