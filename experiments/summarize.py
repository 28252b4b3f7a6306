#!/usr/bin/env python3
"""Markdown summary of an experiment's results folder (results.csv, manifest.json), on stdout.

Usage: summarize.py RESULTS_DIR        (default: results/accuracy-vs-time)

Per scene a table, one row per configuration sorted by frame time, with its error against both
references, its transmittance error and whether it is on the Pareto front against the
exact-visibility reference (no other configuration is both faster and more accurate). The
folder contract is described in docs/experiment-results.md; the reader is shared with
experiments/figures/plot_accuracy.py (only the standard library is needed here).

A folder without results.csv that holds `strandlab render` JSONs (one per method, as
experiments/run.sh writes) is summarized as before: a table of pass times per method.
"""
import argparse
import json
import pathlib
import sys

sys.dont_write_bytecode = True  # no __pycache__ beside the figure script
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "figures"))
import plot_accuracy as results  # noqa: E402


def cell(text):
    return str(text).replace("|", "\\|")


def span(values, fmt="{}"):
    values = sorted(set(values))
    return fmt.format(values[0]) if len(values) == 1 else f"{fmt.format(values[0])}-{fmt.format(values[-1])}"


def plural(rows, col, noun):
    text = span(r[col] for r in rows)
    return f"{text} {noun}" + ("" if text == "1" else "s")


def scene_table(scene, info, rows):
    front = {id(r) for r in results.fronts(rows)["vis"]}
    has_path = any(r["relmse_path"] is not None for r in rows)
    lines = []
    facts = [f"{span(r['width'] for r in rows)}x{span(r['height'] for r in rows)}",
             f"lod {span(r['lod'] for r in rows)}",
             f"{span((r['vertices'] for r in rows), '{:,}')} vertices",
             f"{span((r['segments'] for r in rows), '{:,}')} segments"]
    if info.get("crop"):
        facts.append("crop [{}, {}, {}, {}]".format(*info["crop"]))
    lines.append(f"## {scene}\n")
    lines.append(", ".join(facts) + ".")
    refs = []
    noise = results.scene_path_noise(info, rows)
    if has_path:
        ref = "path-traced reference"
        if info.get("path_spp"):
            ref += f" {info['path_spp']} spp"
            if info.get("path_batches"):
                ref += f" in {info['path_batches']} batches"
        ref += f", own noise relMSE {results.fmt_e(noise)}" if noise is not None else ", noise not estimated"
        refs.append(ref)
    else:
        refs.append("no path-traced reference")
    if isinstance(info.get("exact_visibility_s"), (int, float)):
        refs.append(f"exact visibility traced in {info['exact_visibility_s']:.1f} s")
    text = "; ".join(refs)
    lines.append(text[0].upper() + text[1:] + ".\n")
    head = ["method", "params", "frame ms", "method ms", "method MiB", "relMSE vs exact",
            "T MAE", "T p95", "T bias", "relMSE vs path", "Pareto (vs exact)"]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|---|---|" + "---:|" * (len(head) - 3) + ":---:|")
    for r in sorted(rows, key=lambda r: r["frame_ms"]):  # stable: ties keep the CSV order
        path = results.fmt_e(r["relmse_path"])
        if r["path_below_noise"] == 1:
            path += " (noise)"
        lines.append("| " + " | ".join(cell(c) for c in [
            r["method"], r["config"], f"{r['frame_ms']:.3f}", f"{r['method_ms']:.3f}",
            f"{r['method_memory_bytes'] / 2**20:.1f}", results.fmt_e(r["relmse_vis"]),
            f"{r['t_mae']:.4f}", f"{r['t_p95']:.4f}", f"{r['t_bias'] + 0.0:+.4f}", path,
            "yes" if id(r) in front else ""]) + " |")
    return lines


def summarize_render_reports(root):
    """The older use (experiments/run.sh): a folder of `strandlab render` JSONs, one per method."""
    reports = [json.loads(p.read_text()) for p in sorted(root.glob("*.json")) if p.name != "summary.json"]
    reports = [r for r in reports if "passes" in r]
    if not reports:
        return None
    scene = reports[0]["scene"]
    out = [f"# {scene['name']} ({scene['resolution'][0]}x{scene['resolution'][1]}) on {reports[0]['device']}\n"]
    passes = results.ordered(p["name"] for r in reports for p in r["passes"])
    out.append("| method | frame ms | " + " | ".join(passes) + " | GPU memory MB | segments |")
    out.append("|---" * (len(passes) + 4) + "|")
    for r in reports:
        ms = {p["name"]: p["ms"] for p in r["passes"]}
        cells = [f"{ms[p]:.2f}" if p in ms else "-" for p in passes]
        out.append(f"| {r['method']} | {r['frame_ms']:.2f} | " + " | ".join(cells) +
                   f" | {r['memory_total_bytes'] / 2**20:.1f} | {r['segments']} |")
    out.append("\nPass times are GPU timestamps, median of "
               f"{reports[0]['pipeline']['timed_frames']} frames after {reports[0]['pipeline']['warmup_frames']} warm-up.")
    return "\n".join(out) + "\n"


def summarize(root):
    if not (root / "results.csv").exists():
        text = summarize_render_reports(root) if root.is_dir() else None
        if text is not None:
            return text
    rows, manifest, scenes = results.load_results(root)
    out = [f"# Experiment results: {root}\n"]
    if manifest.get("config"):
        out.append(f"Config: `{manifest['config']}`.\n")
    for scene, info in scenes.items():
        sr = results.scene_rows(rows, scene)
        out += scene_table(scene, info, sr)
        devices = ", ".join(d or "unknown device" for d in results.ordered(r["device"] for r in sr))
        out.append(f"\nMeasured on {devices} at {span(r['width'] for r in sr)}x{span(r['height'] for r in sr)}; "
                   f"times are the median of {plural(sr, 'timed_frames', 'timed frame')} after "
                   f"{plural(sr, 'warmup_frames', 'warm-up frame')}. "
                   f"Images: {root / 'plots' / 'image_grid.png'}.\n")
    out.append("relMSE vs path marked (noise): below twice the path-traced reference's own noise, so not "
               "resolved by that reference. T: per-vertex transmittance error against exact visibility "
               "(bias < 0: too dark, > 0: leaking).")
    if not (root / "plots" / "image_grid.png").is_file():
        out.append(f"\n(No figures yet: python3 experiments/figures/plot_accuracy.py {root})")
    return "\n".join(out) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results_dir", nargs="?", default="results/accuracy-vs-time",
                    help="output folder of 'strandlab experiment' (results.csv, manifest.json)")
    args = ap.parse_args(argv)
    try:
        text = summarize(pathlib.Path(args.results_dir))
    except results.ResultsError as e:
        print(f"summarize.py: error: {e}", file=sys.stderr)
        return 1
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
