#!/usr/bin/env python3
"""Per render of a device script, the SM clock it ran at: the median, least and largest of
nvidia-smi's samples between the render's start and end marks (experiments/device/clocks.sh).

    clock_report.py DIR        (DIR holds clocks.csv and marks.txt)
"""
import csv
import datetime
import pathlib
import statistics
import sys


def stamp(text: str) -> datetime.datetime:
    return datetime.datetime.strptime(text.strip(), "%Y/%m/%d %H:%M:%S.%f")


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    d = pathlib.Path(sys.argv[1])
    try:
        rows = list(csv.reader((d / "clocks.csv").open()))
        marks = (d / "marks.txt").read_text().split("\n")
    except OSError as e:
        print(f"clock_report.py: {e}", file=sys.stderr)
        return 1
    samples = []
    for r in rows[1:]:
        try:
            samples.append((stamp(r[0]), float(r[1]), float(r[3]), float(r[4])))
        except (ValueError, IndexError):
            continue  # a header repeated or a line cut short when the sampler stopped
    if not samples:
        print(f"clock_report.py: {d}/clocks.csv: no samples", file=sys.stderr)
        return 1
    starts = {}
    print(f"{'render':40s} {'SM MHz median':>14s} {'min':>6s} {'max':>6s} {'W median':>9s} {'util %':>7s}")
    for line in marks:
        parts = line.split()
        if len(parts) != 4:
            continue
        t, name, what = stamp(parts[0] + " " + parts[1]), parts[2], parts[3]
        if what == "start":
            starts[name] = t
            continue
        inside = [s for s in samples if starts.get(name, t) <= s[0] <= t]
        if not inside:
            print(f"{name:40s} {'(no sample)':>14s}")
            continue
        mhz = [s[1] for s in inside]
        print(f"{name:40s} {statistics.median(mhz):14.0f} {min(mhz):6.0f} {max(mhz):6.0f} "
              f"{statistics.median(s[2] for s in inside):9.0f} {statistics.median(s[3] for s in inside):7.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
