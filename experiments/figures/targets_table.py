#!/usr/bin/env python3
"""Tables the GPU run of experiments/device/targets.sh (issue 9's targets) as Markdown.

    /usr/bin/python3 experiments/figures/targets_table.py DIR > DIR/summary.md

DIR holds <name>.json (render JSONs), bench-<scene>.txt (`strandlab bench raster`) and
gpu.txt (nvidia-smi). Every number printed is read from those files.
"""
import json
import re
import sys
from pathlib import Path

MIB = 2.0**20
MB = 1e6
# The hair's render data (the talk's 62 / 90 MB): the per-vertex buffers and the atlas. The
# testbed's own opaque frame (mesh_*, out_color) and the method's data are listed apart.
HAIR_BUFFERS = ["atlas", "clip_vertices", "shaded", "vertex_flags", "positions", "vertex_list",
                "cull_list", "raster_list", "segment_bucket", "light_visibility"]


def load(d: Path, name: str):
    p = d / f"{name}.json"
    if not p.exists():
        return None
    try:
        j = json.loads(p.read_text())
        for key in ("device", "segments", "gpu_frame_ms", "passes", "memory"):
            j[key]
        return j
    except (json.JSONDecodeError, KeyError, TypeError) as e:
        sys.exit(f"{p}: not a render JSON ({e})")


def owner_ms(j, owner):
    return sum(p["ms"] for p in j["passes"] if p.get("owner") == owner)


def pass_ms(j, name):
    return sum(p["ms"] for p in j["passes"] if p["name"] == name)


def bench(d: Path, scene: str):
    p = d / f"bench-{scene}.txt"
    if not p.exists():
        return None, {}
    rows, head = {}, None
    for line in p.read_text().splitlines():
        if line.startswith("raster benchmark:"):
            head = line
        m = re.match(r"^(.*?)\s{2,}([0-9.]+)\s+([0-9.]+)x\s+([0-9.]+)x", line)
        if m:
            rows[m.group(1).strip()] = (float(m.group(2)), float(m.group(4)))
    return head, rows


def main(d: Path):
    out = []
    gpu = (d / "gpu.txt").read_text().strip().splitlines() if (d / "gpu.txt").exists() else []
    out.append(f"GPU: {gpu[-1] if gpu else 'unknown'} (nvidia-smi: name, driver, max SM clock)\n")
    out.append("| render | device | segments drawn | gpu_frame_ms | method passes ms | hair render data MiB |")
    out.append("| --- | --- | ---: | ---: | ---: | ---: |")
    names = sorted(p.stem for p in d.glob("*.json"))
    for n in names:
        j = load(d, n)
        hair = sum(v for k, v in j["memory"].items() if k in HAIR_BUFFERS) / MIB
        out.append(f"| {n} | {j['device']} | {j['segments']:,} | {j['gpu_frame_ms']:.3f} | "
                   f"{owner_ms(j, 'method'):.3f} | {hair:.1f} |")
    out.append("")
    out.append("## Issue 9's targets")
    out.append("")
    out.append("| target | measured | met |")
    out.append("| --- | --- | --- |")

    def row(what, text, ok):
        out.append(f"| {what} | {text} | {'yes' if ok else 'no'} |")

    j = load(d, "hero-lod-baked-sh")
    if j:
        row("hero with LOD and baked-sh <= 1.0 ms", f"{j['gpu_frame_ms']:.3f} ms ({j['segments']:,} segments)",
            j["gpu_frame_ms"] <= 1.0)
    for scene in ["hero", "crowd"]:
        head, rows = bench(d, scene)
        # The talk's pass is bench raster's first row; the raster pass's default is the 32-bit
        # rule with the naive loop in sorted + Morton order (kRasterRule32, kRasterNaive in
        # pipeline/stages/raster.h).
        talk = next((v for k, v in rows.items() if k.startswith("rule64, flattened, sorted")), None)
        default = rows.get("rule32, naive 2D loop, sorted + Morton")
        variants = {k: v for k, v in rows.items() if not k.startswith("speed of light")}
        best = min(variants.items(), key=lambda kv: kv[1][0]) if variants else None
        if talk and best:
            text = f"the talk's pass {talk[1]:.2f}x; "
            if default:
                text += f"the default (rule32, naive, sorted + Morton) {default[1]:.2f}x ({default[0]:.3f} ms); "
            text += f"fastest variant '{best[0]}' {best[1][1]:.2f}x ({best[1][0]:.3f} ms)"
            row(f"raster <= 1.5x speed of light ({scene})", text, best[1][1] <= 1.5)
        if scene == "hero":
            for rule in ["rule64", "rule32"]:
                naive = rows.get(f"{rule}, naive 2D loop, sorted + Morton")
                stacks = [v for k, v in rows.items() if k.startswith(f"{rule}, flattened + ") and "sorted + Morton" in k]
                if naive and stacks:
                    fast = min(s[0] for s in stacks)
                    row(f"flattening + request stack >= 1.5x faster than the naive loop (hero, {rule})",
                        f"naive {naive[0]:.3f} ms, fastest stack {fast:.3f} ms: {naive[0] / fast:.2f}x",
                        naive[0] / fast >= 1.5)
    j = load(d, "hero-simulation")
    if j:
        sim = pass_ms(j, "simulate")
        row("simulation <= 0.3 ms (hero, 65,536 strands)", f"{sim:.3f} ms", sim <= 0.3)
    for m in ["volume-raymarch", "probes"]:
        j = load(d, f"hero-{m}")
        if j:
            t = owner_ms(j, "method")
            row(f"{m} <= 2 ms on hero (all segments)", f"{t:.3f} ms", t <= 2.0)
        j = load(d, f"hero-lod-{m}")
        if j:
            t = owner_ms(j, "method")
            row(f"{m} <= 2 ms on hero with LOD", f"{t:.3f} ms", t <= 2.0)
    c, h, hl = load(d, "crowd-unshadowed"), load(d, "hero-unshadowed"), load(d, "hero-lod-unshadowed")
    if c and h:
        row("crowd <= 1.2x the hero frame (unshadowed, hero without LOD)",
            f"{c['gpu_frame_ms']:.3f} / {h['gpu_frame_ms']:.3f} ms = {c['gpu_frame_ms'] / h['gpu_frame_ms']:.2f}x",
            c["gpu_frame_ms"] <= 1.2 * h["gpu_frame_ms"])
    if c and hl:
        row("crowd <= 1.2x the hero frame (unshadowed, hero with LOD)",
            f"{c['gpu_frame_ms']:.3f} / {hl['gpu_frame_ms']:.3f} ms = {c['gpu_frame_ms'] / hl['gpu_frame_ms']:.2f}x",
            c["gpu_frame_ms"] <= 1.2 * hl["gpu_frame_ms"])
    if h:
        hair = sum(v for k, v in h["memory"].items() if k in HAIR_BUFFERS)
        row("render data at the 2M cap <= 90 MB (hero, all segments)",
            f"{hair / MB:.1f} MB ({', '.join(k for k in HAIR_BUFFERS if k in h['memory'])})", hair <= 90 * MB)
        out += memory_table(h)
    print("\n".join(out))


def memory_table(j):
    """Every GPU buffer of a render, largest first: MiB, bytes per hair vertex where the size
    is a whole multiple, who created it, and whether it counts as the hair's render data."""
    vertices = j.get("shaded_vertices", {}).get("of", 0)
    owners = j.get("memory_owner", {})
    out = ["", "## Render data per buffer (hero, all segments)", "",
           f"{j['segments']:,} segments, {vertices:,} vertices. The talk: 62 MB (low spec), 90 MB (high spec).", "",
           "| buffer | MiB | bytes per vertex | owner | hair render data |", "| --- | ---: | ---: | --- | --- |"]
    for name, b in sorted(j["memory"].items(), key=lambda kv: -kv[1]):
        per = f"{b // vertices}" if vertices and b >= vertices and b % vertices == 0 else ""
        out.append(f"| {name} | {b / MIB:.2f} | {per} | {owners.get(name, '')} | {'yes' if name in HAIR_BUFFERS else ''} |")
    hair = sum(v for k, v in j["memory"].items() if k in HAIR_BUFFERS)
    out.append(f"| **hair render data** | {hair / MIB:.2f} ({hair / MB:.1f} MB) | | | |")
    out.append(f"| **all buffers** | {sum(j['memory'].values()) / MIB:.2f} | | | |")
    return out


if __name__ == "__main__":
    if len(sys.argv) != 2 or not Path(sys.argv[1]).is_dir():
        sys.exit("usage: targets_table.py DIR (the targets/ folder of experiments/device/targets.sh)")
    main(Path(sys.argv[1]))
