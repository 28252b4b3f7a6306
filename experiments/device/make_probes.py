#!/usr/bin/env python3
"""Builds the leave-one-out timing probes of the simulation and the rasterizer (issue 9):
shader sets in which one stage of `simulate`'s wavefront or of `raster` is left out, so that
timing each against the unchanged set places time inside one kernel without hardware
counters (Nsight Compute does not read Vulkan kernels). The probes patch the shaders of
commit 11acfcb, the version they were timed against (results/perf/h200-2026-12-24g/), and
are for timing only: their results are wrong by design.

    make_probes.py OUT_DIR     # run in the repository, after a build (build/generated/)

OUT_DIR/<probe>/ gets the probe's .spv files (copy them over a full shader folder):
  p1  simulate: no collisions (collide() skipped)          p2  no sim_pos / sim_vel stores
  p4  no `positions` stores                                p8  no shuffles (each lane its own emission)
  p7  p1 + p2 + p4                                         p15 p7 + p8
  r1  raster: hits found, no fragment writes               r3  raster: setup only, no pixel loop
"""
import pathlib
import subprocess
import sys
import tempfile

COMMIT = "11acfcb"
SIM = "stages/simulate_wavefront.glsl"
RASTER = "stages/raster.comp.glsl"


SHUFFLES = ("            vec3 up_x = subgroupShuffleUp(em_x, 1u), up_v = subgroupShuffleUp(em_v, 1u);\n"
            "            float up_len = subgroupShuffleUp(em_len, 1u), up_r = subgroupShuffleUp(em_r, 1u);\n")
# (old, new) text of each file: every probe's code behind its macro, 0 leaving the shader as it is.
EDITS = {
    SIM: [
        ("void simulate_wavefront() {", "#ifndef SIM_PROBE\n#define SIM_PROBE 0\n#endif\nvoid simulate_wavefront() {"),
        ("if (!(skip_test && cur.d_pred", "if ((SIM_PROBE & 1) == 0 && !(skip_test && cur.d_pred"),
        ("                sim_pos[dst + first + u] = vec4(em_x, em_len);\n                sim_vel[dst + first + u] = vec4(em_v, em_r);\n",
         "                if ((SIM_PROBE & 2) == 0) {\n                sim_pos[dst + first + u] = vec4(em_x, em_len);\n"
         "                sim_vel[dst + first + u] = vec4(em_v, em_r);\n                }\n"),
        ("if (last_round && prm.flags.x == 1u) positions[first + u]",
         "if ((SIM_PROBE & 4) == 0 && last_round && prm.flags.x == 1u) positions[first + u]"),
        (SHUFFLES, "#if (SIM_PROBE & 8) != 0\n            vec3 up_x = em_x, up_v = em_v;\n            float up_len = em_len, up_r = em_r;\n"
                   "#else\n" + SHUFFLES + "#endif\n"),
    ],
    # The raster probes keep a store the compiler cannot prove dead, so the work before it stays.
    RASTER: [
        ("struct Pending {", "#ifndef RASTER_PROBE\n#define RASTER_PROBE 0\n#endif\nstruct Pending {"),
        ("void fragment(ivec2 pix, PixelSample s) {\n    if (!s.hit) return;\n",
         "void fragment(ivec2 pix, PixelSample s) {\n    if (!s.hit) return;\n"
         "    if (RASTER_PROBE == 1) { if (s.depth16 == 0xFFFFFFFFu) atlas[0] = 0u; return; }\n"),
        ("    if (seg != NO_SEGMENT) setup_segment(seg);\n",
         "    if (seg != NO_SEGMENT) setup_segment(seg);\n    if (RASTER_PROBE == 3) { if (g_n == -5) atlas[0] = 0u; return; }\n"),
    ],
}


def patch_file(src: pathlib.Path, rel: str) -> None:
    p = src / rel
    s = p.read_text()
    for old, new in EDITS[rel]:
        if old not in s:
            sys.exit(f"make_probes.py: {rel}: the text to patch is not there (shaders of {COMMIT} expected)")
        s = s.replace(old, new, 1)
    p.write_text(s)


def compile_set(src: pathlib.Path, out: pathlib.Path, shaders: list, define: str) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for name in shaders:
        got = subprocess.run(["glslangValidator", "-V", "--target-env", "vulkan1.2", "-S", "comp", f"-D{define}",
                              f"-I{src}", "-Ibuild/generated", "-o", str(out / f"{name}.spv"),
                              str(src / "stages" / f"{name}.comp.glsl")], capture_output=True, text=True)
        if got.returncode != 0:
            sys.exit(f"make_probes.py: {name} with -D{define} failed to compile:\n{got.stdout}{got.stderr}")


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    if not pathlib.Path("build/generated").is_dir():
        sys.exit("make_probes.py: build/generated/ not found: build first (bash .ci/setup.sh)")
    out = pathlib.Path(sys.argv[1])
    with tempfile.TemporaryDirectory() as tmp:
        got = subprocess.run(["git", "archive", COMMIT, "shaders"], capture_output=True)
        if got.returncode != 0:
            sys.exit(f"make_probes.py: git archive {COMMIT} failed (run in the repository, with its history): "
                     f"{got.stderr.decode(errors='replace').strip()}")
        tar = got.stdout
        subprocess.run(["tar", "-x", "-C", tmp], input=tar, check=True)
        src = pathlib.Path(tmp) / "shaders"
        patch_file(src, SIM)
        patch_file(src, RASTER)
        for bits in (1, 2, 4, 8, 7, 15):
            compile_set(src, out / f"p{bits}", ["simulate", "simulate_sdf_image"], f"SIM_PROBE={bits}")
        for r in (1, 3):
            compile_set(src, out / f"r{r}", ["raster"], f"RASTER_PROBE={r}")
    print(f"probes in {out}: " + " ".join(sorted(d.name for d in out.iterdir())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
