#!/usr/bin/env python3
"""Frame time against segments drawn and against resolution (issue 9 item 8), from the render
JSONs that experiments/device/scaling.sh writes (cap-<N>.json: the lod effect's global cap;
res-<W>x<H>.json: the resolution).

Usage: plot_scaling.py SCALING_DIR [--out PNG]     (default PNG: SCALING_DIR/scaling.png)

For each sweep it fits time = a * x^b by least squares on log time against log x, for the
measured frame (gpu_frame_ms) and for the raster pass, draws both on log-log axes with the
fitted lines, and prints a markdown table with the exponents. x is the segments drawn (the
JSON's `segments`) or the pixel count. A sweep needs at least two renders.
"""
import argparse
import json
import math
import pathlib
import sys


def die(msg):
    sys.exit(f"plot_scaling.py: {msg}")


def load(path):
    try:
        j = json.loads(path.read_text())
        passes = {p["name"]: float(p["ms"]) for p in j["passes"]}
        w, h = j["scene_json"]["resolution"]
        return {"file": path.name, "device": j["device"], "segments": int(j["segments"]), "pixels": int(w) * int(h),
                "resolution": f"{w}x{h}", "frame_ms": float(j["gpu_frame_ms"]), "raster_ms": passes.get("raster", math.nan)}
    except (OSError, ValueError, KeyError, TypeError) as e:
        die(f"{path}: not a render JSON with segments, passes and gpu_frame_ms ({e})")


def fit(xs, ys):
    """Exponent b and factor a of y = a x^b (least squares in log-log)."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0 and math.isfinite(y)]
    if len(pts) < 2:
        return math.nan, math.nan
    n = len(pts)
    mx = sum(p[0] for p in pts) / n
    my = sum(p[1] for p in pts) / n
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0:
        return math.nan, math.nan
    b = sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx
    return b, math.exp(my - b * mx)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", type=pathlib.Path)
    ap.add_argument("--out", type=pathlib.Path)
    a = ap.parse_args()
    if not a.dir.is_dir():
        die(f"{a.dir}: no such folder")
    sweeps = {
        "segments": ("segments drawn", "segments",
                     sorted((load(p) for p in a.dir.glob("cap-*.json")), key=lambda r: r["segments"])),
        "resolution": ("pixels", "pixels", sorted((load(p) for p in a.dir.glob("res-*.json")), key=lambda r: r["pixels"])),
    }
    sweeps = {k: v for k, v in sweeps.items() if len(v[2]) >= 2}
    if not sweeps:
        die(f"{a.dir}: needs at least two cap-*.json or two res-*.json render JSONs")
    devices = sorted({r["device"] for v in sweeps.values() for r in v[2]})
    if len(devices) > 1:
        die(f"{a.dir}: renders from different devices ({', '.join(devices)}); compare one device only")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(sweeps), figsize=(5.2 * len(sweeps), 4.0), squeeze=False)
    print(f"| sweep | x | frame ms | raster ms |  ({devices[0]})")
    print("|---|---:|---:|---:|")
    for ax, (name, (label, key, rows)) in zip(axes[0], sweeps.items()):
        xs = [r[key] for r in rows]
        exponents = {}
        for series, style in (("frame_ms", "o-"), ("raster_ms", "s--")):
            ys = [r[series] for r in rows]
            b, f = fit(xs, ys)
            ax.plot(xs, ys, style, label=f"{series.replace('_ms', '')} (exponent {b:.2f})")
            if math.isfinite(b):
                lo, hi = min(xs), max(xs)
                ax.plot([lo, hi], [f * lo ** b, f * hi ** b], ":", color="gray", linewidth=1)
            exponents[series] = b
        for r in rows:
            x = f"{r['segments']:,}" if key == "segments" else r["resolution"]
            print(f"| {name} | {x} | {r['frame_ms']:.3f} | {r['raster_ms']:.3f} |")
        print(f"| {name} | fitted exponent | {exponents['frame_ms']:.2f} | {exponents['raster_ms']:.2f} |")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(label)
        ax.set_ylabel("GPU ms (median)")
        ax.set_title(f"hero: time vs {name}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(devices[0], fontsize=9)
    fig.tight_layout()
    out = a.out or a.dir / "scaling.png"
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
