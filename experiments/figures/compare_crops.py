#!/usr/bin/env python3
"""Side by side crops of an experiment's configurations: the exact-visibility reference, then
each row of the results CSV (its `image`), and under each its error heatmap (`heatmap`, the
experiment's common scale), every crop scaled to WIDTH pixels, one JPEG.

Usage: compare_crops.py RESULTS_DIR OUT.jpg [--csv FILE] [--width 256] [--scene LABEL]

RESULTS_DIR holds the experiment's manifest.json and images/ (the crops the runner wrote; they
are not committed); --csv defaults to RESULTS_DIR/results.csv. Titles are the rows' params
(a `file=...` parameter left out).
"""
import argparse
import csv
import json
import sys
from pathlib import Path

from PIL import Image, ImageDraw


def die(msg):
    sys.exit(f"compare_crops.py: {msg}")


def load(path, what):
    try:
        return Image.open(path).convert("RGB")
    except OSError as e:
        die(f"{path}: cannot read the {what} ({e})")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results")
    ap.add_argument("out")
    ap.add_argument("--csv")
    ap.add_argument("--width", type=int, default=256)
    ap.add_argument("--scene")
    a = ap.parse_args()
    root = Path(a.results)
    try:
        manifest = json.load(open(root / "manifest.json"))
    except (OSError, ValueError) as e:
        die(f"{root / 'manifest.json'}: {e}")
    scenes = manifest.get("scenes", [])
    scene = next((s for s in scenes if a.scene in (None, s.get("label"))), None)
    if scene is None:
        die(f"{root / 'manifest.json'}: no scene {a.scene or ''} in it")
    csv_path = Path(a.csv) if a.csv else root / "results.csv"
    try:
        rows = [r for r in csv.DictReader(open(csv_path)) if r.get("scene") == scene["label"]]
    except OSError as e:
        die(f"{csv_path}: {e}")
    if not rows:
        die(f"{csv_path}: no rows of scene '{scene['label']}'")
    images = root / "images"
    title = lambda r: " ".join(kv for kv in r["params"].split() if not kv.startswith("file=")) or r["method"]
    top = [("exact visibility", load(images / scene["reference_visibility_image"], "reference crop"))]
    top += [(f"{r['method']} {title(r)}", load(images / r["image"], "crop")) for r in rows]
    bottom = [None] + [("error", load(images / r["heatmap"], "heatmap")) for r in rows]
    w0, h0 = top[0][1].size
    tw, th, band = a.width, round(a.width * h0 / w0), 30
    out = Image.new("RGB", (tw * len(top), 2 * (th + band)), "white")
    draw = ImageDraw.Draw(out)
    for row, cells in enumerate((top, bottom)):
        for i, cell in enumerate(cells):
            if cell is None:
                continue
            label, img = cell
            x, y = i * tw, row * (th + band)
            out.paste(img.resize((tw, th), Image.LANCZOS), (x, y + band))
            # Two lines of title: long parameter lists wrap once.
            words, lines = label.split(), [""]
            for word in words:
                if len(lines[-1]) + len(word) + 1 > tw // 6 and lines[-1]:
                    lines.append("")
                lines[-1] = (lines[-1] + " " + word).strip()
            draw.text((x + 3, y + 2), "\n".join(lines[:2]), fill="black")
    out.save(a.out, quality=88)
    print(f"wrote {a.out}: {len(rows)} configurations of '{scene['label']}'")


if __name__ == "__main__":
    main()
