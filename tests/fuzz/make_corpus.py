#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/): small valid
files of each format, pieces cut from experiments/assets/ (re-headed so they stay valid),
and a few malformed ones. Deterministic; run it again after changing it and commit the
output: python3 tests/fuzz/make_corpus.py"""
import json
import math
import pathlib
import shutil
import struct

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "tests/fuzz/corpus"
ASSETS = ROOT / "experiments/assets"
corpora = {}


def put(target, name, data):
    if isinstance(data, str):
        data = data.encode()
    corpora.setdefault(target, {})[name] = data


def f32(*v):
    return struct.pack("<%df" % len(v), *v)


def u32(*v):
    return struct.pack("<%dI" % len(v), *v)


# ---- .hair (Cem Yuksel): 128-byte header, then the flagged arrays ---------------------
def hair(strands, segs, default_seg=0, thickness=True, transparency=False, color=False, points=None):
    flags = (1 if segs is not None else 0) | 2 | (4 if thickness else 0) | (8 if transparency else 0) | (16 if color else 0)
    counts = [s + 1 for s in segs] if segs is not None else [default_seg + 1] * strands
    n = sum(counts) if points is None else points
    h = b"HAIR" + u32(strands, n, flags, default_seg) + f32(0.01, 1.0) + f32(0.5, 0.4, 0.3)
    h = h.ljust(128, b"\0")
    body = b""
    if segs is not None:
        body += struct.pack("<%dH" % strands, *segs)
    pts = []
    for s, c in enumerate(counts):
        for v in range(c):
            pts += [0.01 * s, 1.6 - 0.02 * v, 0.003 * v * v]
    body += f32(*pts[: 3 * n])
    if thickness:
        body += f32(*[0.0001] * n)
    if transparency:
        body += f32(*[0.0] * n)
    if color:
        body += f32(*[0.3, 0.2, 0.1] * n)
    return h + body


put("hair", "two_strands", hair(2, [3, 4]))
put("hair", "default_segments", hair(3, None, default_seg=2, thickness=False))
put("hair", "all_arrays", hair(2, [1, 2], transparency=True, color=True))
put("hair", "bad_signature", b"HAIX" + hair(1, [1])[4:])
put("hair", "truncated", hair(2, [3, 4])[:150])
put("hair", "count_mismatch", hair(2, [3, 4], points=5))
nan_hair = bytearray(hair(1, [2]))
nan_hair[128 + 2 + 4:128 + 2 + 8] = f32(math.nan)
put("hair", "nan_point", bytes(nan_hair))


# ---- .tfx 4.0 binary: 160-byte header, arrays at offsets -----------------------------
def tfx4(positions, per_strand, uv=True, thickness=False):
    strands = len(positions) // per_strand
    off_pos = 160
    off_uv = off_pos + 16 * len(positions) if uv else 0
    off_th = (off_uv + 8 * strands if uv else off_pos + 16 * len(positions)) if thickness else 0
    h = f32(4.0) + u32(strands, per_strand, off_pos, off_uv, 0, off_th, 0)
    h = h.ljust(160, b"\0")
    body = b"".join(f32(*p) for p in positions)
    if uv:
        body += f32(*[0.5, 0.25] * strands)
    if thickness:
        body += f32(*[1.0] * strands)
    return h + body


small = [(0.01 * s, 1.6 - 0.02 * v, 0.0, 0.0 if v == 0 else 1.0) for s in range(2) for v in range(3)]
put("tfx4", "two_strands", tfx4(small, 3))
put("tfx4", "no_uv_thickness", tfx4(small, 3, uv=False, thickness=True))
sintel = (ASSETS / "sintel/sintel_hair.tfx").read_bytes()
_, s_strands, s_per, s_off = struct.unpack_from("<fIII", sintel)
cut = [struct.unpack_from("<4f", sintel, s_off + 16 * i) for i in range(3 * s_per)]
put("tfx4", "sintel_3_strands", tfx4(cut, s_per))
put("tfx4", "truncated", tfx4(small, 3)[:200])
bad = bytearray(tfx4(small, 3))
bad[12:16] = u32(100)  # positions offset inside the header
put("tfx4", "offset_in_header", bytes(bad))
bad = bytearray(tfx4(small, 3))
bad[0:4] = f32(3.0)
put("tfx4", "wrong_version", bytes(bad))
bad = bytearray(tfx4(small, 3))
bad[160 + 4:160 + 8] = f32(math.inf)
put("tfx4", "inf_vertex", bytes(bad))

# ---- .tfx 2.0 text -------------------------------------------------------------------
put("tfx2", "two_strands",
    "version 2.0\nscale 1.0\nrotation 0 0 0\ntranslation 0 0 0\nbothEndsImmovable 0\n"
    "maxNumVerticesInStrand 3\nnumFollowHairsPerGuideHair 2\nmaxRadiusAroundGuideHair 0.5\n"
    "tipSeparationFactor 1\nnumStrands 2\nis sorted 1\n"
    "strand 0 numVerts 3 texcoord 0.5 0.5\n0 1.6 0\n0 1.58 0.001\n0 1.56 0.004\n"
    "strand 1 numVerts 2 texcoord 0.1 0.2\n0.01 1.6 0\n0.01 1.5 0\n")
put("tfx2", "transformed",
    "version 2.0\nscale 0.01\nrotation 0.1 1.5707 -0.3\ntranslation 1 2 3\n"
    "strand 0 numVerts 2 texcoord 0 0\n1 2 3\n4 5 6\n")
put("tfx2", "crlf", "version 2.0\r\nnumStrands 1\r\nstrand 0 numVerts 2 texcoord 0 0\r\n0 0 0\r\n1e-3 -2.5e1 3\r\n")
put("tfx2", "missing_vertex", "version 2.0\nnumStrands 1\nstrand 0 numVerts 3 texcoord 0 0\n0 0 0\n1 1 1\n")
put("tfx2", "not_a_number", "version 2.0\nstrand 0 numVerts 2 texcoord 0 0\n0 0 x\n1 1 1\n")
put("tfx2", "out_of_order", "version 2.0\nstrand 1 numVerts 2 texcoord 0 0\n0 0 0\n1 1 1\n")
put("tfx2", "nan", "version 2.0\nstrand 0 numVerts 2 texcoord 0 0\n0 nan 0\n1 1 1\n")
put("tfx2", "wrong_version", "version 3.0\nstrand 0 numVerts 2 texcoord 0 0\n0 0 0\n1 1 1\n")


# ---- .data (USC-HairSalon) -----------------------------------------------------------
def salon(strands):
    b = struct.pack("<i", len(strands))
    for s in strands:
        b += struct.pack("<i", len(s)) + b"".join(f32(*p) for p in s)
    return b


put("hairsalon", "two_strands_empty_roots",
    salon([[], [(0, 1.6, 0), (0, 1.5, 0.01)], [(0, 1.7, 0)], [(0.1, 1.6, 0), (0.1, 1.55, 0), (0.1, 1.5, 0.02)]]))
harolongo = (ASSETS / "digital-salon/harolongo.data").read_bytes()
pieces, o = [], 4
for _ in range(3):
    (c,) = struct.unpack_from("<i", harolongo, o)
    pieces.append([struct.unpack_from("<3f", harolongo, o + 4 + 12 * v) for v in range(c)])
    o += 4 + 12 * c
put("hairsalon", "harolongo_3_strands", salon(pieces))
put("hairsalon", "negative_count", struct.pack("<i", -1))
put("hairsalon", "trailing", salon([[(0, 0, 0), (1, 1, 1)]]) + b"\0\0")
put("hairsalon", "truncated", salon([[(0, 0, 0), (1, 1, 1)]])[:20])
put("hairsalon", "only_roots", salon([[], [(0, 0, 0)]]))

# ---- OBJ ----------------------------------------------------------------------------
put("obj", "triangle", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
put("obj", "quad_normals_uv",
    "# quad\no quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
    "g front\ns 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\n")
put("obj", "relative_indices", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\nf -4 -3 -2\nf -3//1 -2//1 -1//1\nvn 0 1 0\n")
put("obj", "two_shapes_mtl",
    "mtllib input.mtl\no a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl skin\nf 1 2 3\no b\nv 0 0 1\nv 1 0 1\nv 0 1 1\n"
    "f 4 5 6\nl 1 2\np 3\n")
head = (ASSETS / "sintel/sintel_head.obj").read_text().splitlines()
verts = [l for l in head if l.startswith("v ")][:40]
faces = []
for l in head:
    if l.startswith("f "):
        idx = [int(c.split("/")[0]) for c in l.split()[1:]]
        if max(idx) <= len(verts):
            faces.append("f " + " ".join(str(i) for i in idx))
        if len(faces) == 30:
            break
put("obj", "sintel_head_piece", "\n".join(["o piece"] + verts + faces) + "\n")
put("obj", "index_out_of_range", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
put("obj", "no_faces", "v 0 0 0\nv 1 0 0\n")
put("obj", "nan_vertex", "v 0 nan 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
# Fuzz findings guarded in obj_format.cpp: a ten-digit exponent (int overflow inside
# tinyobjloader) and skin weights (its unchecked float -> int joint id).
put("obj", "huge_exponent", "v 0 0 0\nv 1 0 0\nv 0 1e+2147483649 0\nf 1 2 3\n")
put("obj", "skin_weights", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvw 0 1 0.5 2 0.5\nvw 1 1e39 1\nf 1 2 3\n")
put("obj", "garbage", "f 1/2/3/4 //\nv x y z\nvn\n")


# ---- PLY -----------------------------------------------------------------------------
def ply_header(fmt, nv, nf, normals=False, face_count="uchar", face_index="int"):
    h = "ply\nformat %s 1.0\ncomment strandlab fuzz seed\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n" % (fmt, nv)
    if normals:
        h += "property float nx\nproperty float ny\nproperty float nz\n"
    h += "element face %d\nproperty list %s %s vertex_indices\nend_header\n" % (nf, face_count, face_index)
    return h.encode()


cube_v = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
cube_f = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
# Fuzz finding: a second `element vertex` made assimp write past its vertex buffer.
put("ply", "element_twice", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
    "property float z\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
put("ply", "ascii_triangle", ply_header("ascii", 3, 1) + b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
put("ply", "ascii_normals", ply_header("ascii", 3, 1, normals=True) + b"0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n")
put("ply", "binary_le_cube",
    ply_header("binary_little_endian", 8, 6) + b"".join(f32(*v) for v in cube_v) +
    b"".join(struct.pack("<B4i", 4, *f) for f in cube_f))
put("ply", "binary_be_cube",
    ply_header("binary_big_endian", 8, 6, face_count="uchar", face_index="uint") +
    b"".join(struct.pack(">3f", *v) for v in cube_v) + b"".join(struct.pack(">B4I", 4, *f) for f in cube_f))
put("ply", "truncated", (ply_header("binary_little_endian", 8, 6) + b"".join(f32(*v) for v in cube_v))[:-10])
put("ply", "index_out_of_range", ply_header("ascii", 3, 1) + b"0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")
put("ply", "no_end_header", b"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n")
# Fuzz findings (now clear errors; tests/io_offline/test_ply_io.cpp).
put("ply", "empty_face", ply_header("ascii", 3, 2) + b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0\n")
put("ply", "ascii_word", ply_header("ascii", 3, 1) + b"0 0 0\n1 0 0\n0 1 x\n3 0 1 2\n")
put("ply", "nan_vertex", ply_header("ascii", 3, 1) + b"0 nan 0\n1 0 0\n0 1 0\n3 0 1 2\n")

# ---- scenes with overrides (NUL-separated after the JSON text) -------------------------
for name in ["small", "wind", "hat", "head_turn", "sintel"]:
    put("scene", name, (ROOT / "experiments/scenes" / (name + ".json")).read_bytes())
put("scene", "small_with_overrides",
    (ROOT / "experiments/scenes/small.json").read_bytes() +
    b"\0resolution=64,64\0camera.fov_y_deg=40\0grooms[0].material.beta_m=0.5\0lights[0].intensity=2")
put("scene", "minimal", "{}")
put("scene", "minimal_overrides", b"{}\0frames=3\0name=\"x\"\0effects=[\"lod\"]\0lod={\"max_strands\":10}\0lod.min_strands=2")
put("scene", "file_assets", json.dumps({
    "meshes": [{"name": "head", "file": "head.obj", "transform": {"scale": 0.01, "rotate_deg": [0, 90, 0]},
                "material": {"albedo": [0.5, 0.4, 0.3]}}],
    "grooms": [{"name": "hair", "attach_to": "head", "file": "hair.tfx", "scale": 0.01,
                "followers": {"per_guide": 4, "radius": 0.002, "seed": 3},
                "material": {"sigma_a": [0.1, 0.2, 0.3], "lobe_scale": {"R": 1, "TT": 0.5, "TRT": 2}}}],
    "lights": [{"type": "spot", "position": [0, 2, 1], "direction": [0, -1, -1], "angle_deg": 40},
               {"type": "point", "position": {"keys": [[0, [0, 1, 1]], [10, [1, 1, 1]]]}, "shadows": False}],
    "effects": ["simulation", "skinning", "lod", "motion-vectors", "occlusion-culling", "skin-shadows"],
    "simulation": {"sdf_file": "head.sdf", "gravity": [0, -9.8, 0], "state": "wavefront", "sdf_gradient": True},
    "motion_vectors": {"full_precision": True},
    "lod": {"max_strands": 1000, "min_strands": 10, "tile_budget": 100, "global_cap": 5000, "skip_distance": 2}},
    indent=1))
put("scene", "bad_key", b'{"camera": {"fov": 30}}')
put("scene", "bad_json", b'{"resolution": [64, 64],,}')
# Fuzz findings (now clear errors; tests/io/test_scene_file.cpp).
put("scene", "override_not_utf8", b"{}\0frames=\xff\xfe\0name=caf\xe9")
put("scene", "number_overflow", b'{"camera": {"fov_y_deg": 31e390}}')
put("scene", "deep", '{"name": ' + "[" * 100 + "]" * 100 + "}")
put("scene", "override_index_range", b'{"lights": [{"type": "environment"}]}\0lights[99999999999999999999].intensity=1')
put("scene", "bad_override_path", b"{}\0camera..fov_y_deg=1\0grooms[x]=1\0a[99999999999999999999]=1")

# ---- baked-sh files ------------------------------------------------------------------
def baked(order, groom_vertices, coeff=0x3c00, version=1, count=None, rays=64, frame=0, basis=(0, 0, 0, 0.0),
          saturate=0.0):
    nv = sum(groom_vertices)
    kind, window, lobes, sharpness = basis
    per = lobes + 1 if kind == 1 else order if kind == 2 else order * order
    count = per if count is None else count
    # Version 2 adds the frame flags after the rays; version 1 files (world frame) still load.
    # Version 3 adds basis, window, lobes (u32) and sharpness (f32) after the frame; version 4
    # the saturation floor (f32) after mesh_crossings.
    h = b"SLBAKSH\0" + u32(version, order, count, rays) + (u32(frame) if version >= 2 else b"")
    if version >= 3:
        h += u32(kind, window, lobes) + f32(sharpness)
    h += f32(0.5, 1.0) + (f32(saturate) if version >= 4 else b"") + struct.pack("<QQd", 7, nv, 1.25)
    h += b"0123456789abcdef" + struct.pack("<QI", 0x1234, len(groom_vertices)) + u32(*groom_vertices)
    return h + struct.pack("<%dH" % (nv * per), *([coeff] * (nv * per)))


put("baked_sh", "order1", baked(1, [3]))
put("baked_sh", "order2_two_grooms", baked(2, [2, 3]))
put("baked_sh", "order3", baked(3, [2], coeff=0xbc00))
put("baked_sh", "no_grooms", baked(2, []))
put("baked_sh", "truncated", baked(2, [4])[:-3])
put("baked_sh", "wrong_count", baked(2, [1], count=9))
put("baked_sh", "nan_coefficient", baked(1, [2], coeff=0x7e00))
put("baked_sh", "bad_magic", b"SLBAKSX\0" + baked(1, [1])[8:])
put("baked_sh", "v2_world", baked(2, [3], version=2))
put("baked_sh", "v2_strand_frame", baked(2, [2, 3], version=2, frame=3))
put("baked_sh", "v2_bad_frame", baked(1, [2], version=2, frame=8))
put("baked_sh", "v3_sh", baked(3, [2], version=3))
put("baked_sh", "v3_sh_hanning", baked(3, [2, 1], version=3, frame=3, basis=(0, 1, 0, 0.0)))
put("baked_sh", "v3_sg", baked(0, [3], version=3, frame=2, basis=(1, 0, 8, 4.0)))
put("baked_sh", "v3_zonal", baked(4, [2], version=3, basis=(2, 0, 0, 0.0)))
put("baked_sh", "v3_zonal_framed", baked(4, [2], version=3, frame=1, basis=(2, 0, 0, 0.0)))
put("baked_sh", "v3_window_on_sg", baked(0, [1], version=3, basis=(1, 2, 4, 4.0)))
put("baked_sh", "v4_saturated", baked(2, [2, 3], version=4, frame=3, saturate=0.00196))
put("baked_sh", "v4_bad_saturate", baked(1, [2], version=4, saturate=1.5))
put("baked_sh", "v5", baked(1, [2], version=5))

if OUT.exists():
    shutil.rmtree(OUT)
for target, files in corpora.items():
    d = OUT / target
    d.mkdir(parents=True)
    for name, data in files.items():
        (d / name).write_bytes(data)
    print("%-10s %2d seeds, %6d bytes" % (target, len(files), sum(len(v) for v in files.values())))
