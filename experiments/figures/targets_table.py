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
# The hair's render data (the talk's 62 / 90 MB) is what the caps fix: the buffers sized per
# drawn vertex and per atlas pixel (each buffer's `memory_rule` in the render JSON). Groom
# data follows the assets (the talk's "resource-dependent memory"); screen-pixel buffers are
# the frame's images. JSONs older than `memory_rule` are classified by name (LEGACY_HAIR).
CLASS_OF_UNIT = {"drawn vertex": "render data", "atlas pixel": "render data", "groom vertex": "groom data",
                 "screen pixel": "frame image"}
LEGACY_HAIR = ["atlas", "clip_vertices", "shaded", "vertex_flags", "positions", "vertex_list",
               "cull_list", "raster_list", "segment_bucket", "light_visibility"]


def memory_class(j, name):
    rules = j.get("memory_rule")
    if rules is None:
        return "render data" if name in LEGACY_HAIR else ""
    return CLASS_OF_UNIT.get(rules.get(name, {}).get("unit"), "")


def aliased(j):
    """The transients sharing one heap (pipeline.alias_transients): name -> offset, and the heap's bytes."""
    a = j.get("memory_aliased") or {}
    return a.get("offsets", {}), a.get("heap_bytes", 0)


def class_bytes(j, cls):
    """The device bytes of a memory class: its buffers, with the aliased ones counted once as their
    heap (every aliased buffer must be of the class, else the heap cannot be split: an error)."""
    offsets, heap = aliased(j)
    own = sum(v for k, v in j["memory"].items() if memory_class(j, k) == cls and k not in offsets)
    classes = {memory_class(j, k) for k in offsets}
    if offsets and len(classes) != 1:
        sys.exit(f"aliased buffers of several memory classes ({sorted(classes)}): cannot attribute the heap")
    return own + (heap if offsets and cls in classes else 0)


def render_data(j):
    return class_bytes(j, "render data")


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
    rows, head, own_sol = {}, None, {}
    for line in p.read_text().splitlines():
        if line.startswith("raster benchmark:"):
            head = line
        m = re.match(r"^(.*?)\s{2,}([0-9.]+)\s+([0-9.]+)x\s+([0-9.]+)x", line)
        if m:
            rows[m.group(1).strip()] = (float(m.group(2)), float(m.group(4)))
            # Since 2026-12-24 each row names the speed-of-light replay timed right after it.
            own = re.search(r"\(speed of light ([0-9.]+) ms\)", line)
            if own:
                own_sol[m.group(1).strip()] = float(own.group(1))
    # The ratio to the speed of light from the times, not the printed (rounded) ratio: a
    # variant at 1.504x must not pass a 1.5x target. Unsorted variants replay the cull (or
    # segment) order's kernel.
    sol = {k: v[0] for k, v in rows.items() if k.startswith("speed of light")}
    sorted_sol = next((v for k, v in sol.items() if "sorted order" in k), None)
    other_sol = next((v for k, v in sol.items() if "sorted order" not in k), None)
    for k, (ms, ratio) in list(rows.items()):
        ref = own_sol.get(k) or (other_sol if "unsorted" in k else sorted_sol)
        if ref and not k.startswith("speed of light"):
            rows[k] = (ms, ms / ref)
    return head, rows


# The raster pass's own variant (kRasterRule32, kRasterNaive, kRasterColumnExit in
# pipeline/stages/raster.h): the 32-bit rule in the flattened loop with the column exit since
# 2026-12-25 (the naive loop before: summaries of runs before then were tabled with that label),
# with the lead skip over the bucket order since 2026-12-25d, with exact column spans since
# h100-2026-12-25d.
DEFAULT_RASTER = "rule32, flattened, exact column spans, bucket-sorted only"


def main(d: Path):
    out = []
    gpu = (d / "gpu.txt").read_text().strip().splitlines() if (d / "gpu.txt").exists() else []
    out.append(f"GPU: {gpu[-1] if gpu else 'unknown'} (nvidia-smi: name, driver, max SM clock)\n")
    out.append("| render | device | segments drawn | gpu_frame_ms | method passes ms | render data MiB |")
    out.append("| --- | --- | ---: | ---: | ---: | ---: |")
    names = sorted(p.stem for p in d.glob("*.json"))
    for n in names:
        j = load(d, n)
        hair = render_data(j) / MIB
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
        # The talk's pass is bench raster's first row; the raster pass's default is DEFAULT_RASTER.
        talk = next((v for k, v in rows.items() if k.startswith("rule64, flattened, sorted")), None)
        default = rows.get(DEFAULT_RASTER)
        # Diagnostic rows (bench raster's "diagnostic: ...") write no atlas: not variants.
        variants = {k: v for k, v in rows.items() if not k.startswith(("speed of light", "diagnostic"))}
        best = min(variants.items(), key=lambda kv: kv[1][0]) if variants else None
        if talk and best:
            text = f"the talk's pass {talk[1]:.3f}x; "
            if default:
                text += f"the default ({DEFAULT_RASTER}) {default[1]:.3f}x ({default[0]:.3f} ms); "
            text += f"fastest variant '{best[0]}' {best[1][1]:.3f}x ({best[1][0]:.3f} ms)"
            # Judged on the raster pass the frame runs (the default), against the replay of its
            # own order, as every bench row is; the replay of the faster order (the same
            # fragments, fewer collisions between neighbouring lanes) is the stricter bound.
            fastest_sol = min((v[0] for k, v in rows.items() if k.startswith("speed of light")), default=None)
            if default and fastest_sol:
                text += f"; the default against the faster order's replay ({fastest_sol:.3f} ms) {default[0] / fastest_sol:.3f}x"
            row(f"raster <= 1.5x speed of light ({scene})", text, (default or best[1])[1] <= 1.5)
        if scene == "hero":
            for rule in ["rule64", "rule32"]:
                naive = rows.get(f"{rule}, naive 2D loop, sorted + Morton")
                stacks = [v for k, v in rows.items() if k.startswith(f"{rule}, flattened + ") and "sorted + Morton" in k]
                if naive and stacks:
                    fast = min(s[0] for s in stacks)
                    row(f"flattening + request stack >= 1.5x faster than the naive loop (hero, {rule})",
                        f"naive {naive[0]:.3f} ms, fastest stack {fast:.3f} ms: {naive[0] / fast:.2f}x",
                        naive[0] / fast >= 1.5)
            # The talk's divergence work whole over the exact column spans (the flattened loop
            # whose lanes step hits only, and the subgroup's request stack), against the naive
            # loop in the same order of segments (bench raster since 2026-12-25g).
            for order in ["bucket-sorted only", "unsorted (cull order)"]:
                naive = rows.get(f"rule32, naive 2D loop, {order}")
                stack = rows.get(f"rule32, exact column spans + subgroup stack, {order}")
                spans = rows.get(f"rule32, flattened, exact column spans, {order}")
                if naive and stack:
                    text = f"naive {naive[0]:.3f} ms, spans + stack {stack[0]:.3f} ms: {naive[0] / stack[0]:.2f}x"
                    if spans:
                        text += f" (the spans without the stack {spans[0]:.3f} ms: {naive[0] / spans[0]:.2f}x)"
                    row(f"flattening + request stack >= 1.5x faster than the naive loop (hero, rule32, {order})", text,
                        naive[0] / stack[0] >= 1.5)
    j = load(d, "hero-simulation")
    if j:
        sim = pass_ms(j, "simulate")
        row("simulation <= 0.3 ms (hero, 65,536 strands)", f"{sim:.3f} ms", sim <= 0.3)
    for m in ["volume-raymarch", "probes"]:
        j = load(d, f"hero-{m}")
        if j:
            t = owner_ms(j, "method")
            row(f"{m} <= 2 ms on hero (all segments)", f"{t:.3f} ms", t <= 2.0)
        # Every segment drawn, the per-vertex passes on the visible ones only (issue 9 item 2).
        j = load(d, f"hero-culled-{m}")
        if j:
            t = owner_ms(j, "method")
            row(f"{m} <= 2 ms on hero (all segments, occlusion culling)", f"{t:.3f} ms (culling {owner_ms(j, 'effect:culling'):.3f} ms)",
                t <= 2.0)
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
    # At the cap: hero with LOD (its buffers sized to the 2M-segment cap), else all of hero.
    m = hl or h
    if m:
        hair = render_data(m)
        which = "hero with LOD" if m is hl else "hero, all segments"
        names = ", ".join(k for k in sorted(m["memory"]) if memory_class(m, k) == "render data")
        fmt = m.get("pipeline", {}).get("shaded_format", "float")  # reports before it had float only
        row(f"render data at the 2M cap <= 90 MB ({which}, shaded {fmt})", f"{hair / MB:.1f} MB ({names})",
            hair <= 90 * MB)
        # The other format of `shaded`: rgb9e5 in runs before it became the default, float after.
        for other_fmt in ("rgb9e5", "float"):
            o = load(d, f"hero-lod-{other_fmt}")
            if o:
                p = render_data(o)
                row(f"render data at the 2M cap <= 90 MB (hero with LOD, pipeline.shaded_format={other_fmt})",
                    f"{p / MB:.1f} MB; frame {o['gpu_frame_ms']:.3f} ms", p <= 90 * MB)
        out += memory_table(m, which)
    print("\n".join(out))


def rule_text(j, name, vertices):
    r = j.get("memory_rule", {}).get(name)
    if r is None:  # an older JSON: bytes per vertex where the size is a whole multiple
        b = j["memory"][name]
        return f"{b // vertices} B x vertex" if vertices and b >= vertices and b % vertices == 0 else ""
    return "" if r["unit"] == "bytes" else f"{r['bytes_each']} B x {r['count']:,} {r['unit']}"


def memory_table(j, which):
    """Every GPU buffer of a render, largest first: MiB, its size rule, who created it and its
    class; then each class's total."""
    vertices = j.get("shaded_vertices", {}).get("of", 0)
    owners = j.get("memory_owner", {})
    out = ["", f"## Memory per buffer ({which})", "",
           f"{j['segments']:,} segments drawn. The talk's render data: 62 MB (low spec), 90 MB (high spec).", "",
           "| buffer | MiB | size rule | owner | class |", "| --- | ---: | --- | --- | --- |"]
    offsets, heap = aliased(j)
    for name, b in sorted(j["memory"].items(), key=lambda kv: -kv[1]):
        shared = f" (in the transient heap at {offsets[name] / MIB:.2f} MiB)" if name in offsets else ""
        out.append(f"| {name} | {b / MIB:.2f} | {rule_text(j, name, vertices)}{shared} | {owners.get(name, '')} | "
                   f"{memory_class(j, name)} |")
    if offsets:
        out.append(f"| transient heap | {heap / MIB:.2f} | the {len(offsets)} buffers above that share it, by "
                   f"lifetime | pipeline | {memory_class(j, next(iter(offsets)))} |")
    for cls in ["render data", "groom data", "frame image"]:
        total = class_bytes(j, cls)
        if total:
            out.append(f"| **{cls}** | {total / MIB:.2f} ({total / MB:.1f} MB) | | | |")
    everything = heap + sum(v for k, v in j["memory"].items() if k not in offsets)
    out.append(f"| **all buffers** | {everything / MIB:.2f} | | | |")
    return out


if __name__ == "__main__":
    if len(sys.argv) != 2 or not Path(sys.argv[1]).is_dir():
        sys.exit("usage: targets_table.py DIR (the targets/ folder of experiments/device/targets.sh)")
    main(Path(sys.argv[1]))
