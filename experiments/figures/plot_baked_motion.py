#!/usr/bin/env python3
"""Figures of `strandlab baked-motion` (baked-sh under skinning and simulation), from its
summary.json and SCENE.csv files only.

Usage: plot_baked_motion.py RESULTS_DIR        (default: results/baked-motion)

Writes RESULTS_DIR/plots/baked_motion.png: per scene, the per-frame transmittance MAE against
the exact visibility of the same frame for each rest bake (world, strand = root + transport,
root alone) and for the bake of each frame's own pose (rebaked: what a bake redone every
frame would reach), with the hair's mean displacement from rest on a second axis. Prints each
scene's mean over the frames. A series that is another on a scene (root is world without
skinning) is drawn once, under the first name (summary.json: same_as).
"""
import argparse
import csv
import json
import math
import pathlib
import sys

from motion_axes import decorate_motion_axes

SERIES = [  # csv suffix, label, colour, line style
    ("world", "rest bake, frame=world", "#d62728", "-"),
    ("strand", "rest bake, frame=strand", "#1f77b4", "-"),
    ("root", "rest bake, frame=root", "#2ca02c", "--"),
    ("rebaked", "bake of each frame's pose", "#7f7f7f", ":"),
]
# summary.json frame_flags (baked_sh_frame_description) -> what the frame is on that scene.
FLAGS = {"strand (root)": "skinned root", "strand (transport)": "transport",
         "strand (root + transport)": "skinned root + transport"}
REQUIRED = ["frame", "mean_displacement_m"] + [f"mae_{s}" for s, *_ in SERIES]


def die(msg):
    sys.exit(f"plot_baked_motion.py: {msg}")


def read_scene(folder, entry):
    path = folder / entry.get("csv", "")
    if not entry.get("csv") or not path.is_file():
        die(f"{folder / 'summary.json'}: scene '{entry.get('scene')}' names the CSV '{entry.get('csv')}', "
            f"which is not in {folder}")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        die(f"{path}: no data rows")
    missing = [c for c in REQUIRED if c not in rows[0]]
    if missing:
        die(f"{path}: missing column(s) {', '.join(missing)}")
    out = {c: [] for c in REQUIRED}
    for i, r in enumerate(rows, start=2):
        for c in REQUIRED:
            v = r[c].strip()
            if v == "" and c.startswith("mae_"):
                out[c].append(None)  # a series not run (same as another, or --no-rebake)
                continue
            try:
                x = float(v)
            except ValueError:
                die(f"{path} line {i}: column {c} = '{v}' is not a number")
            if not math.isfinite(x):
                die(f"{path} line {i}: column {c} = '{v}' is not finite")
            out[c].append(x)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder", nargs="?", default="results/baked-motion")
    folder = pathlib.Path(ap.parse_args().folder)
    summary_path = folder / "summary.json"
    if not summary_path.is_file():
        die(f"{summary_path}: not found (run `strandlab baked-motion ... --out {folder}`)")
    try:
        summary = json.loads(summary_path.read_text())
    except json.JSONDecodeError as e:
        die(f"{summary_path}: not JSON ({e})")
    scenes = summary.get("scenes") or die(f"{summary_path}: no scenes")
    data = [(s, read_scene(folder, s)) for s in scenes]

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(data), figsize=(5.2 * len(data), 4.2), squeeze=False)
    for ax, (entry, d) in zip(axes[0], data):
        same = entry.get("same_as", {})
        for key, label, colour, style in SERIES:
            ys = d[f"mae_{key}"]
            if all(y is None for y in ys):
                continue
            if key in same:
                continue
            flags = FLAGS.get(entry.get("frame_flags", {}).get(key, ""))
            if flags:
                label += f": {flags}"
            also = [k for k, v in same.items() if v == key]
            if also:
                label += f" (= {', '.join(also)})"
            ax.plot(d["frame"], [math.nan if y is None else y for y in ys], style, color=colour, label=label, lw=1.6)
        ax.set_title(f"{entry['scene']} ({', '.join(entry.get('effects', []))})", fontsize=10)
        decorate_motion_axes(ax, d, 7)
    device = next((s.get("device") for s in scenes if s.get("device")), "?")
    fig.suptitle(f"baked-sh under motion: {summary.get('rays', '?')} rays, order {summary.get('order', '?')}, "
                 f"{device}", fontsize=10)
    fig.tight_layout()
    out = folder / "plots" / "baked_motion.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")
    for entry, d in data:
        means = []
        for key, *_ in SERIES:
            ys = [y for y in d[f"mae_{key}"] if y is not None]
            if ys and key not in entry.get("same_as", {}):
                means.append(f"{key} {sum(ys) / len(ys):.4f}")
        print(f"{entry['scene']}: mean MAE over {len(d['frame'])} frames: " + ", ".join(means))


if __name__ == "__main__":
    main()
