#!/usr/bin/env python3
"""Seed corpora for the fuzz targets (tests/fuzz/README.md), written at run time so that the
repository holds only the small text seeds of tests/fuzz/corpus/: for each target, those,
small files from tests/data and scenes/, and binary files made here (PLY, MS3D, glTF, PNG,
rays) that reach every section of their format.

Usage: make_seeds.py REPO_ROOT OUT_DIR   (writes OUT_DIR/<target>/…)
"""
import base64
import json
import os
import shutil
import struct
import sys
import zlib

root, out = sys.argv[1], sys.argv[2]


def target_dir(name):
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    return d


def put(target, name, data):
    with open(os.path.join(target_dir(target), name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def copy(target, *paths, limit=64 * 1024):
    for p in paths:
        full = os.path.join(root, p)
        if os.path.isfile(full) and os.path.getsize(full) <= limit:
            shutil.copy(full, os.path.join(target_dir(target), os.path.basename(p)))


def copy_glob(target, folder, ext, limit=64 * 1024):
    full = os.path.join(root, folder)
    if not os.path.isdir(full):
        return
    for name in sorted(os.listdir(full)):
        if name.lower().endswith(ext):
            copy(target, os.path.join(folder, name), limit=limit)


# The committed text seeds first.
committed = os.path.join(root, "tests", "fuzz", "corpus")
for t in sorted(os.listdir(committed)):
    for name in sorted(os.listdir(os.path.join(committed, t))):
        copy(t, os.path.join("tests", "fuzz", "corpus", t, name))

# --- JSON scenes, AFF, OBJ: the repository's own small files ---------------------------------
copy("scene_json", "scenes/cornell_spheres.json", "scenes/showcase/showcase.json", "scenes/instances/instances.json",
     "scenes/characters/dwarf/dwarf1.ms3d.clips.json")
copy("aff", "scenes/bart/robots/aff/Robot.aff", "scenes/bart/robots/aff/color1.aff", "scenes/bart/kitchen/aff/car.aff",
     "scenes/bart/kitchen/aff/oven.aff", "scenes/bart/kitchen/aff/handle.aff", "scenes/bart/robots/aff/lu_leg.aff",
     limit=16 * 1024)
copy_glob("obj_convention", "tests/data/obj-edgecases", ".obj", limit=16 * 1024)
copy("obj_convention", "tests/data/cornell-box/cornell_box.obj", "scenes/showcase/floor.obj")

# --- PLY -------------------------------------------------------------------------------------
tri_xyz = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 1.0, 0.5)]
faces = [(0, 1, 2), (1, 3, 2)]


def ply(fmt, with_normals=False, extra_element=False):
    props = "property float x\nproperty float y\nproperty float z\n"
    if with_normals:
        props += "property float nx\nproperty float ny\nproperty float nz\n"
    head = ("ply\nformat %s 1.0\ncomment zrak fuzz seed\nelement vertex %d\n%s"
            "element face %d\nproperty list uchar int vertex_indices\n" % (fmt, len(tri_xyz), props, len(faces)))
    if extra_element:
        head += "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
    head += "end_header\n"
    if fmt == "ascii":
        body = ""
        for v in tri_xyz:
            body += " ".join(str(c) for c in v) + (" 0 0 1" if with_normals else "") + "\n"
        for f in faces:
            body += "3 %d %d %d\n" % f
        if extra_element:
            body += "0 1\n"
        return (head + body).encode()
    e = "<" if fmt == "binary_little_endian" else ">"
    body = b""
    for v in tri_xyz:
        body += struct.pack(e + "3f", *v) + (struct.pack(e + "3f", 0, 0, 1) if with_normals else b"")
    for f in faces:
        body += struct.pack(e + "B3i", 3, *f)
    if extra_element:
        body += struct.pack(e + "2i", 0, 1)
    return head.encode() + body


put("ply", "ascii.ply", ply("ascii"))
put("ply", "ascii_normals_edge.ply", ply("ascii", True, True))
put("ply", "le.ply", ply("binary_little_endian"))
put("ply", "be_normals.ply", ply("binary_big_endian", True))
put("ply", "le_edge.ply", ply("binary_little_endian", False, True))
bunny = os.path.join(root, "scenes", "bunny", "bun_zipper.ply")
if os.path.isfile(bunny):
    with open(bunny, "rb") as f:
        put("ply", "bunny_head.ply", f.read(2048))

# --- MS3D (MilkShape 3D 1.8, version 4): 4 vertices, 2 triangles, a group, a material, two
# joints with rotation and translation keys. -----------------------------------------------


def ms3d():
    b = b"MS3D000000" + struct.pack("<i", 4)
    b += struct.pack("<H", len(tri_xyz))
    for i, v in enumerate(tri_xyz):
        b += struct.pack("<B3fbB", 0, *v, 0 if i < 2 else 1, 1)
    b += struct.pack("<H", len(faces))
    for f in faces:
        b += struct.pack("<H3H", 0, *f) + struct.pack("<9f", *([0, 0, 1] * 3))
        b += struct.pack("<3f3f", 0, 1, 0, 0, 0, 1) + struct.pack("<BB", 1, 0)
    b += struct.pack("<H", 1)  # groups
    b += struct.pack("<B32sH", 0, b"body", len(faces)) + struct.pack("<%dH" % len(faces), *range(len(faces)))
    b += struct.pack("<b", 0)
    b += struct.pack("<H", 1)  # materials
    b += struct.pack("<32s", b"skin") + struct.pack("<16f", *([0.2] * 4 + [0.8] * 4 + [0.0] * 8))
    b += struct.pack("<ffb128s128s", 10.0, 1.0, 0, b"", b"")
    b += struct.pack("<ffi", 24.0, 0.0, 30)
    b += struct.pack("<H", 2)  # joints
    for name, parent in ((b"root", b""), (b"arm", b"root")):
        b += struct.pack("<B32s32s3f3fHH", 0, name, parent, 0, 0, 0, 0, 0.5, 0, 2, 2)
        b += struct.pack("<4f4f", 1.0, 0, 0, 0, 30.0, 0, 1.5, 0)
        b += struct.pack("<4f4f", 1.0, 0, 0, 0, 30.0, 0.5, 0, 0)
    # Sub-version 1 comments (none of each kind), then sub-version 1 vertex extras.
    b += struct.pack("<i", 1) + struct.pack("<iiii", 0, 0, 0, 0)
    b += struct.pack("<i", 1) + b"".join(struct.pack("<3bb", 1, -1, -1, 100) for _ in tri_xyz)
    return b


put("ms3d", "two_joints.ms3d", ms3d())
put("ms3d", "header_only.ms3d", b"MS3D000000" + struct.pack("<i", 4))

# --- glTF: one animated, skinned triangle, as .gltf (data URI) and as .glb --------------------


def gltf_parts(interpolation="LINEAR"):
    times = struct.pack("<2f", 0.0, 1.0)
    keys = 3 if interpolation == "CUBICSPLINE" else 1
    trans = struct.pack("<%df" % (6 * keys), *([0.0, 0.0, 0.0] * keys + [1.0, 0.0, 0.0] * keys))
    rot = struct.pack("<%df" % (8 * keys), *([0.0, 0.0, 0.0, 1.0] * keys + [0.0, 0.7071, 0.0, 0.7071] * keys))
    pos = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    joints = struct.pack("<12B", *([0, 0, 0, 0] * 3))
    weights = struct.pack("<12f", *([1.0, 0.0, 0.0, 0.0] * 3))
    ibm = struct.pack("<16f", 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1)
    blobs = [times, trans, rot, pos, joints, weights, ibm]
    views, offset, data = [], 0, b""
    for blob in blobs:
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": len(blob)})
        data += blob
        offset += len(blob)
    acc = [
        {"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0.0], "max": [1.0]},
        {"bufferView": 1, "componentType": 5126, "count": 2 * keys, "type": "VEC3"},
        {"bufferView": 2, "componentType": 5126, "count": 2 * keys, "type": "VEC4"},
        {"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
        {"bufferView": 4, "componentType": 5121, "count": 3, "type": "VEC4"},
        {"bufferView": 5, "componentType": 5126, "count": 3, "type": "VEC4"},
        {"bufferView": 6, "componentType": 5126, "count": 1, "type": "MAT4"},
    ]
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"name": "skinned", "mesh": 0, "skin": 0}, {"name": "bone", "translation": [0, 0, 0]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 3, "JOINTS_0": 4, "WEIGHTS_0": 5}}]}],
        "skins": [{"joints": [1], "inverseBindMatrices": 6}],
        "animations": [{"name": "move", "samplers": [
            {"input": 0, "output": 1, "interpolation": interpolation},
            {"input": 0, "output": 2, "interpolation": interpolation}],
            "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}},
                         {"sampler": 1, "target": {"node": 1, "path": "rotation"}}]}],
        "accessors": acc,
        "bufferViews": views,
        "buffers": [{"byteLength": len(data)}],
    }
    return doc, data


for interp in ("LINEAR", "STEP", "CUBICSPLINE"):
    doc, data = gltf_parts(interp)
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
    put("gltf", "skinned_%s.gltf" % interp.lower(), json.dumps(doc, separators=(",", ":")))
doc, data = gltf_parts()
js = json.dumps(doc, separators=(",", ":")).encode()
js += b" " * (-len(js) % 4)
data += b"\0" * (-len(data) % 4)
glb = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(data), b"BIN\0") + data
put("gltf", "skinned.glb", struct.pack("<4sII", b"glTF", 2, 12 + len(glb)) + glb)
copy("gltf", "tests/data/gltf-box-animated/BoxAnimated.glb", "tests/data/gltf-InterpolationTest/InterpolationTest.glb")

# --- Images ----------------------------------------------------------------------------------


def png(width, height, color_type, bit_depth, rows, plte=None, interlace=0):
    def chunk(kind, payload):
        return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload))
    raw = b"".join(b"\0" + r for r in rows)
    b = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0, interlace))
    if plte:
        b += chunk(b"PLTE", plte)
    return b + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


put("image", "rgb8.png", png(2, 2, 2, 8, [bytes([255, 0, 0, 0, 255, 0]), bytes([0, 0, 255, 9, 9, 9])]))
put("image", "grey8.png", png(1, 1, 0, 8, [b"\x80"]))
put("image", "rgba8.png", png(2, 1, 6, 8, [bytes([1, 2, 3, 4, 5, 6, 7, 8])]))
put("image", "grey16.png", png(2, 1, 0, 16, [bytes([0, 1, 255, 255])]))
put("image", "palette.png", png(2, 2, 3, 8, [b"\x00\x01", b"\x01\x00"], plte=bytes([255, 0, 0, 0, 0, 255])))
put("image", "ga8.png", png(1, 2, 4, 8, [b"\x10\xff", b"\x20\x80"]))
put("image", "tiny.ppm", b"P6\n2 1\n255\n" + bytes([255, 0, 0, 0, 255, 0]))
copy("image", "scenes/showcase/checker.png")

# --- Rays ------------------------------------------------------------------------------------
ray = lambda *v: struct.pack("<8f", *v)
put("rays", "two.bin", ray(0, 0, 5, 0, 0, 0, -1, float("inf")) + ray(0.2, 0.1, 5, 0.001, 0, 0, -1, 100))
put("rays", "one.bin", ray(1, 2, 3, 0, 0, 1, 0, 10))
