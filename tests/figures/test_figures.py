#!/usr/bin/env python3
"""Tests of experiments/figures/plot_accuracy.py, experiments/figures/plot_baked_motion.py and
experiments/summarize.py.

Run: python3 tests/figures/test_figures.py     (plain unittest; needs python3-matplotlib and
python3-numpy). Builds small, obviously synthetic results folders in a temporary directory
(never under results/), runs both scripts on them and checks what they write.
Set KEEP_FIGURE_TEST_OUTPUT=DIR to keep the synthetic folder (DIR/synthetic) for a look.
"""
import csv
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True
REPO = pathlib.Path(__file__).resolve().parents[2]
PLOT = REPO / "experiments" / "figures" / "plot_accuracy.py"
SUMMARIZE = REPO / "experiments" / "summarize.py"
PLOT_MOTION = REPO / "experiments" / "figures" / "plot_baked_motion.py"
PLOT_REBAKE = REPO / "experiments" / "figures" / "plot_dynamic_rebake.py"
PLOT_SCALING = REPO / "experiments" / "figures" / "plot_scaling.py"
TARGETS_TABLE = REPO / "experiments" / "figures" / "targets_table.py"
COMPARE_CROPS = REPO / "experiments" / "figures" / "compare_crops.py"
sys.path.insert(0, str(PLOT.parent))

try:
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # fail loudly: a skipped figure test would look like a passing one
    sys.exit(f"{e}: these tests need matplotlib and numpy (Debian: python3-matplotlib python3-numpy), "
             f"which {sys.executable} cannot import")

import plot_accuracy  # noqa: E402

COLUMNS = plot_accuracy.COLUMNS
DEVICE = "Synthetic GPU 9000 (test data)"
CROP = (24, 16)  # w, h of the synthetic crops
NOISE_A = 0.001

# Scene synthetic-a has a path reference (noise 0.001); synthetic-b has none.
# (method, params, frame_ms, relmse_vis, relmse_path, t_mae)
ROWS_A = [
    ("unshadowed", "default", 1.0, 0.05, 0.08, 0.20),
    ("alpha", "a=1", 2.0, 0.010, 0.0015, 0.05),   # below noise (0.0015 < 2 * 0.001)
    ("alpha", "a=2", 4.0, 0.012, 0.0012, 0.03),   # vis: dominated by a=1; below noise
    ("alpha", "a=3", 8.0, 0.002, 0.0030, 0.01),
    ("beta", "b=1", 3.0, 0.004, 0.0025, 0.04),
    ("beta", "b=2", 3.0, 0.004, 0.0040, 0.06),    # vis: identical to b=1 (a tie: both kept)
    ("beta", "b=3", 16.0, 0.0, 0.0028, 0.0),      # zero error: must survive the log axis
]
ROWS_B = [
    ("unshadowed", "default", 1.0, 0.05, None, 0.20),
    ("beta", "b=1", 2.0, 0.02, None, 0.06),
    ("alpha", "a=1", 5.0, 0.01, None, 0.02),
    ("alpha", "a=2", 6.0, 0.03, None, 0.01),      # vis: dominated by a=1 and b=1
]
EXPECTED_FRONT = {
    ("synthetic-a", "vis"): {"unshadowed default", "alpha a=1", "beta b=1", "beta b=2", "alpha a=3", "beta b=3"},
    ("synthetic-a", "path"): {"unshadowed default", "alpha a=1", "alpha a=2"},
    ("synthetic-a", "transmittance"): {"unshadowed default", "alpha a=1", "beta b=1", "alpha a=2",
                                       "alpha a=3", "beta b=3"},
    ("synthetic-b", "vis"): {"unshadowed default", "beta b=1", "alpha a=1"},
    ("synthetic-b", "transmittance"): {"unshadowed default", "beta b=1", "alpha a=1", "alpha a=2"},
}


def stem(scene, method, params):
    return plot_accuracy.file_part(f"{scene}_{method}_{params}")


def crop_pixels(seed):
    """A distinct random 8-bit RGB crop, so the test can find it pixel for pixel in the grid."""
    rng = np.random.default_rng(seed)
    return rng.integers(0, 256, size=(CROP[1], CROP[0], 3), dtype=np.uint8)


def save_png(path, pixels):
    plt.imsave(path, pixels)


def t_hist(mae, bias, pairs=1000):
    """40 synthetic counts on [-1, 1], most pairs in the bin of the bias, a tail of size ~mae."""
    counts = [0] * 40
    centre = min(39, max(0, int((bias + 1) / 0.05)))
    tail = min(39, max(0, int((bias + mae * 4 + 1) / 0.05)))
    counts[tail] += pairs // 10
    counts[centre] += pairs - pairs // 10
    return ";".join(map(str, counts))


def make_results(folder, missing_heatmap=("synthetic-b", "alpha", "a=1")):
    """Writes a synthetic results folder; returns {(scene, method, params): seed of its crop}."""
    folder = pathlib.Path(folder)
    (folder / "images").mkdir(parents=True, exist_ok=True)
    seeds, lines = {}, []
    for scene, rows in (("synthetic-a", ROWS_A), ("synthetic-b", ROWS_B)):
        for method, params, ms, vis, path, mae in rows:
            seed = len(seeds) + 1
            seeds[(scene, method, params)] = seed
            s = stem(scene, method, params)
            save_png(folder / "images" / f"{s}.png", crop_pixels(seed))
            if (scene, method, params) != missing_heatmap:
                save_png(folder / "images" / f"{s}_heatmap.png", crop_pixels(1000 + seed))
            bias = mae if method == "unshadowed" else -mae / 2
            has_path = path is not None
            lines.append({
                "scene": scene, "method": method, "params": params, "device": DEVICE,
                "width": 64, "height": 48, "lod": 0, "vertices": 1200, "segments": 1000,
                "timed_frames": 5, "warmup_frames": 2, "frame_ms": ms,
                "method_ms": 0 if method == "unshadowed" else ms - 0.5,
                "method_memory_bytes": 0 if method == "unshadowed" else 3 * 2**20,
                "memory_bytes": 10 * 2**20, "offline_s": 0,
                "rmse_path": path * 2 if has_path else "", "relmse_path": path if has_path else "",
                "smape_path": path if has_path else "", "flip_path": 0.1 if has_path else "",
                "path_noise": NOISE_A if has_path else "",
                "path_below_noise": int(path < 2 * NOISE_A) if has_path else "",
                "rmse_vis": vis * 2, "relmse_vis": vis, "smape_vis": vis, "flip_vis": "",
                "t_mae": mae, "t_p95": min(1, mae * 3), "t_bias": bias, "t_pairs": 1000,
                "t_hist": t_hist(mae, bias),
                "passes": "raster=0.5;shade=0.25" + ("" if method == "unshadowed" else f";{method}={ms - 0.75:g}"),
                "image": f"{s}.png", "heatmap": f"{s}_heatmap.png",
            })
    write_csv(folder / "results.csv", lines)
    save_png(folder / "images" / "synthetic-a_reference-visibility.png", crop_pixels(5000))
    save_png(folder / "images" / "synthetic-a_reference-path.png", crop_pixels(5001))
    save_png(folder / "images" / "synthetic-b_reference-visibility.png", crop_pixels(5002))
    manifest = {
        "config": "synthetic-test-config.json", "device": DEVICE,
        "scenes": [
            {"label": "synthetic-a", "file": "synthetic-a.json", "width": 64, "height": 48,
             "crop": [8, 8, CROP[0], CROP[1]],
             "reference_visibility_image": "synthetic-a_reference-visibility.png",
             "reference_path_image": "synthetic-a_reference-path.png", "path_noise": NOISE_A,
             "path_spp": 16, "path_batches": 4, "exact_visibility_s": 0.5},
            {"label": "synthetic-b", "file": "synthetic-b.json", "width": 64, "height": 48,
             "crop": [8, 8, CROP[0], CROP[1]],
             "reference_visibility_image": "synthetic-b_reference-visibility.png",
             "path_noise": None, "exact_visibility_s": 0.5},
        ],
    }
    (folder / "manifest.json").write_text(json.dumps(manifest, indent=2))
    return seeds


def write_csv(path, lines, columns=COLUMNS):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for line in lines:
            w.writerow(line)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def run(script, folder):
    return subprocess.run([sys.executable, str(script), str(folder)], capture_output=True, text=True,
                          timeout=300)


def find_block(haystack, needle):
    """Whether needle (h, w, 3 uint8) occurs exactly, unresampled, somewhere in haystack."""
    h, w = needle.shape[:2]
    ys, xs = np.nonzero(np.all(haystack == needle[0, 0], axis=-1))
    for y, x in zip(ys, xs):
        if y + h <= haystack.shape[0] and x + w <= haystack.shape[1] and \
                np.array_equal(haystack[y:y + h, x:x + w], needle):
            return True
    return False


def as_uint8(img):
    return np.round(img[..., :3] * 255).astype(np.uint8) if img.dtype.kind == "f" else img[..., :3]


def markdown_table(text, scene):
    """Rows of the Markdown table under '## scene', as dicts by header."""
    block = text.split(f"## {scene}\n", 1)[1].split("\n## ", 1)[0]
    lines = [l for l in block.splitlines() if l.startswith("|")]
    split = lambda l: [c.strip() for c in re.split(r"(?<!\\)\|", l.strip())[1:-1]]
    head = split(lines[0])
    return [dict(zip(head, split(l))) for l in lines[2:]]


class ParetoFront(unittest.TestCase):
    def front(self, pts):
        return plot_accuracy.pareto_front(pts)

    def test_dominated_points_are_excluded(self):
        pts = [(1, 10), (2, 5), (3, 7), (4, 1), (5, 1), (0.5, 20), (2.5, 5)]
        # (3,7) by (2,5); (5,1) by (4,1): same error, slower; (2.5,5) by (2,5)
        self.assertEqual(self.front(pts), [5, 0, 1, 3])

    def test_identical_points_are_both_kept(self):
        self.assertEqual(self.front([(1, 2), (1, 2), (3, 1)]), [0, 1, 2])

    def test_same_time_keeps_the_more_accurate(self):
        self.assertEqual(self.front([(1, 3), (1, 2), (1, 4)]), [1])

    def test_zero_error_and_single_and_empty(self):
        self.assertEqual(self.front([(5, 0.0), (1, 0.5), (6, 0.0)]), [1, 0])
        self.assertEqual(self.front([(1, 1)]), [0])
        self.assertEqual(self.front([]), [])

    def test_sorted_by_time(self):
        pts = [(9, 0.1), (1, 0.9), (5, 0.5)]
        self.assertEqual(self.front(pts), [1, 2, 0])


class PointStyle(unittest.TestCase):
    def test_hollow_only_within_noise_and_only_against_the_path_reference(self):
        row = {"path_below_noise": 1, "relmse_path": 0.001, "relmse_vis": 0.01, "t_mae": 0.0}
        self.assertEqual(plot_accuracy.point_style(row, "path"), (True, False))
        self.assertEqual(plot_accuracy.point_style(row, "vis"), (False, False))
        self.assertEqual(plot_accuracy.point_style(row, "transmittance"), (False, True))  # 0: at the floor
        for below in (0, None):
            self.assertEqual(plot_accuracy.point_style(dict(row, path_below_noise=below), "path"), (False, False))


class Scripts(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        keep = os.environ.get("KEEP_FIGURE_TEST_OUTPUT")
        cls.tmp = pathlib.Path(keep) if keep else pathlib.Path(tempfile.mkdtemp(prefix="strandlab-figures-"))
        cls.folder = cls.tmp / "synthetic"
        if cls.folder.exists():
            shutil.rmtree(cls.folder)
        cls.seeds = make_results(cls.folder)
        cls.plot = run(PLOT, cls.folder)
        cls.summary = run(SUMMARIZE, cls.folder)
        cls.keep = bool(keep)

    @classmethod
    def tearDownClass(cls):
        if not cls.keep:
            shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_plot_succeeds_and_writes_every_file(self):
        self.assertEqual(self.plot.returncode, 0, self.plot.stderr)
        plots = self.folder / "plots"
        for name in ["synthetic-a_error_vs_time.png", "synthetic-b_error_vs_time.png",
                     "synthetic-a_transmittance_error.png", "synthetic-b_transmittance_error.png",
                     "image_grid.png", "pareto.csv"]:
            self.assertTrue((plots / name).is_file(), name)
            self.assertGreater((plots / name).stat().st_size, 100, name)

    def test_missing_image_is_a_warning(self):
        self.assertEqual(self.plot.returncode, 0, self.plot.stderr)
        self.assertIn("warning", self.plot.stderr)
        self.assertIn("synthetic-b_alpha_a_1_heatmap.png", self.plot.stderr)

    def test_scene_without_path_reference_has_no_path_panel(self):
        a = plt.imread(self.folder / "plots" / "synthetic-a_error_vs_time.png")
        b = plt.imread(self.folder / "plots" / "synthetic-b_error_vs_time.png")
        self.assertEqual(a.shape[0], b.shape[0])
        self.assertAlmostEqual(b.shape[1] / a.shape[1], 2 / 3, delta=0.02)  # two panels of three

    def test_pareto_csv_holds_exactly_the_front(self):
        rows = read_csv(self.folder / "plots" / "pareto.csv")
        got = {}
        for r in rows:
            got.setdefault((r["scene"], r["reference"]), []).append(r)
        self.assertEqual(set(got), set(EXPECTED_FRONT))
        for key, expected in EXPECTED_FRONT.items():
            names = [f"{r['method']} {r['params']}" for r in got[key]]
            self.assertEqual(sorted(names), sorted(expected), key)
            times = [float(r["frame_ms"]) for r in got[key]]
            self.assertEqual(times, sorted(times), key)
        below = {r["params"]: r["path_below_noise"] for r in got[("synthetic-a", "path")]}
        self.assertEqual(below, {"default": "0", "a=1": "1", "a=2": "1"})

    def test_image_grid_shows_the_best_crops_unresampled(self):
        grid = as_uint8(plt.imread(self.folder / "plots" / "image_grid.png"))
        s = self.seeds
        # Most accurate by relmse_vis: alpha a=3 (a), beta b=3 (a), alpha a=1 (b), beta b=1 (b).
        for key in [("synthetic-a", "unshadowed", "default"), ("synthetic-a", "alpha", "a=3"),
                    ("synthetic-a", "beta", "b=3"), ("synthetic-b", "alpha", "a=1"),
                    ("synthetic-b", "beta", "b=1")]:
            self.assertTrue(find_block(grid, crop_pixels(s[key])), f"crop of {key}")
        for key in [("synthetic-a", "alpha", "a=3"), ("synthetic-a", "beta", "b=3")]:
            self.assertTrue(find_block(grid, crop_pixels(1000 + s[key])), f"heatmap of {key}")
        for seed in (5000, 5001, 5002):
            self.assertTrue(find_block(grid, crop_pixels(seed)), f"reference crop {seed}")
        for key in [("synthetic-a", "alpha", "a=1"), ("synthetic-a", "beta", "b=1"),
                    ("synthetic-b", "alpha", "a=2")]:
            self.assertFalse(find_block(grid, crop_pixels(s[key])), f"{key} is not its method's best")

    def test_summary_marks_the_right_rows(self):
        self.assertEqual(self.summary.returncode, 0, self.summary.stderr)
        out = self.summary.stdout
        for scene, rows in (("synthetic-a", ROWS_A), ("synthetic-b", ROWS_B)):
            table = markdown_table(out, scene)
            self.assertEqual(len(table), len(rows))
            times = [float(r["frame ms"]) for r in table]
            self.assertEqual(times, sorted(times))
            on_front = {f"{r['method']} {r['params']}" for r in table if r["Pareto (vs exact)"] == "yes"}
            self.assertEqual(on_front, EXPECTED_FRONT[(scene, "vis")])
            noisy = {f"{r['method']} {r['params']}" for r in table if "(noise)" in r["relMSE vs path"]}
            self.assertEqual(noisy, {"alpha a=1", "alpha a=2"} if scene == "synthetic-a" else set())
        b = markdown_table(out, "synthetic-b")
        self.assertTrue(all(r["relMSE vs path"] == "-" for r in b))
        a = {f"{r['method']} {r['params']}": r for r in markdown_table(out, "synthetic-a")}
        self.assertEqual(a["alpha a=3"]["method MiB"], "3.0")
        self.assertEqual(a["alpha a=3"]["T bias"], "-0.0050")
        self.assertIn(DEVICE, out)
        self.assertIn("64x48", out)
        self.assertIn("median of 5 timed frames after 2 warm-up frames", out)
        self.assertIn(str(self.folder / "plots" / "image_grid.png"), out)


class BadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = pathlib.Path(tempfile.mkdtemp(prefix="strandlab-figures-bad-"))
        make_results(self.tmp)
        self.lines = read_csv(self.tmp / "results.csv")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def both(self, *must_mention):
        for script in (PLOT, SUMMARIZE):
            p = run(script, self.tmp)
            self.assertNotEqual(p.returncode, 0, f"{script.name} accepted it")
            self.assertNotIn("Traceback", p.stderr, script.name)
            for word in must_mention:
                self.assertIn(word, p.stderr, f"{script.name}: {p.stderr}")
        self.assertFalse((self.tmp / "plots" / "image_grid.png").exists())

    def test_missing_column(self):
        write_csv(self.tmp / "results.csv", self.lines, [c for c in COLUMNS if c != "t_mae"])
        self.both("missing column", "t_mae")

    def test_malformed_number(self):
        self.lines[2]["frame_ms"] = "fast"
        write_csv(self.tmp / "results.csv", self.lines)
        self.both("line 4", "frame_ms", "'fast'")

    def test_non_finite_number(self):
        self.lines[0]["relmse_vis"] = "nan"
        write_csv(self.tmp / "results.csv", self.lines)
        self.both("line 2", "relmse_vis")

    def test_short_histogram(self):
        self.lines[1]["t_hist"] = ";".join(["1"] * 39)
        write_csv(self.tmp / "results.csv", self.lines)
        self.both("line 3", "t_hist", "39")

    def test_repeated_configuration_the_later_row_counts(self):
        # As after re-measuring a scene with --append: a warning, and the later row is used.
        again = dict(self.lines[3], frame_ms=0.25)  # synthetic-a alpha a=3, now the fastest
        write_csv(self.tmp / "results.csv", self.lines + [again])
        for script in (PLOT, SUMMARIZE):
            p = run(script, self.tmp)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertIn(f"line {len(self.lines) + 2}", p.stderr)
            self.assertIn("repeats line 5", p.stderr)
        table = markdown_table(p.stdout, "synthetic-a")
        self.assertEqual(len(table), len(ROWS_A))
        self.assertEqual((table[0]["method"], table[0]["params"], table[0]["frame ms"]), ("alpha", "a=3", "0.250"))

    def test_both_lods_of_a_configuration_are_two_configurations(self):
        lod1 = dict(self.lines[-1], lod=1, frame_ms=0.5, segments=500)
        write_csv(self.tmp / "results.csv", self.lines + [lod1])
        for script in (PLOT, SUMMARIZE):
            p = run(script, self.tmp)
            self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("| alpha | a=2 lod=1 | 0.500 |", p.stdout)
        self.assertIn("| alpha | a=2 lod=0 | 6.000 |", p.stdout)
        front = [r for r in read_csv(self.tmp / "plots" / "pareto.csv") if r["scene"] == "synthetic-b"]
        self.assertIn(("alpha", "a=2", "1"), {(r["method"], r["params"], r["lod"]) for r in front})

    def test_missing_and_empty_results(self):
        (self.tmp / "results.csv").unlink()
        self.both("results.csv", "not found")
        (self.tmp / "results.csv").write_text("")
        self.both("results.csv", "empty")
        write_csv(self.tmp / "results.csv", [])
        self.both("results.csv", "no data rows")


class RenderReports(unittest.TestCase):
    def test_summarize_still_reads_a_folder_of_render_reports(self):
        # experiments/run.sh summarizes `strandlab render` JSONs (no results.csv) with the same script.
        with tempfile.TemporaryDirectory(prefix="strandlab-figures-render-") as tmp:
            report = {"scene": {"name": "synthetic", "resolution": [64, 48]}, "device": DEVICE, "method": "alpha",
                      "frame_ms": 2.5, "passes": [{"name": "raster", "ms": 1.0}, {"name": "alpha", "ms": 1.5}],
                      "memory_total_bytes": 2**20, "segments": 1000,
                      "pipeline": {"timed_frames": 3, "warmup_frames": 1}}
            (pathlib.Path(tmp) / "alpha.json").write_text(json.dumps(report))
            p = run(SUMMARIZE, tmp)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertIn("| alpha | 2.50 | 1.00 | 1.50 | 1.0 | 1000 |", p.stdout)


def make_motion_results(folder):
    """A synthetic `strandlab baked-motion` folder: a skinned scene (root = strand) and a wind
    scene (root = world) with 4 frames each, and the means the script must print."""
    header = ["scene", "frame", "mean_displacement_m", "max_displacement_m"] + \
        [f"{st}_{n}" for st in ("mae", "p95", "bias") for n in ("world", "strand", "root", "rebaked")] + \
        ["pairs", "exact_s", "rebake_s", "positions_mismatch_m"]
    scenes = []
    for name, effects, same in (("synthetic-turn", ["skinning"], {"root": "strand"}),
                                ("synthetic-wind", ["wind"], {"root": "world"})):
        rows = []
        for f in range(4):
            r = {k: "" for k in header}
            r.update(scene=name, frame=f, mean_displacement_m=0.01 * f, max_displacement_m=0.02 * f,
                     mae_world=0.1 + 0.02 * f, mae_strand=0.1 + 0.005 * f, mae_rebaked=0.1, pairs=100,
                     exact_s=1.0, rebake_s=1.0, positions_mismatch_m=0)
            rows.append(r)
        with open(folder / f"{name}.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=header)
            w.writeheader()
            w.writerows(rows)
        scenes.append({"scene": name, "effects": effects, "same_as": same, "csv": f"{name}.csv", "device": DEVICE})
    (folder / "summary.json").write_text(json.dumps({"rays": 32, "order": 2, "scenes": scenes}))


class MotionPlot(unittest.TestCase):
    def setUp(self):
        self.tmp = pathlib.Path(tempfile.mkdtemp(prefix="strandlab-figures-motion-"))
        make_motion_results(self.tmp)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_plot_and_means(self):
        p = run(PLOT_MOTION, self.tmp)
        self.assertEqual(p.returncode, 0, p.stderr)
        png = self.tmp / "plots" / "baked_motion.png"
        self.assertTrue(png.is_file())
        img = plt.imread(png)
        self.assertGreater(img.shape[1], img.shape[0])  # one panel per scene, side by side
        # world 0.1 + 0.02 f over f = 0..3: 0.13; strand 0.1075; the duplicate root is not listed.
        self.assertIn("synthetic-turn: mean MAE over 4 frames: world 0.1300, strand 0.1075, rebaked 0.1000",
                      p.stdout)
        self.assertIn("synthetic-wind: mean MAE over 4 frames: world 0.1300, strand 0.1075, rebaked 0.1000",
                      p.stdout)

    def test_bad_input_names_the_file(self):
        lines = read_csv(self.tmp / "synthetic-wind.csv")
        lines[1]["mae_strand"] = "low"
        with open(self.tmp / "synthetic-wind.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(lines[0].keys()))
            w.writeheader()
            w.writerows(lines)
        p = run(PLOT_MOTION, self.tmp)
        self.assertNotEqual(p.returncode, 0)
        self.assertNotIn("Traceback", p.stderr)
        self.assertIn("synthetic-wind.csv line 3", p.stderr)
        self.assertIn("'low'", p.stderr)
        (self.tmp / "synthetic-turn.csv").unlink()
        p = run(PLOT_MOTION, self.tmp)
        self.assertIn("synthetic-turn.csv", p.stderr)
        (self.tmp / "summary.json").unlink()
        p = run(PLOT_MOTION, self.tmp)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("summary.json", p.stderr)
        self.assertFalse((self.tmp / "plots" / "baked_motion.png").exists())


def make_rebake_results(folder):
    """A synthetic `strandlab baked-motion --rebake-budget 10 --rebake-budget 40 --no-rebake`
    folder: one wind scene of 100 vertices, 4 frames, and the re-bake timings."""
    names = ["world", "strand", "root", "rebaked", "rebake10", "rebake40"]
    header = ["scene", "frame", "mean_displacement_m", "max_displacement_m"] + \
        [f"{st}_{n}" for st in ("mae", "p95", "bias") for n in names] + ["pairs"]
    rows = []
    for f in range(4):
        r = {k: "" for k in header}
        r.update(scene="synthetic-wind", frame=f, mean_displacement_m=0.01 * f, max_displacement_m=0.02 * f,
                 mae_world=0.2, mae_strand=0.18, mae_rebake10=0.17, mae_rebake40=0.1 + 0.01 * f, pairs=100)
        rows.append(r)
    with open(folder / "synthetic-wind.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=header)
        w.writeheader()
        w.writerows(rows)
    timing = {f"rebake{b}": {"budget": b, "budget_fraction": b / 100, "ratio": r, "frames_skipped_overflow": 0}
              for b, r in ((10, 2.5), (40, 9.0))}
    scene = {"scene": "synthetic-wind", "effects": ["wind"], "vertices": 100, "csv": "synthetic-wind.csv",
             "device": DEVICE, "rebake": timing}
    (folder / "summary.json").write_text(json.dumps({"rays": 32, "order": 2, "rebake": False,
                                                     "rebake_budgets": [10, 40], "scenes": [scene]}))


class DynamicRebakePlot(unittest.TestCase):
    def setUp(self):
        self.tmp = pathlib.Path(tempfile.mkdtemp(prefix="strandlab-figures-rebake-"))
        make_rebake_results(self.tmp)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_plot_and_table(self):
        p = run(PLOT_REBAKE, self.tmp)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue((self.tmp / "plots" / "dynamic_rebake.png").is_file())
        # rebake40: 0.1 + 0.01 f over f = 0..3 = 0.115; no CPU per-frame column (--no-rebake).
        self.assertIn("| `synthetic-wind` | 0.2000 | 0.1800 | 0.1700 | 0.1150 |", p.stdout)
        self.assertNotIn("CPU bake per frame", p.stdout)
        self.assertIn("| `synthetic-wind` | 40 | 40.00% | 9.0x | 0 |", p.stdout)

    def test_bad_input_names_the_file(self):
        lines = read_csv(self.tmp / "synthetic-wind.csv")
        lines[2]["mae_rebake10"] = "nan"
        with open(self.tmp / "synthetic-wind.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(lines[0].keys()))
            w.writeheader()
            w.writerows(lines)
        p = run(PLOT_REBAKE, self.tmp)
        self.assertNotEqual(p.returncode, 0)
        self.assertNotIn("Traceback", p.stderr)
        self.assertIn("synthetic-wind.csv line 4", p.stderr)
        summary = json.loads((self.tmp / "summary.json").read_text())
        del summary["rebake_budgets"]
        (self.tmp / "summary.json").write_text(json.dumps(summary))
        p = run(PLOT_REBAKE, self.tmp)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("--rebake-budget", p.stderr)


def render_json(path, device, segments, resolution, frame_ms, raster_ms):
    path.write_text(json.dumps({
        "device": device, "segments": segments, "gpu_frame_ms": frame_ms,
        "scene_json": {"resolution": list(resolution)},
        "passes": [{"name": "transform", "ms": 0.1, "owner": "pipeline"},
                   {"name": "raster", "ms": raster_ms, "owner": "pipeline"}]}))


class ScalingPlot(unittest.TestCase):
    """plot_scaling.py on synthetic render JSONs whose times follow known power laws."""

    def setUp(self):
        self.tmp = pathlib.Path(tempfile.mkdtemp(prefix="strandlab-scaling-"))
        self.addCleanup(shutil.rmtree, self.tmp, ignore_errors=True)

    def run_plot(self, *args):
        return subprocess.run([sys.executable, str(PLOT_SCALING), *map(str, args)], capture_output=True, text=True)

    def test_fits_the_exponents_it_was_given(self):
        for n in (250000, 500000, 1000000, 2000000):  # frame ~ n^0.8, raster ~ n^1.1
            render_json(self.tmp / f"cap-{n}.json", "synthetic GPU", n, (1920, 1080), 3e-5 * n ** 0.8, 2e-7 * n ** 1.1)
        for w, h in ((1280, 720), (1920, 1080), (3840, 2160)):  # frame ~ px^0.5, raster ~ px^0.25
            px = w * h
            render_json(self.tmp / f"res-{w}x{h}.json", "synthetic GPU", 2097152, (w, h), 2e-3 * px ** 0.5, 5e-2 * px ** 0.25)
        p = self.run_plot(self.tmp)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("| segments | fitted exponent | 0.80 | 1.10 |", p.stdout)
        self.assertIn("| resolution | fitted exponent | 0.50 | 0.25 |", p.stdout)
        self.assertIn("| resolution | 3840x2160 |", p.stdout)
        self.assertTrue((self.tmp / "scaling.png").stat().st_size > 10000)

    def test_bad_input_names_the_file(self):
        (self.tmp / "cap-1.json").write_text("{not json")
        render_json(self.tmp / "cap-2.json", "synthetic GPU", 2, (64, 64), 1.0, 1.0)
        p = self.run_plot(self.tmp)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("cap-1.json", p.stderr)
        p = self.run_plot(self.tmp / "absent")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("no such folder", p.stderr)

    def test_one_device_only(self):
        render_json(self.tmp / "res-64x64.json", "GPU A", 10, (64, 64), 1.0, 1.0)
        render_json(self.tmp / "res-128x128.json", "GPU B", 10, (128, 128), 2.0, 1.0)
        p = self.run_plot(self.tmp)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("different devices", p.stderr)


class CompareCrops(unittest.TestCase):
    """compare_crops.py: the reference, each row's crop over its heatmap, in CSV order."""

    def test_lays_out_each_row_and_names_a_missing_image(self):
        from PIL import Image
        tmp = pathlib.Path(tempfile.mkdtemp())
        (tmp / "images").mkdir()
        colours = {"ref.png": (255, 0, 0), "a.png": (0, 255, 0), "a_heat.png": (0, 0, 255),
                   "b.png": (255, 255, 0), "b_heat.png": (0, 255, 255)}
        for name, c in colours.items():
            Image.new("RGB", (64, 32), c).save(tmp / "images" / name)
        (tmp / "manifest.json").write_text(json.dumps(
            {"scenes": [{"label": "s", "reference_visibility_image": "ref.png"}]}))
        write_csv(tmp / "results.csv", [
            {"scene": "s", "method": "m", "params": "file=/x.bsh k=1", "image": "a.png", "heatmap": "a_heat.png"},
            {"scene": "s", "method": "m", "params": "k=2", "image": "b.png", "heatmap": "b_heat.png"}],
            columns=["scene", "method", "params", "image", "heatmap"])
        out = tmp / "out.jpg"
        r = subprocess.run([sys.executable, str(COMPARE_CROPS), str(tmp), str(out), "--width", "100"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        img = Image.open(out).convert("RGB")
        self.assertEqual(img.size, (300, 2 * (50 + 30)))
        near = lambda p, c: all(abs(a - b) < 40 for a, b in zip(img.getpixel(p), c))
        self.assertTrue(near((50, 55), colours["ref.png"]))      # top row: reference, a, b
        self.assertTrue(near((150, 55), colours["a.png"]))
        self.assertTrue(near((250, 55), colours["b.png"]))
        self.assertTrue(near((150, 135), colours["a_heat.png"]))  # under each, its heatmap
        self.assertTrue(near((250, 135), colours["b_heat.png"]))
        self.assertTrue(near((50, 135), (255, 255, 255)))         # nothing under the reference
        (tmp / "images" / "b_heat.png").unlink()
        bad = subprocess.run([sys.executable, str(COMPARE_CROPS), str(tmp), str(out)], capture_output=True, text=True)
        self.assertNotEqual(bad.returncode, 0)
        self.assertIn("b_heat.png", bad.stderr)


class TargetsTable(unittest.TestCase):
    """targets_table.py on synthetic render JSONs and bench output: met and missed targets."""

    def setUp(self):
        self.tmp = pathlib.Path(tempfile.mkdtemp(prefix="strandlab-targets-"))
        self.addCleanup(shutil.rmtree, self.tmp, ignore_errors=True)

    def render(self, name, frame_ms, segments, passes, memory=None):
        j = {"device": "Synthetic GPU 9000", "segments": segments, "gpu_frame_ms": frame_ms,
             "passes": [{"name": n, "owner": o, "ms": ms} for n, o, ms in passes],
             "memory": memory or {"atlas": 30 * 2**20, "shaded": 10 * 2**20, "mesh_color": 99 * 2**20}}
        (self.tmp / f"{name}.json").write_text(json.dumps(j))

    def run_table(self):
        return subprocess.run([sys.executable, str(TARGETS_TABLE), str(self.tmp)], capture_output=True, text=True)

    def test_marks_each_target_met_or_missed(self):
        self.render("hero-lod-baked-sh", 0.9, 453824, [("raster", "pipeline", 0.5), ("baked_sh_visibility", "method", 0.1)])
        self.render("hero-simulation", 1.5, 2097152, [("simulate", "effect", 0.45), ("raster", "pipeline", 1.0)])
        self.render("hero-volume-raymarch", 4.0, 2097152, [("density", "method", 0.5), ("volume_raymarch", "method", 1.2)])
        self.render("hero-unshadowed", 2.0, 2097152, [("raster", "pipeline", 1.0)])
        self.render("crowd-unshadowed", 3.0, 250000, [("raster", "pipeline", 1.0)])
        (self.tmp / "bench-hero.txt").write_text(
            "raster benchmark: hero on Synthetic GPU 9000\n"
            "variant                                    ms   vs shipped  vs speed of light  atlas vs shipped\n"
            "rule64, flattened, sorted + Morton      1.600        1.00x              4.00x  identical\n"
            "rule64, naive 2D loop, sorted + Morton  1.200        0.75x              3.00x  identical\n"
            "rule64, flattened + subgroup stack, sorted + Morton  0.600  0.38x  1.50x  identical\n"
            "speed of light (sorted order)           0.400        0.25x              1.00x\n")
        p = self.run_table()
        self.assertEqual(p.returncode, 0, p.stderr)
        out = p.stdout
        self.assertIn("| hero with LOD and baked-sh <= 1.0 ms | 0.900 ms (453,824 segments) | yes |", out)
        self.assertIn("| simulation <= 0.3 ms (hero, 65,536 strands) | 0.450 ms | no |", out)
        self.assertIn("| volume-raymarch <= 2 ms on hero (all segments) | 1.700 ms | yes |", out)
        self.assertIn("3.000 / 2.000 ms = 1.50x | no |", out)
        self.assertIn("fastest variant 'rule64, flattened + subgroup stack, sorted + Morton' 1.500x (0.600 ms) | yes |", out)
        self.assertIn("naive 1.200 ms, fastest stack 0.600 ms: 2.00x | yes |", out)
        self.assertIn("| hero-lod-baked-sh | Synthetic GPU 9000 | 453,824 | 0.900 | 0.100 | 40.0 |", out)
        # The per-buffer table of hero's render (an older JSON without size rules: classed by
        # name): largest first, render data marked, totals.
        table = out[out.index("## Memory per buffer (hero, all segments)"):]
        self.assertLess(table.index("| mesh_color | 99.00 |"), table.index("| atlas | 30.00 |"))
        self.assertIn("| atlas | 30.00 |  |  | render data |", table)
        self.assertIn("| mesh_color | 99.00 |  |  |  |", table)
        self.assertIn("| **render data** | 40.00 (41.9 MB) |", table)
        self.assertIn("| **all buffers** | 139.00 |", table)

    def test_size_rules_class_the_buffers_and_hero_with_lod_is_at_the_cap(self):
        rule = lambda unit, count, each: {"unit": unit, "count": count, "bytes_each": each}
        j = {"device": "d", "segments": 10, "gpu_frame_ms": 1.0, "passes": [],
             "memory": {"shaded": 12 * 1000, "positions": 16 * 2000, "out_color": 16 * 500, "atlas": 16 * 3000,
                        "frame": 300},
             "memory_owner": {"shaded": "pipeline", "frame": "pipeline"},
             "memory_rule": {"shaded": rule("drawn vertex", 1000, 12), "positions": rule("groom vertex", 2000, 16),
                             "out_color": rule("screen pixel", 500, 16), "atlas": rule("atlas pixel", 3000, 16),
                             "frame": rule("bytes", 300, 1)}}
        (self.tmp / "hero-lod-unshadowed.json").write_text(json.dumps(j))
        big = dict(j, memory={"shaded": 99 * 2**20})
        (self.tmp / "hero-unshadowed.json").write_text(json.dumps(big))
        out = self.run_table().stdout
        self.assertIn("## Memory per buffer (hero with LOD)", out)
        self.assertIn("| shaded | 0.01 | 12 B x 1,000 drawn vertex | pipeline | render data |", out)
        self.assertIn("| positions | 0.03 | 16 B x 2,000 groom vertex |  | groom data |", out)
        self.assertIn("| out_color | 0.01 | 16 B x 500 screen pixel |  | frame image |", out)
        self.assertIn("| frame | 0.00 |  | pipeline |  |", out)
        self.assertIn("| **render data** | 0.06 (0.1 MB) |", out)  # shaded + atlas, not positions
        self.assertIn("| **groom data** | 0.03 (0.0 MB) |", out)
        self.assertIn("render data at the 2M cap <= 90 MB (hero with LOD, shaded float) | 0.1 MB (atlas, shaded) | yes |", out)
        self.assertNotIn("rgb9e5", out)  # no such render
        (self.tmp / "hero-lod-rgb9e5.json").write_text(json.dumps(dict(j, memory={"shaded": 95 * 10**6}, gpu_frame_ms=0.5)))
        out = self.run_table().stdout
        self.assertIn("| render data at the 2M cap <= 90 MB (hero with LOD, pipeline.shaded_format=rgb9e5) | "
                      "95.0 MB; frame 0.500 ms | no |", out)

    def test_aliased_transients_count_once_as_their_heap(self):
        rule = lambda unit, count, each: {"unit": unit, "count": count, "bytes_each": each}
        mib = 2**20
        j = {"device": "d", "segments": 10, "gpu_frame_ms": 1.0, "passes": [],
             "memory": {"shaded": 24 * mib, "cull_list": 8 * mib, "raster_list": 8 * mib, "atlas": 33 * mib,
                        "positions": 30 * mib},
             "memory_rule": {"shaded": rule("drawn vertex", 2 * mib, 12), "cull_list": rule("drawn vertex", 2 * mib, 4),
                             "raster_list": rule("drawn vertex", 2 * mib, 4), "atlas": rule("atlas pixel", 2 * mib, 16),
                             "positions": rule("groom vertex", 2 * mib, 15)},
             "memory_aliased": {"heap_bytes": 24 * mib, "offsets": {"shaded": 0, "cull_list": 0,
                                                                     "raster_list": 8 * mib}}}
        (self.tmp / "hero-lod-unshadowed.json").write_text(json.dumps(j))
        out = self.run_table().stdout
        # 33 (atlas) + 24 (the heap), not 33 + 24 + 8 + 8.
        self.assertIn("| **render data** | 57.00 (59.8 MB) |", out)
        self.assertIn("| transient heap | 24.00 | the 3 buffers above that share it, by lifetime |", out)
        self.assertIn("| raster_list | 8.00 | 4 B x 2,097,152 drawn vertex (in the transient heap at 8.00 MiB) |", out)
        self.assertIn("| **all buffers** | 87.00 |", out)
        self.assertIn("render data at the 2M cap <= 90 MB (hero with LOD, shaded float) | 59.8 MB", out)
        # A heap holding buffers of two classes cannot be attributed: a clear error.
        j["memory_aliased"]["offsets"]["positions"] = 0
        (self.tmp / "hero-lod-unshadowed.json").write_text(json.dumps(j))
        bad = self.run_table()
        self.assertNotEqual(bad.returncode, 0)
        self.assertIn("several memory classes", bad.stderr)

    def test_the_speed_of_light_ratio_comes_from_the_times_not_the_rounded_print(self):
        (self.tmp / "bench-hero.txt").write_text(
            "raster benchmark: hero on Synthetic GPU 9000\n"
            "variant                                    ms   vs first row  vs speed of light  atlas vs first row\n"
            "rule64, flattened, sorted + Morton      0.602        1.00x              1.50x  identical\n"
            "rule64, flattened, unsorted (cull order)  0.450        0.75x              1.50x  identical\n"
            "diagnostic: the default's setup alone   0.100        0.17x              0.25x  none (a diagnostic)\n"
            "speed of light (sorted order)           0.400        0.66x              1.00x\n"
            "speed of light (cull order)             0.300        0.50x              1.00x\n")
        out = self.run_table().stdout
        # 0.602 / 0.400 = 1.505 (printed 1.50x by bench raster): missed; the unsorted row is
        # judged against the cull order's kernel (0.450 / 0.300 = 1.5). A diagnostic row (no
        # atlas) is never the fastest variant.
        self.assertIn("fastest variant 'rule64, flattened, unsorted (cull order)' 1.500x (0.450 ms) | yes |", out)
        (self.tmp / "bench-hero.txt").write_text(
            (self.tmp / "bench-hero.txt").read_text().replace("unsorted (cull order)  0.450", "unsorted (cull order)  0.460"))
        out = self.run_table().stdout
        self.assertIn("fastest variant 'rule64, flattened, unsorted (cull order)' 1.533x (0.460 ms) | no |", out)
        self.assertIn("the talk's pass 1.505x", out)

    def test_a_row_is_judged_against_the_replay_timed_after_it(self):
        # Since the replay follows every row (the GPU's clock can drop mid-run), a row's ratio
        # divides by its own replay, not by the fastest one.
        (self.tmp / "bench-hero.txt").write_text(
            "raster benchmark: hero on Synthetic GPU 9000\n"
            "variant                                    ms   vs first row  vs speed of light  atlas vs first row\n"
            "rule64, flattened, sorted + Morton      0.602        1.00x              1.50x  identical  (speed of light 0.4010 ms)\n"
            "rule32, flattened, exact column spans, bucket-sorted only  1.200  1.99x  1.40x  identical  (speed of light 0.8571 ms)\n"
            "speed of light (sorted order)           0.400        0.66x              1.00x\n"
            "speed of light (cull order)             0.300        0.50x              1.00x\n"
            "speed of light: replayed after every row, each row's ratio against its own replay; the replays took "
            "0.401-0.857 ms (sorted order), 0.300-0.300 ms (cull order)\n")
        out = self.run_table().stdout
        self.assertIn("the default (rule32, flattened, exact column spans, bucket-sorted only) 1.400x (1.200 ms)", out)
        # Judged on the default against its own replay; the faster order's replay is reported.
        self.assertIn("the default against the faster order's replay (0.300 ms) 4.000x | yes |", out)
        self.assertIn("the talk's pass 1.501x", out)

    def test_the_spans_stack_is_judged_against_the_naive_loop_in_its_own_order(self):
        (self.tmp / "bench-hero.txt").write_text(
            "raster benchmark: hero on Synthetic GPU 9000\n"
            "variant                                    ms   vs first row  vs speed of light  atlas vs first row\n"
            "rule64, flattened, sorted + Morton      0.602        1.00x              1.50x  identical\n"
            "rule32, naive 2D loop, bucket-sorted only  0.750  1.25x  1.50x  identical\n"
            "rule32, naive 2D loop, unsorted (cull order)  0.760  1.26x  2.30x  identical\n"
            "rule32, flattened, exact column spans, unsorted (cull order)  0.440  0.73x  1.33x  identical\n"
            "rule32, exact column spans + subgroup stack, bucket-sorted only  0.520  0.86x  1.04x  identical\n"
            "rule32, exact column spans + subgroup stack, unsorted (cull order)  0.500  0.83x  1.51x  identical\n"
            "speed of light (sorted order)           0.500        0.83x              1.00x\n"
            "speed of light (cull order)             0.330        0.55x              1.00x\n")
        out = self.run_table().stdout
        # 0.750 / 0.520 = 1.44 (missed); 0.760 / 0.500 = 1.52 against the naive loop of the cull order, not the bucket order's.
        self.assertIn("(hero, rule32, bucket-sorted only) | naive 0.750 ms, spans + stack 0.520 ms: 1.44x | no |", out)
        self.assertIn("(hero, rule32, unsorted (cull order)) | naive 0.760 ms, spans + stack 0.500 ms: 1.52x "
                      "(the spans without the stack 0.440 ms: 1.73x) | yes |", out)

    def test_bad_json_names_the_file(self):
        (self.tmp / "hero-unshadowed.json").write_text("{not json")
        p = self.run_table()
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("hero-unshadowed.json", p.stderr)


class PassTimes(unittest.TestCase):
    """experiments/device/pass_times.py: the device scripts' summary lines."""

    def setUp(self):
        self.tmp = pathlib.Path(tempfile.mkdtemp())

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def run_it(self, *keys):
        return subprocess.run([sys.executable, str(REPO / "experiments/device/pass_times.py"), str(self.tmp), *keys],
                              capture_output=True, text=True, check=False)

    def test_prints_the_frame_and_the_matching_passes_only(self):
        (self.tmp / "hero-a.json").write_text(json.dumps(
            {"gpu_frame_ms": 1.25, "passes": [{"name": "simulate", "ms": 0.3456}, {"name": "raster", "ms": 0.5}]}))
        p = self.run_it("simul")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("frame 1.250 ms", p.stdout)
        self.assertIn("simulate 0.346", p.stdout)
        self.assertNotIn("raster", p.stdout)

    def test_an_empty_folder_and_a_bad_file_fail_naming_them(self):
        p = self.run_it("simulate")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("no render JSON", p.stderr)
        (self.tmp / "broken.json").write_text("{\"passes\": 3}")
        p = self.run_it("simulate")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("broken.json", p.stderr)



class ClockReport(unittest.TestCase):
    """experiments/device/clock_report.py: each render's SM clock from nvidia-smi's samples."""

    def setUp(self):
        self.tmp = pathlib.Path(tempfile.mkdtemp())

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def run_it(self):
        return subprocess.run([sys.executable, str(REPO / "experiments/device/clock_report.py"), str(self.tmp)],
                              capture_output=True, text=True, check=False)

    def test_each_render_gets_the_samples_between_its_marks(self):
        (self.tmp / "clocks.csv").write_text(
            "timestamp, clocks.current.sm [MHz], clocks.current.memory [MHz], power.draw [W], utilization.gpu [%]\n"
            "2026/12/24 10:00:00.100, 1980, 2619, 300.5, 90\n"
            "2026/12/24 10:00:00.200, 990, 2619, 120.0, 30\n"
            "2026/12/24 10:00:00.300, 1010, 2619, 110.0, 20\n"
            "2026/12/24 10:00:00.4\n")  # cut short when the sampler was stopped
        (self.tmp / "marks.txt").write_text(
            "2026/12/24 10:00:00.050 heavy start\n2026/12/24 10:00:00.150 heavy end\n"
            "2026/12/24 10:00:00.150 light start\n2026/12/24 10:00:00.350 light end\n"
            "2026/12/24 10:00:00.360 none start\n2026/12/24 10:00:00.370 none end\n")
        p = self.run_it()
        self.assertEqual(p.returncode, 0, p.stderr)
        rows = {line.split()[0]: line.split()[1:] for line in p.stdout.splitlines()[1:]}
        self.assertEqual(rows["heavy"][:3], ["1980", "1980", "1980"])
        self.assertEqual(rows["light"][:3], ["1000", "990", "1010"])
        self.assertIn("no sample", " ".join(rows["none"]))

    def test_missing_or_empty_logs_fail_naming_them(self):
        p = self.run_it()
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("clocks.csv", p.stderr)
        (self.tmp / "clocks.csv").write_text("timestamp, clocks.current.sm [MHz]\n")
        (self.tmp / "marks.txt").write_text("")
        p = self.run_it()
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("no samples", p.stderr)

if __name__ == "__main__":
    unittest.main(verbosity=2)
