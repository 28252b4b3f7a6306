#!/usr/bin/env python3
"""Figures of an accuracy-vs-time experiment, from its results.csv only.

For each scene: error against each reference versus the GPU time of the frame, one marker
per method configuration, with the Pareto front (no configuration is both faster and more
accurate) marked. Also an image grid: methods x scenes, each image beside its FLIP map.
Usage: plot_accuracy.py RESULTS_DIR
"""
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def pareto(points):
    """Indices of points (time, error) not dominated by a faster-and-better one."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], float("inf")
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def main(folder: str) -> None:
    root = pathlib.Path(folder)
    rows = list(csv.DictReader(open(root / "results.csv")))
    if not rows:
        sys.exit(f"{root / 'results.csv'}: no rows")
    (root / "plots").mkdir(exist_ok=True)
    scenes = sorted({r["scene"] for r in rows}, key=[r["scene"] for r in rows].index)
    methods = sorted({r["method"] for r in rows}, key=[r["method"] for r in rows].index)
    colors = {m: plt.cm.tab10(i % 10) for i, m in enumerate(methods)}
    for scene in scenes:
        sr = [r for r in rows if r["scene"] == scene]
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        for ax, key, title in ((axes[0], "relmse_path", "vs path-traced reference"),
                               (axes[1], "relmse_vis", "vs exact-visibility reference")):
            pts = [(float(r["frame_ms"]), float(r[key])) for r in sr]
            for r, (t, e) in zip(sr, pts):
                ax.scatter(t, e, color=colors[r["method"]], s=28, zorder=3)
            front = pareto(pts)
            fx = [pts[i][0] for i in front]
            fy = [pts[i][1] for i in front]
            ax.step(fx, fy, where="post", color="black", lw=1, alpha=0.6, zorder=2, label="Pareto front")
            ax.scatter(fx, fy, facecolors="none", edgecolors="black", s=80, zorder=4)
            ax.set_xlabel(f"frame time, ms ({sr[0]['device']})")
            ax.set_ylabel("relMSE")
            ax.set_yscale("log")
            ax.set_title(f"{scene}: {title}")
            ax.grid(True, which="both", alpha=0.3)
        handles = [plt.Line2D([], [], marker="o", ls="", color=colors[m], label=m) for m in methods]
        handles.append(plt.Line2D([], [], color="black", label="Pareto front"))
        fig.legend(handles=handles, loc="lower center", ncol=len(handles), frameon=False)
        fig.tight_layout(rect=(0, 0.08, 1, 1))
        fig.savefig(root / "plots" / f"{scene}_error_vs_time.png", dpi=110)
        plt.close(fig)

    # Image grid: for each scene x method, the most accurate configuration (vs path reference).
    best = {}
    for r in rows:
        k = (r["scene"], r["method"])
        if k not in best or float(r["relmse_path"]) < float(best[k]["relmse_path"]):
            best[k] = r
    cols = len(methods) + 1
    fig, axes = plt.subplots(2 * len(scenes), cols, figsize=(2.2 * cols, 2.2 * 2 * len(scenes)), squeeze=False)
    for si, scene in enumerate(scenes):
        ref = root / "images" / f"{scene}_reference-path.png"
        for row in (2 * si, 2 * si + 1):
            for ax in axes[row]:
                ax.axis("off")
        if ref.exists():
            axes[2 * si][0].imshow(plt.imread(ref))
            axes[2 * si][0].set_title(f"{scene}\npath reference", fontsize=7)
        for mi, m in enumerate(methods):
            r = best.get((scene, m))
            if not r:
                continue
            img = root / "images" / r["image"]
            heat = root / "images" / r["image"].replace(".png", "_flip.png")
            if img.exists():
                axes[2 * si][mi + 1].imshow(plt.imread(img))
                axes[2 * si][mi + 1].set_title(f"{m}\n{r['params']}", fontsize=6)
            if heat.exists():
                axes[2 * si + 1][mi + 1].imshow(plt.imread(heat))
                axes[2 * si + 1][mi + 1].set_title(
                    f"FLIP {float(r['flip_path']):.3f}, {float(r['frame_ms']):.1f} ms", fontsize=6)
    fig.tight_layout()
    fig.savefig(root / "plots" / "image_grid.png", dpi=110)
    plt.close(fig)
    print(f"plots written to {root / 'plots'}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/accuracy-vs-time")
