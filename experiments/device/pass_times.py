#!/usr/bin/env python3
"""Prints, for each render JSON in a folder, its measured frame and the pass medians whose
names contain one of the given substrings: the summary line the device scripts end with.

    pass_times.py DIR SUBSTRING...
"""
import json
import pathlib
import sys


def main() -> int:
    if len(sys.argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    d = pathlib.Path(sys.argv[1])
    keys = sys.argv[2:]
    files = sorted(d.glob("*.json"))
    if not files:
        print(f"pass_times.py: {d}: no render JSON", file=sys.stderr)
        return 1
    for f in files:
        try:
            j = json.loads(f.read_text())
            passes = {p["name"]: p["ms"] for p in j["passes"]}
        except (OSError, ValueError, KeyError, TypeError) as e:
            print(f"pass_times.py: {f}: not a render JSON ({e})", file=sys.stderr)
            return 1
        shown = "  ".join(f"{k} {v:.3f}" for k, v in passes.items() if any(s in k for s in keys))
        print(f"{f.stem:40s} frame {j.get('gpu_frame_ms', float('nan')):.3f} ms  {shown}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
