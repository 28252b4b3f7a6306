"""Render a `strandlab export-blender` folder with Blender Cycles (the independent cross-check).

    blender -b --factory-startup --python experiments/blender/render_cycles.py -- \
        DIR OUT.exr SPP [--seed S] [--threads T] [--offset-sign 1|-1] [--stats F.json] [--blend F.blend]

Needs Blender 3.4 (Debian 12: `apt-get install -y blender`); not a build or CI dependency.

Scene mapping (strandlab -> Cycles); see results/cycles-crosscheck/README.md for why:
  strands     a Curves object whose geometry nodes turn a polyline mesh (one edge chain per
              strand, root first) into curves; Cycles renders them as round 3D curves
              ('THICK', Catmull-Rom through our vertices), radius = our fibre radius
  hair        Principled Hair BSDF, 'Absorption coefficient' parametrization:
              absorption = sigma_a (both per unit fibre RADIUS: the chord is 2 cos(gamma_t)),
              roughness = beta_m, radial roughness = beta_n, coat 0, IOR = eta,
              offset = offset_sign * alpha (radians), random roughness 0
  meshes      smooth-shaded with our vertex normals, Diffuse BSDF (roughness 0) = albedo
  directional sun lamp, strength = intensity (irradiance, W/m^2), angle 0
  point/spot  strength = 4 pi intensity (Cycles: radiant intensity = power / 4 pi), radius 0
  environment world background colour = color * intensity, strength 1
  camera      vertical sensor fit, angle = fov_y, box pixel filter of width 1
  integrator  64 bounces of every kind, no clamping, no glossy filter, no denoising,
              no adaptive sampling, fixed seed; linear 32-bit float EXR (RGB)
"""
import json
import math
import os
import re
import resource
import sys
import time

import bpy
import numpy as np
from mathutils import Matrix, Vector


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    if len(argv) < 3:
        raise SystemExit("usage: blender -b --python render_cycles.py -- DIR OUT.exr SPP [options]")
    a = {"dir": argv[0], "out": argv[1], "spp": int(argv[2]), "seed": 1, "threads": 2,
         "offset_sign": 1.0, "stats": None, "blend": None}
    rest = argv[3:]
    i = 0
    while i < len(rest):
        key = rest[i]
        if i + 1 >= len(rest):
            raise SystemExit(f"render_cycles.py: {key} needs a value")
        val = rest[i + 1]
        if key == "--seed":
            a["seed"] = int(val)
        elif key == "--threads":
            a["threads"] = int(val)
        elif key == "--offset-sign":
            a["offset_sign"] = float(val)
        elif key == "--stats":
            a["stats"] = val
        elif key == "--blend":
            a["blend"] = val
        else:
            raise SystemExit(f"render_cycles.py: unknown option {key}")
        i += 2
    if a["spp"] < 1:
        raise SystemExit("render_cycles.py: SPP must be at least 1")
    return a


def fail(path, msg):
    raise SystemExit(f"{path}: {msg}")


def read_array(path, dtype, count, width=1):
    if not os.path.exists(path):
        fail(path, "missing")
    data = np.fromfile(path, dtype=dtype)
    if data.size != count * width:
        fail(path, f"holds {data.size} values, expected {count * width}")
    return data.reshape(count, width) if width > 1 else data


def look_at(position, target, up):
    """World matrix of a Blender camera/lamp (looks along local -Z, local +Y up)."""
    f = (Vector(target) - Vector(position)).normalized()
    r = f.cross(Vector(up)).normalized()
    u = r.cross(f)
    m = Matrix.Identity(4)
    for row in range(3):
        m[row][0], m[row][1], m[row][2], m[row][3] = r[row], u[row], -f[row], position[row]
    return m


def direction_matrix(direction):
    """A lamp whose -Z axis points along `direction` (the way the light travels)."""
    d = Vector(direction).normalized()
    helper = Vector((0, 1, 0)) if abs(d.y) < 0.9 else Vector((1, 0, 0))
    return look_at((0, 0, 0), tuple(d), tuple(helper))


def hair_material(name, mat, offset_sign):
    for k, v in zip("RGB", mat["lobe_scale"]):
        if abs(v - 1.0) > 1e-6:
            print(f"render_cycles.py: warning: lobe_scale {k}={v} has no Cycles equivalent (ignored)")
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nt = m.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    bsdf = nt.nodes.new("ShaderNodeBsdfHairPrincipled")
    bsdf.parametrization = "ABSORPTION"
    sa = mat["sigma_a"]
    bsdf.inputs["Absorption Coefficient"].default_value = (sa[0], sa[1], sa[2])
    bsdf.inputs["Roughness"].default_value = mat["beta_m"]
    bsdf.inputs["Radial Roughness"].default_value = mat["beta_n"]
    bsdf.inputs["Coat"].default_value = 0.0
    bsdf.inputs["IOR"].default_value = mat["eta"]
    bsdf.inputs["Offset"].default_value = offset_sign * math.radians(mat["alpha_deg"])
    bsdf.inputs["Random Roughness"].default_value = 0.0
    bsdf.inputs["Random Color"].default_value = 0.0
    nt.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    return m


def diffuse_material(name, albedo):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nt = m.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    bsdf = nt.nodes.new("ShaderNodeBsdfDiffuse")
    bsdf.inputs["Color"].default_value = (albedo[0], albedo[1], albedo[2], 1.0)
    bsdf.inputs["Roughness"].default_value = 0.0  # Lambert
    nt.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    return m


def add_groom(scene, folder, g, k, offset_sign):
    n_s, n_v = g["strands"], g["vertices"]
    pts = read_array(os.path.join(folder, g["points"]), np.float32, n_v, 3)
    offs = read_array(os.path.join(folder, g["offsets"]), np.uint32, n_s + 1).astype(np.int64)
    rad = read_array(os.path.join(folder, g["radius"]), np.float32, n_v)
    if offs[0] != 0 or offs[-1] != n_v or np.any(np.diff(offs) < 2):
        fail(os.path.join(folder, g["offsets"]), "offsets are not a valid strand layout")

    # The polylines as a mesh of edge chains, root first; Mesh to Curve starts each curve
    # at the chain end with the lower vertex index, so curves run root to tip (checked below).
    seg_start = np.ones(n_v, dtype=bool)
    seg_start[offs[1:] - 1] = False  # the last vertex of a strand starts no segment
    a = np.nonzero(seg_start)[0]
    edges = np.stack([a, a + 1], axis=1).astype(np.int32)
    me = bpy.data.meshes.new(f"{g['name']}_polylines")
    me.vertices.add(n_v)
    me.vertices.foreach_set("co", pts.ravel())
    me.edges.add(len(edges))
    me.edges.foreach_set("vertices", edges.ravel())
    attr = me.attributes.new("strand_radius", "FLOAT", "POINT")
    attr.data.foreach_set("value", rad)
    me.update()
    src = bpy.data.objects.new(f"{g['name']}_polylines", me)
    scene.collection.objects.link(src)
    src.hide_render = True
    src.hide_viewport = True

    curves = bpy.data.hair_curves.new(g["name"])
    obj = bpy.data.objects.new(g["name"], curves)
    scene.collection.objects.link(obj)
    mat = hair_material(f"{g['name']}_hair", g["material"], offset_sign)
    curves.materials.append(mat)

    tree = bpy.data.node_groups.new(f"{g['name']}_from_polylines", "GeometryNodeTree")
    tree.outputs.new("NodeSocketGeometry", "Geometry")
    nodes, links = tree.nodes, tree.links
    out = nodes.new("NodeGroupOutput")
    info = nodes.new("GeometryNodeObjectInfo")
    info.inputs["Object"].default_value = src
    info.transform_space = "ORIGINAL"
    to_curve = nodes.new("GeometryNodeMeshToCurve")
    radius_attr = nodes.new("GeometryNodeInputNamedAttribute")
    radius_attr.data_type = "FLOAT"
    radius_attr.inputs["Name"].default_value = "strand_radius"
    set_radius = nodes.new("GeometryNodeSetCurveRadius")
    set_mat = nodes.new("GeometryNodeSetMaterial")
    set_mat.inputs["Material"].default_value = mat
    links.new(info.outputs["Geometry"], to_curve.inputs["Mesh"])
    links.new(to_curve.outputs["Curve"], set_radius.inputs["Curve"])
    # The node has one "Attribute" output per data type; only the FLOAT one is enabled.
    float_out = next(o for o in radius_attr.outputs if o.name == "Attribute" and o.enabled)
    links.new(float_out, set_radius.inputs["Radius"])
    links.new(set_radius.outputs["Curve"], set_mat.inputs["Geometry"])
    links.new(set_mat.outputs["Geometry"], out.inputs["Geometry"])
    mod = obj.modifiers.new("from_polylines", "NODES")
    mod.node_group = tree

    # Check what Cycles will get: one curve per strand, root first, our radius.
    dg = bpy.context.evaluated_depsgraph_get()
    ev = obj.evaluated_get(dg).data
    if len(ev.curves) != n_s or len(ev.points) != n_v:
        fail(folder, f"Blender made {len(ev.curves)} curves / {len(ev.points)} points "
                     f"from {n_s} strands / {n_v} vertices")
    first = np.empty(n_s, dtype=np.int32)
    ev.curves.foreach_get("first_point_index", first)
    pos = np.empty(n_v * 3, dtype=np.float32)
    ev.points.foreach_get("position", pos)
    pos = pos.reshape(n_v, 3)
    roots = pos[first]
    if not np.allclose(np.sort(roots, axis=0), np.sort(pts[offs[:-1]], axis=0), atol=1e-6):
        fail(folder, "Blender's curves do not start at the strand roots (tangent direction would flip)")
    r_ev = np.empty(n_v, dtype=np.float32)
    ev.attributes["radius"].data.foreach_get("value", r_ev)
    if not np.allclose(np.sort(r_ev), np.sort(rad), rtol=1e-5):
        fail(folder, f"Blender's curve radii differ from the exported fibre radii: {r_ev[:4]} vs {rad[:4]}")
    return obj


def read_obj(path):
    v, vn, f = [], [], []
    with open(path) as fh:
        for line in fh:
            if line.startswith("v "):
                v.append(line.split()[1:4])
            elif line.startswith("vn "):
                vn.append(line.split()[1:4])
            elif line.startswith("f "):
                f.append([int(t.split("/")[0]) - 1 for t in line.split()[1:4]])
    return (np.array(v, dtype=np.float32), np.array(vn, dtype=np.float32), np.array(f, dtype=np.int32))


def add_mesh(scene, folder, m):
    path = os.path.join(folder, m["file"])
    if not os.path.exists(path):
        fail(path, "missing")
    v, vn, f = read_obj(path)
    me = bpy.data.meshes.new(m["name"])
    me.vertices.add(len(v))
    me.vertices.foreach_set("co", v.ravel())
    me.loops.add(f.size)
    me.loops.foreach_set("vertex_index", f.ravel())
    me.polygons.add(len(f))
    me.polygons.foreach_set("loop_start", np.arange(0, f.size, 3, dtype=np.int32))
    me.polygons.foreach_set("loop_total", np.full(len(f), 3, dtype=np.int32))
    me.polygons.foreach_set("use_smooth", np.ones(len(f), dtype=bool))
    me.update()
    me.validate()
    if len(vn) == len(v):
        me.use_auto_smooth = True  # required for custom normals in 3.4
        me.normals_split_custom_set_from_vertices(vn.tolist())
    me.materials.append(diffuse_material(f"{m['name']}_diffuse", m["albedo"]))
    obj = bpy.data.objects.new(m["name"], me)
    # Cycles offsets shadow rays of smooth meshes along the interpolated normal (default
    # 0.1) to hide the shadow terminator; our path tracer does not.
    obj.cycles.shadow_terminator_geometry_offset = 0.0
    obj.cycles.shadow_terminator_offset = 0.0
    scene.collection.objects.link(obj)
    return obj


def add_lights(scene, lights):
    env = np.zeros(3)
    for i, l in enumerate(lights):
        t = l["type"]
        if t == "environment":
            env += np.array(l["radiance"])
            continue
        kind = {"directional": "SUN", "point": "POINT", "spot": "SPOT"}[t]
        data = bpy.data.lights.new(f"light_{i}", kind)
        data.color = l["color"]
        data.cycles.cast_shadow = bool(l["shadows"])
        if t == "directional":
            data.energy = l["intensity"]  # W/m^2: irradiance on a perpendicular plane
            data.angle = 0.0
        else:
            data.energy = 4.0 * math.pi * l["intensity"]  # W; radiant intensity = W / 4 pi
            data.shadow_soft_size = 0.0
        if t == "spot":
            data.spot_size = math.radians(l["angle_deg"])
            data.spot_blend = 0.0
        obj = bpy.data.objects.new(f"light_{i}", data)
        scene.collection.objects.link(obj)
        if t == "directional":
            obj.matrix_world = direction_matrix(l["direction"])
        elif t == "point":
            obj.matrix_world = Matrix.Translation(l["position"])
        else:
            m = direction_matrix(l["direction"])
            m.translation = Vector(l["position"])
            obj.matrix_world = m
    world = bpy.data.worlds.new("environment")
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = (env[0], env[1], env[2], 1.0)
    bg.inputs["Strength"].default_value = 1.0
    scene.world = world


def add_camera(scene, cam, resolution):
    data = bpy.data.cameras.new("camera")
    data.sensor_fit = "VERTICAL"
    data.angle_y = math.radians(cam["fov_y_deg"])
    data.clip_start = cam["near"]
    data.clip_end = cam["far"]
    obj = bpy.data.objects.new("camera", data)
    scene.collection.objects.link(obj)
    obj.matrix_world = look_at(cam["position"], cam["target"], cam["up"])
    scene.camera = obj
    scene.render.resolution_x, scene.render.resolution_y = resolution
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = scene.render.pixel_aspect_y = 1.0


def configure_cycles(scene, a):
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.samples = a["spp"]
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.seed = a["seed"]
    c.use_animated_seed = False
    c.max_bounces = c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = 64
    c.volume_bounces = c.transparent_max_bounces = 64
    c.min_light_bounces = 0
    c.sample_clamp_direct = c.sample_clamp_indirect = 0.0  # defaults clamp indirect at 10
    c.blur_glossy = 0.0  # the default 'filter glossy' widens the hair lobes
    c.caustics_reflective = c.caustics_refractive = True
    c.light_sampling_threshold = 0.0
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    c.film_exposure = 1.0
    scene.render.film_transparent = False
    scene.cycles_curves.shape = "THICK"
    scene.render.threads_mode = "FIXED"
    scene.render.threads = a["threads"]
    scene.render.use_persistent_data = False
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    s = scene.render.image_settings
    s.file_format = "OPEN_EXR"
    s.color_mode = "RGB"
    s.color_depth = "32"
    s.exr_codec = "ZIP"


def main():
    a = parse_args()
    folder = a["dir"]
    meta_path = os.path.join(folder, "blender_scene.json")
    if not os.path.exists(meta_path):
        fail(meta_path, "missing (run `strandlab export-blender SCENE --out DIR` first)")
    with open(meta_path) as fh:
        meta = json.load(fh)
    if meta.get("format") != "strandlab-blender-export":
        fail(meta_path, "not a strandlab export")

    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    configure_cycles(scene, a)
    add_camera(scene, meta["camera"], meta["resolution"])
    add_lights(scene, meta["lights"])
    for m in meta["meshes"]:
        add_mesh(scene, folder, m)
    for k, g in enumerate(meta["grooms"]):
        add_groom(scene, folder, g, k, a["offset_sign"])
    if a["blend"]:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(a["blend"]))

    # Cycles prints its progress ("Time:00:00.47 | ... | Sample 0/16") to stdout: capture it
    # to split the render time into scene sync + BVH build and sampling.
    log_path = os.path.abspath(a["out"]) + ".log"
    sys.stdout.flush()
    saved = os.dup(1)
    with open(log_path, "w") as log:
        os.dup2(log.fileno(), 1)
        try:
            c0 = resource.getrusage(resource.RUSAGE_SELF)
            t0 = time.perf_counter()
            bpy.ops.render.render(write_still=False)
            t1 = time.perf_counter()
            c1 = resource.getrusage(resource.RUSAGE_SELF)
        finally:
            sys.stdout.flush()
            os.dup2(saved, 1)
            os.close(saved)
    with open(log_path) as log:
        lines = log.read().splitlines()
    os.remove(log_path)
    clock = {}
    for line in lines:
        m = re.search(r"Time:(\d+):(\d+\.\d+).*\| (Sample 0/\d+|Finished)$", line)
        if m:
            clock["Finished" if m.group(3) == "Finished" else "start"] = 60 * int(m.group(1)) + float(m.group(2))
    out = os.path.abspath(a["out"])
    os.makedirs(os.path.dirname(out), exist_ok=True)
    bpy.data.images["Render Result"].save_render(out, scene=scene)

    stats = {"renderer": "cycles", "blender": bpy.app.version_string, "spp": a["spp"], "seed": a["seed"],
             "threads": a["threads"], "offset_sign": a["offset_sign"], "render_s": t1 - t0,
             "render_cpu_s": (c1.ru_utime + c1.ru_stime) - (c0.ru_utime + c0.ru_stime),
             "sampling_s": clock["Finished"] - clock["start"] if len(clock) == 2 else None,
             "setup_s": clock.get("start"),
             "scene": meta["scene"], "scene_hash": meta["scene_hash"], "resolution": meta["resolution"],
             "out": out}
    print("render_cycles: " + json.dumps(stats))
    if a["stats"]:
        with open(a["stats"], "w") as fh:
            json.dump(stats, fh, indent=2)


main()
