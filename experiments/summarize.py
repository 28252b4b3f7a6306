#!/usr/bin/env python3
"""Summarizes the render JSONs of a folder (one per method) as a Markdown table."""
import json
import pathlib
import sys


def main(folder: str) -> None:
    reports = [json.loads(p.read_text()) for p in sorted(pathlib.Path(folder).glob("*.json"))
               if p.name != "summary.json"]
    reports = [r for r in reports if "passes" in r]
    if not reports:
        sys.exit(f"{folder}: no render reports (*.json with 'passes') found")
    scene = reports[0]["scene"]
    print(f"# {scene['name']} ({scene['resolution'][0]}x{scene['resolution'][1]}) on {reports[0]['device']}\n")
    passes = []
    for r in reports:
        for p in r["passes"]:
            if p["name"] not in passes:
                passes.append(p["name"])
    print("| method | frame ms | " + " | ".join(passes) + " | GPU memory MB | segments |")
    print("|---" * (len(passes) + 4) + "|")
    for r in reports:
        ms = {p["name"]: p["ms"] for p in r["passes"]}
        cells = [f"{ms[p]:.2f}" if p in ms else "-" for p in passes]
        print(f"| {r['method']} | {r['frame_ms']:.2f} | " + " | ".join(cells) +
              f" | {r['memory_total_bytes'] / 2**20:.1f} | {r['segments']} |")
    print("\nPass times are GPU timestamps, median of "
          f"{reports[0]['pipeline']['timed_frames']} frames after {reports[0]['pipeline']['warmup_frames']} warm-up.")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "results/default")
