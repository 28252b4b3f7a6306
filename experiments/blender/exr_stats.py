"""Per-channel means of EXR renders and their ratio to the first one, plus sRGB PNG previews.
Run with Blender's Python (it has numpy and reads EXR):

    blender -b --factory-startup --python experiments/blender/exr_stats.py -- \
        OUT.json PREVIEW_DIR NAME=FILE.exr [NAME=FILE.exr ...]
"""
import json
import os
import sys

import bpy
import numpy as np


def load(path):
    if not os.path.exists(path):
        raise SystemExit(f"{path}: missing")
    im = bpy.data.images.load(path)
    im.colorspace_settings.name = "Non-Color"  # keep the linear values as stored
    w, h = im.size
    a = np.empty(w * h * 4, np.float32)
    im.pixels.foreach_get(a)
    return a.reshape(h, w, 4)[::-1, :, :3].astype(np.float64)  # Blender stores bottom-up


def save_png(rgb, path):
    x = np.clip(rgb, 0.0, 1.0)
    x = np.where(x <= 0.0031308, 12.92 * x, 1.055 * x ** (1 / 2.4) - 0.055)
    h, w, _ = x.shape
    img = bpy.data.images.new(os.path.basename(path), w, h, alpha=False)
    px = np.concatenate([x[::-1], np.ones((h, w, 1))], axis=2).astype(np.float32)
    img.pixels.foreach_set(px.ravel())
    img.filepath_raw = path
    img.file_format = "PNG"
    img.save()


def main():
    args = sys.argv[sys.argv.index("--") + 1:]
    out, preview_dir, pairs = args[0], args[1], args[2:]
    images = [(p.split("=", 1)[0], load(p.split("=", 1)[1])) for p in pairs]
    base = images[0][1]
    # Regions: the image's top and bottom halves (hair over the skull / hanging strands and neck).
    h = base.shape[0]
    regions = {"all": slice(0, h), "top": slice(0, h // 2), "bottom": slice(h // 2, h)}
    res = {}
    for name, img in images:
        entry = {}
        for rname, rows in regions.items():
            m = img[rows].mean(axis=(0, 1))
            entry[rname] = {"mean": m.tolist(), "ratio_to_" + images[0][0]: (m / base[rows].mean(axis=(0, 1))).tolist()}
        res[name] = entry
        save_png(img, os.path.join(preview_dir, f"{name}.png"))
    with open(out, "w") as fh:
        json.dump(res, fh, indent=2)
    print(json.dumps(res))


main()
