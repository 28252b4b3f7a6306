#!/usr/bin/env python3
"""Figures of an accuracy-vs-time experiment, from its results.csv and manifest.json only.

Usage: plot_accuracy.py RESULTS_DIR        (default: results/accuracy-vs-time)

Writes into RESULTS_DIR/plots/:
  SCENE_error_vs_time.png        error vs frame time, one marker per configuration, each
                                 method's Pareto front and the overall one; panels: relMSE vs
                                 the path-traced reference (when the scene has one), relMSE
                                 vs the exact-visibility reference, per-vertex transmittance MAE
  SCENE_transmittance_error.png  distribution of the signed per-vertex transmittance error of
                                 each method's most accurate configuration (by t_mae)
  image_grid.png                 per scene: the reference crops, then each method's most
                                 accurate configuration (by relmse_vis) beside its heatmap, at
                                 native resolution (one crop pixel = one image pixel)
  pareto.csv                     the configurations on the overall Pareto front, per scene and
                                 reference kind (path, vis, transmittance)

The folder contract (columns, units) is described in docs/experiment-results.md. This module
also holds the reader and the Pareto front shared with experiments/summarize.py; the reader
needs only the standard library (matplotlib and numpy are imported by the plotting code).
"""
import argparse
import csv
import json
import math
import pathlib
import sys
import textwrap

# results.csv columns, in the order the runner writes them.
COLUMNS = [
    "scene", "method", "params", "device", "width", "height", "lod", "vertices", "segments",
    "timed_frames", "warmup_frames", "frame_ms", "method_ms", "method_memory_bytes", "memory_bytes",
    "offline_s",
    "rmse_path", "relmse_path", "smape_path", "flip_path", "path_noise", "path_below_noise",
    "rmse_vis", "relmse_vis", "smape_vis", "flip_vis",
    "t_mae", "t_p95", "t_bias", "t_pairs", "t_hist",
    "passes", "image", "heatmap",
]
TEXT = {"scene", "method", "params", "device", "passes", "image", "heatmap"}
INTS = {"width", "height", "lod", "vertices", "segments", "timed_frames", "warmup_frames",
        "method_memory_bytes", "memory_bytes", "t_pairs"}
# Floats that must be present; all but t_bias must be >= 0.
FLOATS = {"frame_ms", "method_ms", "offline_s", "rmse_vis", "relmse_vis", "smape_vis",
          "t_mae", "t_p95", "t_bias"}
# Floats that may be empty: the path columns when the scene has no path reference, FLIP when off.
OPTIONAL_FLOATS = {"rmse_path", "relmse_path", "smape_path", "flip_path", "path_noise", "flip_vis"}
SIGNED = {"t_bias"}
T_HIST_BINS = 40  # equal bins of the signed transmittance error on [-1, 1]

# Reference kinds of the Pareto fronts: (kind, error column, axis label).
KINDS = [
    ("path", "relmse_path", "relMSE vs path-traced reference"),
    ("vis", "relmse_vis", "relMSE vs exact-visibility reference"),
    ("transmittance", "t_mae", "per-vertex transmittance MAE vs exact"),
]


class ResultsError(Exception):
    """A results folder that does not follow the contract; the message says where."""


def warn(msg):
    print(f"warning: {msg}", file=sys.stderr)


def pareto_front(points):
    """Indices of the points (time, error) on the Pareto front, sorted by time then error.

    A point is on the front when no other point dominates it, i.e. is at least as fast and at
    least as accurate and strictly better in one of the two. Identical points do not dominate
    each other, so all copies of a front point are kept; of two points with the same time the
    less accurate one is dominated, and of two with the same error the slower one.
    """
    front = []
    for i, (t, e) in enumerate(points):
        if not any(t2 <= t and e2 <= e and (t2 < t or e2 < e) for t2, e2 in points):
            front.append(i)
    return sorted(front, key=lambda i: (points[i][0], points[i][1], i))


def _where(row):
    return f"line {row['_line']} ({row['scene'] or '?'} / {row['method'] or '?'} / {row['params'] or '?'})"


def _number(row, col, text, integer):
    s = text.strip()
    try:
        v = int(s) if integer else float(s)
    except ValueError:
        kind = "an integer" if integer else "a number"
        raise ResultsError(f"results.csv {_where(row)}, column {col}: {text!r} is not {kind}") from None
    if not integer and not math.isfinite(v):
        raise ResultsError(f"results.csv {_where(row)}, column {col}: {text!r} is not a finite number")
    if col not in SIGNED and v < 0:
        raise ResultsError(f"results.csv {_where(row)}, column {col}: {text!r} is negative")
    return v


def _parse_row(raw, line):
    row = {"_line": line}
    for col in TEXT:
        row[col] = (raw[col] or "").strip()
    for col in ("scene", "method"):
        if not row[col]:
            raise ResultsError(f"results.csv {_where(row)}, column {col}: empty")
    for col in COLUMNS:  # in column order, so the first bad cell of a row is the one named
        if col in INTS:
            row[col] = _number(row, col, raw[col], True)
        elif col in FLOATS:
            row[col] = _number(row, col, raw[col], False)
        elif col in OPTIONAL_FLOATS:
            row[col] = _number(row, col, raw[col], False) if raw[col].strip() else None
    if row["frame_ms"] <= 0:
        raise ResultsError(f"results.csv {_where(row)}, column frame_ms: {raw['frame_ms']!r} must be > 0")
    if row["lod"] not in (0, 1):
        raise ResultsError(f"results.csv {_where(row)}, column lod: {raw['lod']!r} is not 0 or 1")
    b = raw["path_below_noise"].strip()
    if b not in ("", "0", "1"):
        raise ResultsError(f"results.csv {_where(row)}, column path_below_noise: {b!r} is not 0, 1 or empty")
    row["path_below_noise"] = int(b) if b else None
    parts = raw["t_hist"].split(";")
    if len(parts) != T_HIST_BINS:
        raise ResultsError(f"results.csv {_where(row)}, column t_hist: {len(parts)} values, "
                           f"{T_HIST_BINS} counts separated by ';' expected")
    row["t_hist"] = [_number(row, "t_hist", p, False) for p in parts]
    passes = []
    for item in filter(None, (p.strip() for p in row["passes"].split(";"))):
        name, eq, ms = item.partition("=")
        if not eq or not name.strip():
            raise ResultsError(f"results.csv {_where(row)}, column passes: {item!r} is not name=ms")
        passes.append((name.strip(), _number(row, "passes", ms, False)))
    row["passes"] = passes
    return row


def _check_row(row, path_noise):
    """Consistency of one row with the contract: warnings only (the figures still make sense)."""
    total = sum(row["t_hist"])
    if round(total) != row["t_pairs"]:
        warn(f"results.csv {_where(row)}: t_hist counts sum to {total:g}, t_pairs is {row['t_pairs']}")
    rp, noise, below = row["relmse_path"], path_noise, row["path_below_noise"]
    if rp is None and (below is not None or row["path_noise"] is not None):
        warn(f"results.csv {_where(row)}: path_noise/path_below_noise set but relmse_path empty")
    if rp is not None and noise is not None and below is not None and below != int(rp < 2 * noise):
        warn(f"results.csv {_where(row)}: path_below_noise={below}, but relmse_path {rp:g} "
             f"{'<' if rp < 2 * noise else '>='} 2 * path_noise {noise:g}")


def load_results(folder):
    """(rows, manifest, scenes) of a results folder; raises ResultsError on a contract violation.

    rows: dicts of parsed values (ints, floats, None for empty optional cells, t_hist as a list,
    passes as [(name, ms)]), plus '_line' (its line in results.csv). manifest: the parsed
    manifest.json ({} with a warning when there is none). scenes: {label: manifest entry or {}}
    in manifest order, then scenes that only results.csv names.
    """
    root = pathlib.Path(folder)
    path = root / "results.csv"
    if not path.is_file():
        raise ResultsError(f"{path}: not found (is {root} a results folder of 'strandlab experiment'?)")
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames
        if not header:
            raise ResultsError(f"{path}: empty (no header line)")
        missing = [c for c in COLUMNS if c not in header]
        if missing:
            raise ResultsError(f"{path}: missing column{'s' if len(missing) > 1 else ''}: {', '.join(missing)}")
        rows, seen = [], {}
        for raw in reader:
            line = reader.line_num
            if None in raw or any(raw[c] is None for c in header):
                n = len(raw.get(None) or []) + sum(raw[c] is not None for c in header)
                raise ResultsError(f"{path} line {line}: {n} fields, the header has {len(header)}")
            row = _parse_row(raw, line)
            key = (row["scene"], row["method"], row["params"], row["lod"])
            if key in seen:  # e.g. a scene measured again with --append: the later row counts
                first, index = seen[key]
                warn(f"{path} line {line}: {' / '.join(key[:3])} (lod {key[3]}) repeats line {first}; "
                     f"using line {line}")
                rows[index] = row
            else:
                seen[key] = (line, len(rows))
                rows.append(row)
    if not rows:
        raise ResultsError(f"{path}: no data rows")
    # A configuration's label: its params, with the lod where a scene was measured at both.
    for scene in ordered(r["scene"] for r in rows):
        sr = scene_rows(rows, scene)
        mixed = len({r["lod"] for r in sr}) > 1
        for r in sr:
            r["config"] = (f"lod={r['lod']}" if r["params"] == "default" else f"{r['params']} lod={r['lod']}") \
                if mixed else r["params"]

    mpath = root / "manifest.json"
    manifest = {}
    if mpath.is_file():
        try:
            manifest = json.loads(mpath.read_text(encoding="utf-8"))
        except (ValueError, UnicodeDecodeError) as e:
            raise ResultsError(f"{mpath}: not valid JSON: {e}") from None
        if not isinstance(manifest, dict) or not isinstance(manifest.get("scenes", []), list):
            raise ResultsError(f"{mpath}: expected an object with a \"scenes\" list")
    else:
        warn(f"{mpath}: not found; no reference crops, scene sizes from results.csv only")
    scenes = {}
    for i, s in enumerate(manifest.get("scenes", [])):
        if not isinstance(s, dict) or not isinstance(s.get("label"), str):
            raise ResultsError(f"{mpath}: scenes[{i}] has no \"label\"")
        crop = s.get("crop")
        if crop is not None and not (isinstance(crop, list) and len(crop) == 4
                                     and all(isinstance(v, int) for v in crop)):
            raise ResultsError(f"{mpath}: scenes[{i}].crop must be [x, y, w, h] in pixels, got {crop!r}")
        noise = s.get("path_noise")
        if noise is not None and not isinstance(noise, (int, float)):
            raise ResultsError(f"{mpath}: scenes[{i}].path_noise must be a number or null, got {noise!r}")
        scenes[s["label"]] = s
    for r in rows:
        if r["scene"] not in scenes:
            if manifest:
                warn(f"results.csv {_where(r)}: scene {r['scene']!r} is not in manifest.json")
            scenes[r["scene"]] = {}
    for label in [s for s in scenes if not any(r["scene"] == s for r in rows)]:
        warn(f"manifest.json: scene {label!r} has no rows in results.csv")
        del scenes[label]
    for r in rows:
        _check_row(r, scene_path_noise(scenes[r["scene"]], [r]))
    return rows, manifest, scenes


def scene_path_noise(info, rows):
    """The path reference's own relMSE: the rows' path_noise, else the manifest's; None if neither."""
    values = {r["path_noise"] for r in rows if r["path_noise"] is not None}
    if len(values) > 1:
        warn(f"scene {rows[0]['scene']!r}: path_noise differs between rows: {sorted(values)}")
    if values:
        return min(values)
    noise = info.get("path_noise")
    return float(noise) if noise is not None else None


def ordered(values):
    """Distinct values in first-seen order."""
    return list(dict.fromkeys(values))


def scene_rows(rows, scene):
    return [r for r in rows if r["scene"] == scene]


def fronts(rows):
    """{kind: rows on the overall Pareto front of that kind}, rows without the error left out."""
    out = {}
    for kind, col, _ in KINDS:
        have = [r for r in rows if r[col] is not None]
        out[kind] = [have[i] for i in pareto_front([(r["frame_ms"], r[col]) for r in have])]
    return out


def best_of(rows, col):
    """{method: its configuration with the lowest col (ties: the faster one)}, in row order."""
    best = {}
    for r in rows:
        if r[col] is None:
            continue
        b = best.get(r["method"])
        if b is None or (r[col], r["frame_ms"]) < (b[col], b["frame_ms"]):
            best[r["method"]] = r
    return best


def device_label(rows):
    devices = ordered(r["device"] for r in rows)
    if len(devices) > 1:
        warn(f"scene {rows[0]['scene']!r}: rows measured on several devices: {devices}")
    return ", ".join(d or "unknown device" for d in devices)


def fmt_e(v):
    return "-" if v is None else f"{v:.3g}" if v == 0 or 1e-3 <= abs(v) < 1e3 else f"{v:.2e}"


def file_part(label):
    return "".join(c if c.isalnum() or c in "-." else "_" for c in label)


# ---------------------------------------------------------------------------------------------
# Plotting (matplotlib and numpy from here on).

def _import_plotting():
    global np, plt, Line2D
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
        from matplotlib.lines import Line2D
    except ImportError as e:
        raise ResultsError(f"{e}: plot_accuracy.py needs matplotlib and numpy (Debian: python3-matplotlib "
                           f"python3-numpy), which {sys.executable} cannot import") from None


def method_colors(methods):
    palette = [c for i, c in enumerate(plt.cm.tab10.colors) if i != 7]  # 7 (grey): the baseline
    colors, k = {}, 0
    for m in methods:
        if m == "unshadowed":
            colors[m] = plt.cm.tab10.colors[7]
        else:
            colors[m] = palette[k % len(palette)]
            k += 1
    return colors


def point_style(row, kind):
    """(hollow, at_floor) of a row's marker in the panel of a reference kind: hollow when the
    error is within the path reference's noise (path panel only), at the axis floor when it is 0."""
    col = {k: c for k, c, _ in KINDS}[kind]
    return kind == "path" and row["path_below_noise"] == 1, row[col] <= 0


def label_front(ax, labels, size=6):
    """Annotates {(x, y): [params]} at the points, each label moved down or up until it overlaps
    no earlier one (label boxes estimated from the text length, in points)."""
    ax.get_xlim(), ax.get_ylim()  # settle the autoscaled limits before reading positions
    to_pt = 72 / ax.figure.dpi
    right = ax.get_window_extent().x1 * to_pt
    boxes = []
    for (x, y), params in sorted(labels.items()):
        text = ", ".join(params)
        px, py = (v * to_pt for v in ax.transData.transform((x, y)))
        w, h = 0.62 * size * len(text), size * 1.25
        dx = 4 if px + 4 + w <= right else -4 - w  # left of the point near the right edge
        for dy in (3, -h - 3, h + 4, -2 * h - 4, 2 * h + 5, -3 * h - 5, 3 * h + 6):
            box = (px + dx, py + dy, px + dx + w, py + dy + h)
            if not any(box[0] < b[2] and b[0] < box[2] and box[1] < b[3] and b[1] < box[3] for b in boxes):
                break
        boxes.append(box)
        ax.annotate(text, (x, y), xytext=(dx if dx > 0 else -4, box[1] - py), textcoords="offset points",
                    ha="left" if dx > 0 else "right", fontsize=size, color="0.25", zorder=5)


def plot_error_vs_time(scene, rows, info, colors, out):
    kinds = [k for k in KINDS if any(r[k[1]] is not None for r in rows)]
    if not any(k[0] == "path" for k in kinds) and info.get("reference_path_image"):
        warn(f"scene {scene!r}: manifest names a path reference but relmse_path is empty in every row")
    noise = scene_path_noise(info, rows)
    times = [r["frame_ms"] for r in rows]
    log_x = max(times) / min(times) > 10
    fig, axes = plt.subplots(1, len(kinds), figsize=(5.0 * len(kinds), 4.4), squeeze=False)
    methods = ordered(r["method"] for r in rows)
    multi = {m for m in methods if sum(r["method"] == m for r in rows) > 1}
    used_hollow = used_floor = used_noise = False
    to_label = []  # labelled once the layout is final, so label overlaps are judged where they land
    for ax, (kind, col, label) in zip(axes[0], kinds):
        have = [r for r in rows if r[col] is not None]
        positive = [r[col] for r in have if r[col] > 0]
        floor = min(positive) / 4 if positive else 1e-6
        if kind == "path" and noise is not None and noise > 0:
            floor = min(floor, noise / 4)
        y = {id(r): r[col] if r[col] > 0 else floor for r in have}
        for r in have:
            hollow, at_floor = point_style(r, kind)
            used_hollow |= hollow
            used_floor |= at_floor
            ax.scatter(r["frame_ms"], y[id(r)], s=34, zorder=4, marker="v" if at_floor else "o",
                       facecolors="none" if hollow else colors[r["method"]],
                       edgecolors=colors[r["method"]], linewidths=1.3)
        for m in methods:
            mr = [r for r in have if r["method"] == m]
            if len(mr) > 1:
                f = [mr[i] for i in pareto_front([(r["frame_ms"], r[col]) for r in mr])]
                ax.step([r["frame_ms"] for r in f], [y[id(r)] for r in f], where="post",
                        color=colors[m], lw=0.8, alpha=0.9, zorder=2)
        f = [have[i] for i in pareto_front([(r["frame_ms"], r[col]) for r in have])]
        ax.step([r["frame_ms"] for r in f], [y[id(r)] for r in f], where="post", color="black",
                lw=1.5, zorder=3)
        if kind == "path" and noise is not None and noise > 0:
            ax.axhline(noise, color="0.3", ls="--", lw=1, zorder=1)
            used_noise = True
        if log_x:
            ax.set_xscale("log")
        ax.set_yscale("log")
        if any(r[col] <= 0 for r in have):
            ax.set_ylim(bottom=floor / 1.6)
        labels = {}  # the parameters of the front's points; identical points share one label
        for r in f:
            if r["method"] in multi:
                labels.setdefault((r["frame_ms"], y[id(r)]), []).append(r["config"])
        to_label.append((ax, labels))
        ax.set_xlabel("frame time, ms\n" + textwrap.fill(device_label(rows), 60), fontsize=8)
        ax.set_ylabel(label.split(" vs ")[0].replace("per-vertex ", ""))
        ax.set_title(label, fontsize=9)
        ax.grid(True, which="both", alpha=0.25)
    handles = [Line2D([], [], marker="o", ls="-", lw=0.8, color=colors[m], label=m) for m in methods]
    handles.append(Line2D([], [], color="black", lw=1.5, label="Pareto front (all methods)"))
    if used_hollow:
        handles.append(Line2D([], [], marker="o", ls="", markerfacecolor="none", markeredgecolor="0.3",
                              label="within reference noise"))
    if used_noise:
        handles.append(Line2D([], [], color="0.3", ls="--", lw=1, label=f"path reference noise ({noise:.2g})"))
    if used_floor:
        handles.append(Line2D([], [], marker="v", ls="", color="0.3", label="error 0 (drawn at the axis floor)"))
    r0 = rows[0]
    segments = "/".join(f"{v:,}" for v in ordered(r["segments"] for r in rows))
    lods = "/".join(str(v) for v in ordered(r["lod"] for r in rows))
    fig.suptitle(f"{scene}: {r0['width']}x{r0['height']}, {segments} segments, lod {lods}; "
                 f"thin lines: each method's Pareto front", fontsize=10)
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 5), frameon=False, fontsize=8)
    rows_of_legend = math.ceil(len(handles) / 5)
    fig.tight_layout(rect=(0, 0.06 + 0.05 * rows_of_legend, 1, 0.95))
    for ax, labels in to_label:
        label_front(ax, labels)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def hist_quantile(counts, q):
    """q-quantile of a histogram over T_HIST_BINS equal bins on [-1, 1], linear within a bin."""
    edges = np.linspace(-1, 1, len(counts) + 1)
    cum = np.concatenate([[0], np.cumsum(counts)])
    target = q * cum[-1]
    i = int(np.clip(np.searchsorted(cum, target, side="left") - 1, 0, len(counts) - 1))
    frac = 0.0 if counts[i] == 0 else (target - cum[i]) / counts[i]
    return float(edges[i] + np.clip(frac, 0, 1) * (edges[i + 1] - edges[i]))


def plot_transmittance(scene, rows, colors, out):
    best = best_of(rows, "t_mae")
    methods = list(best)
    edges = np.linspace(-1, 1, T_HIST_BINS + 1)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 5.2), gridspec_kw={"width_ratios": [1.4, 1]})
    top = 1
    for m in methods:
        r = best[m]
        counts = np.asarray(r["t_hist"], dtype=float)
        top = max(top, counts.max())
        ax.stairs(np.where(counts > 0, counts, 0.1), edges, color=colors[m], lw=1.4,
                  label=f"{m} ({r['config']}): MAE {r['t_mae']:.3g}, bias {r['t_bias'] + 0.0:+.3g}")
        ax.axvline(r["t_bias"], color=colors[m], ls=":", lw=1.2)
    ax.axvline(0, color="black", lw=0.8)
    ax.set_yscale("log")
    ax.set_ylim(0.7, top * 2)
    ax.set_xlim(-1, 1)
    ax.set_xlabel("signed transmittance error (method - exact), 40 bins")
    ax.set_ylabel("(vertex, light) pairs")
    ax.set_title("histogram (error 0 falls in the bin [0, 0.05)); dotted: mean signed error (t_bias)", fontsize=9)
    ax.grid(True, which="major", alpha=0.25)
    # Box-like summary: 5-25-50-75-95 % quantiles from the histogram, mean as a diamond.
    span = 0.05
    for k, m in enumerate(methods):
        r, yk = best[m], len(methods) - 1 - k
        if sum(r["t_hist"]) <= 0:
            continue
        q05, q25, q50, q75, q95 = (hist_quantile(r["t_hist"], q) for q in (0.05, 0.25, 0.5, 0.75, 0.95))
        span = max(span, abs(q05), abs(q95), abs(r["t_bias"]))
        bx.plot([q05, q95], [yk, yk], color=colors[m], lw=1.2)
        bx.add_patch(plt.Rectangle((q25, yk - 0.25), max(q75 - q25, 1e-4), 0.5, facecolor=colors[m],
                                   alpha=0.35, edgecolor=colors[m]))
        bx.plot([q50, q50], [yk - 0.25, yk + 0.25], color=colors[m], lw=2)
        bx.plot(r["t_bias"], yk, marker="D", color="black", ms=5, zorder=4)
    bx.axvline(0, color="black", lw=0.8)
    bx.set_xlim(-1.2 * span, 1.2 * span)
    bx.set_ylim(-0.7, len(methods) - 0.3)
    bx.set_yticks(range(len(methods)))
    bx.set_yticklabels([f"{m}\n{best[m]['config']}" for m in reversed(methods)], fontsize=7)
    bx.set_xlabel("signed transmittance error")
    bx.set_title("5-25-50-75-95 % (from the histogram, bin 0.05); diamond: t_bias", fontsize=9)
    bx.grid(True, axis="x", alpha=0.25)
    pairs = ordered(best[m]["t_pairs"] for m in methods)
    fig.suptitle(f"{scene}: signed per-vertex transmittance error vs exact visibility "
                 f"(negative: too dark, positive: leaking); {', '.join(f'{p:,}' for p in pairs)} pairs; "
                 "each method's lowest-MAE configuration", fontsize=9)
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=2, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0, 0.04 + 0.035 * math.ceil(len(methods) / 2), 1, 0.94))
    fig.savefig(out, dpi=110)
    plt.close(fig)


def _load_png(root, name, what):
    """RGB float image of images/NAME, or None with a warning."""
    if not name:
        warn(f"{what}: no image named")
        return None
    path = root / "images" / name
    if not path.is_file():
        warn(f"{what}: {path} not found, skipped")
        return None
    try:
        img = plt.imread(path)
    except Exception as e:  # a truncated or foreign file: skip it like a missing one
        warn(f"{what}: {path} unreadable ({e}), skipped")
        return None
    if img.dtype.kind in "ui":
        img = img.astype(np.float32) / np.iinfo(img.dtype).max
    if img.ndim == 2:
        img = np.stack([img] * 3, axis=-1)
    if img.shape[-1] == 4:  # over white, so the figure needs no alpha
        img = img[..., :3] * img[..., 3:] + (1 - img[..., 3:])
    return img[..., :3]


def plot_image_grid(root, rows, scenes, out):
    """Composes the grid with figimage (pixels copied, never resampled) and text around it.

    One row per scene; columns: the exact-visibility reference, the path reference (when any
    scene has one), then each method, in the same column in every row.
    """
    dpi, font, line_px = 100, 9, 15
    pad, gap, pair_gap = 12, 14, 3
    char_px = 0.6 * font * dpi / 72  # a generous mean glyph width of the default sans font
    min_slot = 170  # narrower slots would wrap their titles past all sense
    methods = ordered(r["method"] for r in rows)
    grid = []  # per scene: {column key: (title, [images])}
    for scene, info in scenes.items():
        cells = {}
        ref = _load_png(root, info.get("reference_visibility_image") or f"{file_part(scene)}_reference-visibility.png",
                        f"{scene}: exact-visibility reference")
        if ref is not None:
            cells["ref-vis"] = (f"{scene}\nexact-visibility reference", [ref])
        if info.get("reference_path_image"):
            pimg = _load_png(root, info["reference_path_image"], f"{scene}: path reference")
            if pimg is not None:
                spp = f", {info['path_spp']} spp" if info.get("path_spp") else ""
                w, fw = info.get("path_width"), info.get("width")
                res = f", 1/{fw // w} resolution" if isinstance(w, int) and isinstance(fw, int) and 0 < w < fw else ""
                cells["ref-path"] = (f"{scene}\npath-traced reference{spp}{res}", [pimg])
        for m, r in best_of(scene_rows(rows, scene), "relmse_vis").items():
            imgs = [_load_png(root, r["image"], f"{scene} / {m} / {r['config']}: image"),
                    _load_png(root, r["heatmap"], f"{scene} / {m} / {r['config']}: heatmap")]
            imgs = [i for i in imgs if i is not None]
            if imgs:
                cells[m] = (f"{m}\n{r['config']}\nrelMSE vs exact {fmt_e(r['relmse_vis'])}, "
                            f"{r['frame_ms']:.2f} ms", imgs)
        crop = info.get("crop")
        # (the path reference may be rendered at a fraction of the frame's resolution)
        sizes = {(i.shape[1], i.shape[0]) for k, (_, imgs) in cells.items() if k != "ref-path" for i in imgs}
        if crop and sizes - {(crop[2], crop[3])}:
            warn(f"{scene}: images of {sorted(sizes)} px, the manifest's crop is {crop[2]}x{crop[3]}")
        if cells:
            grid.append(cells)
        else:
            warn(f"{scene}: no images at all, left out of the grid")
    if not grid:
        warn("no images found: image_grid.png not written")
        return False

    def wrap(text, w):
        chars = max(12, int(w / char_px))
        return [l for part in text.split("\n") for l in textwrap.wrap(part, chars, break_long_words=True)]

    def extent(imgs):
        return sum(i.shape[1] for i in imgs) + pair_gap * (len(imgs) - 1)

    keys = [k for k in ["ref-vis", "ref-path"] + methods if any(k in cells for cells in grid)]
    slot = {k: max([min_slot] + [extent(c[k][1]) for c in grid if k in c]) for k in keys}
    left = {}
    x = pad
    for k in keys:
        left[k] = x
        x += slot[k] + gap
    width = max(x - gap + pad, 600)
    layout, height = [], pad  # per scene: (top, title band, [(kind, what, x)])
    for cells in grid:
        placed, lines, row_h = [], 1, 0
        for k, (title, imgs) in cells.items():
            ix = left[k]
            for img in imgs:
                placed.append(("image", img, ix))
                ix += img.shape[1] + pair_gap
                row_h = max(row_h, img.shape[0])
            text = wrap(title, slot[k])
            lines = max(lines, len(text))
            placed.append(("text", "\n".join(text), left[k]))
        title_px = lines * line_px + 6
        layout.append((height, title_px, placed))
        height += title_px + row_h + gap
    footer = wrap("Each method: its configuration with the lowest relMSE vs exact visibility, its crop at native "
                  "resolution (one image pixel per crop pixel) and beside it the runner's heatmap of its "
                  "error against the exact-visibility reference.", width - 2 * pad)
    footer_px = len(footer) * line_px + 8
    height += footer_px
    fig = plt.figure(figsize=(width / dpi, height / dpi), dpi=dpi, facecolor="white")
    for top, title_px, placed in layout:
        for kind, what, x in placed:
            if kind == "image":
                # figimage: pixel offsets from the lower-left corner, copied without resampling;
                # origin upper keeps the image's row 0 on top.
                fig.figimage(what, xo=x, yo=height - (top + title_px) - what.shape[0], origin="upper")
            else:
                fig.text(x / width, 1 - (top + title_px - 3) / height, what, fontsize=font,
                         ha="left", va="bottom", linespacing=1.15)
    fig.text(pad / width, (footer_px - 4) / height, "\n".join(footer), fontsize=font, ha="left", va="top",
             linespacing=1.15)
    fig.savefig(out, dpi=dpi, facecolor="white")
    plt.close(fig)
    return True


def write_pareto_csv(rows, scenes, out):
    with open(out, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["scene", "reference", "metric", "method", "params", "lod", "frame_ms", "error",
                    "path_below_noise"])
        for scene in scenes:
            fr = fronts(scene_rows(rows, scene))
            for kind, col, _ in KINDS:
                for r in fr[kind]:
                    below = "" if kind != "path" or r["path_below_noise"] is None else r["path_below_noise"]
                    w.writerow([scene, kind, col, r["method"], r["params"], r["lod"], f"{r['frame_ms']:g}",
                                f"{r[col]:g}", below])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results_dir", nargs="?", default="results/accuracy-vs-time",
                    help="output folder of 'strandlab experiment' (results.csv, manifest.json, images/)")
    args = ap.parse_args(argv)
    root = pathlib.Path(args.results_dir)
    try:
        rows, _, scenes = load_results(root)
        _import_plotting()
        plots = root / "plots"
        plots.mkdir(exist_ok=True)
        colors = method_colors(ordered(r["method"] for r in rows))
        written = []
        for scene, info in scenes.items():
            sr = scene_rows(rows, scene)
            for name, fn in ((f"{file_part(scene)}_error_vs_time.png",
                              lambda p: plot_error_vs_time(scene, sr, info, colors, p)),
                             (f"{file_part(scene)}_transmittance_error.png",
                              lambda p: plot_transmittance(scene, sr, colors, p))):
                fn(plots / name)
                written.append(name)
        if plot_image_grid(root, rows, scenes, plots / "image_grid.png"):
            written.append("image_grid.png")
        write_pareto_csv(rows, scenes, plots / "pareto.csv")
        written.append("pareto.csv")
    except ResultsError as e:
        print(f"plot_accuracy.py: error: {e}", file=sys.stderr)
        return 1
    print(f"{len(written)} files written to {plots}: {', '.join(written)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
