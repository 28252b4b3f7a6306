#!/usr/bin/env python3
"""Summarizes a crosscheck.sh run: error against each renderer's own long render as a
function of samples and time, the time each needs to reach a relMSE, and how the two long
renders agree. Plain Python (no numpy), reads the JSON files crosscheck.sh wrote.

    analyze.py WORK OUT.json --spp 4 8 ... --long 4096 [--target 0.01]
"""
import argparse
import json
import os
import statistics
import sys


def load(path):
    if not os.path.exists(path):
        sys.exit(f"{path}: missing (did crosscheck.sh finish?)")
    with open(path) as fh:
        return json.load(fh)


def cpu_txt(path):
    """bash `time` with TIMEFORMAT='%U %S %R': user, sys, real seconds."""
    with open(path) as fh:
        fields = fh.read().split()
    if len(fields) < 3:
        sys.exit(f"{path}: expected 'user sys real'")
    u, s, r = (float(x) for x in fields[-3:])
    return u + s, r


def ours_run(work, name):
    d = os.path.join(work, "ours", name)
    ref = load(os.path.join(d, "reference.json"))
    cpu, real = cpu_txt(os.path.join(d, "cpu.txt"))
    return {"spp": ref["spp"], "wall_s": ref["time_s"] + ref["build_s"], "sampling_wall_s": ref["time_s"],
            "cpu_s": cpu, "process_wall_s": real}


def cycles_run(work, name):
    st = load(os.path.join(work, "cycles", name, "stats.json"))
    return {"spp": st["spp"], "wall_s": st["render_s"], "sampling_wall_s": st["sampling_s"],
            "cpu_s": st["render_cpu_s"]}


def robust_linear_fit(xs, ys):
    """y = a + b x by Theil-Sen (median of pairwise slopes): one run slowed by a busy
    machine does not move it, unlike least squares."""
    slopes = [(ys[j] - ys[i]) / (xs[j] - xs[i]) for i in range(len(xs)) for j in range(i + 1, len(xs))
              if xs[j] != xs[i]]
    b = statistics.median(slopes)
    return statistics.median(y - b * x for x, y in zip(xs, ys)), b


def error_constant(series, long_spp):
    """relMSE ~ C / spp for a converging Monte Carlo estimate. Against a long render of the
    same renderer the measured value is about C/spp + C/long, so C = m spp / (1 + spp/long).
    The median over spp >= 16 avoids the low-sample regime."""
    cs = [r["relmse"] * r["spp"] / (1 + r["spp"] / long_spp) for r in series if r["spp"] >= 16]
    return statistics.median(cs) if cs else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("work")
    ap.add_argument("out")
    ap.add_argument("--spp", type=int, nargs="+", required=True)
    ap.add_argument("--long", type=int, required=True)
    ap.add_argument("--target", type=float, default=0.01)
    a = ap.parse_args()

    summary = {"target_relmse": a.target, "long_spp": a.long, "renderers": {}}
    for name, run in (("ours", ours_run), ("cycles", cycles_run)):
        series = []
        for spp in a.spp:
            r = run(a.work, str(spp))
            e = load(os.path.join(a.work, name, str(spp), "vs_own.json"))
            r.update(relmse=e["relmse"], flip=e["flip"])
            if name == "cycles":
                x = load(os.path.join(a.work, name, str(spp), "vs_ours.json"))
                r.update(relmse_vs_ours_long=x["relmse"], flip_vs_ours_long=x["flip"])
            series.append(r)
        long_run = run(a.work, "long")
        c = error_constant(series, a.long)
        spp_needed = c / a.target
        fits = {}
        for key in ("cpu_s", "wall_s"):
            pts = [(r["spp"], r[key]) for r in series + [long_run]]
            fa, fb = robust_linear_fit([p[0] for p in pts], [p[1] for p in pts])
            fits[key] = {"fixed_s": fa, "per_spp_s": fb, "to_target_s": fa + fb * spp_needed}
        summary["renderers"][name] = {"series": series, "long": long_run, "error_constant": c,
                                      "spp_to_target": spp_needed, "time_fits": fits}

    o, cy = summary["renderers"]["ours"], summary["renderers"]["cycles"]
    for key in ("cpu_s", "wall_s"):
        summary[f"time_ratio_ours_over_cycles_{key}"] = (
            o["time_fits"][key]["to_target_s"] / cy["time_fits"][key]["to_target_s"])
    lv = load(os.path.join(a.work, "long_cycles_vs_ours.json"))
    lp = load(os.path.join(a.work, "long_plus_alpha_vs_ours.json"))
    # With no systematic difference, the two long renders differ by their noise alone.
    noise = o["error_constant"] / a.long + cy["error_constant"] / a.long
    summary["long_vs_long"] = {"relmse": lv["relmse"], "flip": lv["flip"], "smape": lv["smape"], "rmse": lv["rmse"],
                               "noise_only_relmse": noise}
    summary["long_plus_alpha_vs_ours"] = {"spp": a.long // 4, "relmse": lp["relmse"], "flip": lp["flip"],
                                          "smape": lp["smape"],
                                          "noise_only_relmse": o["error_constant"] / a.long +
                                          cy["error_constant"] / (a.long // 4)}
    stats_path = os.path.join(a.work, "image_stats.json")
    if os.path.exists(stats_path):
        summary["image_means"] = load(stats_path)
    with open(a.out, "w") as fh:
        json.dump(summary, fh, indent=2)

    print(f"| spp | ours relMSE | ours CPU s | ours wall s | Cycles relMSE | Cycles CPU s | Cycles wall s | Cycles vs ours-long relMSE |")
    print("|---|---|---|---|---|---|---|---|")
    for r_o, r_c in zip(o["series"], cy["series"]):
        print(f"| {r_o['spp']} | {r_o['relmse']:.4g} | {r_o['cpu_s']:.2f} | {r_o['wall_s']:.2f} | {r_c['relmse']:.4g} | "
              f"{r_c['cpu_s']:.2f} | {r_c['wall_s']:.2f} | {r_c['relmse_vs_ours_long']:.4g} |")
    for n, r in (("ours", o), ("cycles", cy)):
        f = r["time_fits"]
        print(f"{n}: relMSE*spp = {r['error_constant']:.4g}; spp to {a.target}: {r['spp_to_target']:.0f}; "
              f"CPU {f['cpu_s']['fixed_s']:.2f} s + {f['cpu_s']['per_spp_s']:.4f} s/spp -> {f['cpu_s']['to_target_s']:.2f} s; "
              f"wall {f['wall_s']['fixed_s']:.2f} s + {f['wall_s']['per_spp_s']:.4f} s/spp -> {f['wall_s']['to_target_s']:.2f} s")
    print(f"time to relMSE {a.target}, ours / Cycles: CPU {summary['time_ratio_ours_over_cycles_cpu_s']:.3f}, "
          f"wall {summary['time_ratio_ours_over_cycles_wall_s']:.3f}")
    print(f"long vs long: {json.dumps(summary['long_vs_long'])}")
    print(f"Cycles Offset=+alpha ({a.long // 4} spp) vs ours long: {json.dumps(summary['long_plus_alpha_vs_ours'])}")


main()
