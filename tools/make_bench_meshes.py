#!/usr/bin/env python3
"""Writes the big meshes `zrak bench --mesh` is measured on beside the repository's models.

    tools/make_bench_meshes.py OUT_DIR [--dragon PATH/dragon_vrip_res2.ply] [--terrain-side 709]
    build/tools/zrak/zrak bench --mesh OUT_DIR/terrain_1m.ply --embree
    build/tools/zrak/zrak bench --mesh OUT_DIR/dragon_x4.ply --embree

terrain_1m.ply: a heightfield of (side - 1)² × 2 triangles (side 709: 1,002,528) over a
100 × 100 square, heights from a few octaves of sines: rolling hills with ridges, the kind of
surface the terrain demo flies over.

dragon_x4.ply (only with --dragon): every triangle of the Stanford dragon's res2 scan cut into
four at its edge midpoints (shared midpoints, so the mesh stays watertight where it was):
202,520 × 4 = 810,080 triangles on the scanned shape, a stand-in for the full-resolution
871K scan, which the project does not have.

Both binary little-endian PLY. Pure Python, no packages; the same arguments write the same files.
"""

import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_many_meshes import write_ply  # noqa: E402  (binary little-endian PLY, the same writer)


def terrain(side):
    def height(x, z):
        h = 0.0
        for octave, (fx, fz, amp) in enumerate([(0.05, 0.04, 6.0), (0.13, 0.11, 2.0), (0.31, 0.27, 0.7),
                                                  (0.77, 0.69, 0.25)]):
            h += amp * math.sin(fx * x + 1.3 * octave) * math.cos(fz * z - 0.7 * octave)
        return h + 1.5 * abs(math.sin(0.021 * (x + z)))  # ridges

    size = 100.0
    vertices = []
    for j in range(side):
        for i in range(side):
            x = -size / 2 + size * i / (side - 1)
            z = -size / 2 + size * j / (side - 1)
            vertices.append((x, height(x, z), z))
    faces = []
    for j in range(side - 1):
        for i in range(side - 1):
            a = j * side + i
            faces.append((a, a + side, a + 1))
            faces.append((a + 1, a + side, a + side + 1))
    return vertices, faces


def read_ascii_ply(path):
    with open(path, "r") as f:
        if f.readline().strip() != "ply":
            sys.exit(f"{path}: not a PLY file")
        vertex_count = face_count = 0
        line = ""
        while line != "end_header":
            line = f.readline()
            if not line:
                sys.exit(f"{path}: no end_header")
            line = line.strip()
            if line.startswith("format") and "ascii" not in line:
                sys.exit(f"{path}: only ASCII PLY is read here")
            if line.startswith("element vertex"):
                vertex_count = int(line.split()[2])
            if line.startswith("element face"):
                face_count = int(line.split()[2])
        vertices = [tuple(float(t) for t in f.readline().split()[:3]) for _ in range(vertex_count)]
        faces = []
        for n in range(face_count):
            fields = f.readline().split()
            if not fields or int(fields[0]) != 3:
                sys.exit(f"{path}: face {n} is not a triangle")
            faces.append(tuple(int(t) for t in fields[1:4]))
    return vertices, faces


def subdivide(vertices, faces):
    vertices = list(vertices)
    midpoint = {}

    def mid(a, b):
        key = (a, b) if a < b else (b, a)
        if key not in midpoint:
            va, vb = vertices[a], vertices[b]
            vertices.append(tuple(0.5 * (p + q) for p, q in zip(va, vb)))
            midpoint[key] = len(vertices) - 1
        return midpoint[key]

    out = []
    for a, b, c in faces:
        ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
        out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
    return vertices, out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("out_dir")
    p.add_argument("--dragon", help="dragon_vrip_res2.ply (ASCII), to write dragon_x4.ply")
    p.add_argument("--terrain-side", type=int, default=709, help="heightfield vertices per side")
    a = p.parse_args()
    if a.terrain_side < 2:
        sys.exit("--terrain-side: at least 2")
    os.makedirs(a.out_dir, exist_ok=True)
    v, f = terrain(a.terrain_side)
    write_ply(os.path.join(a.out_dir, "terrain_1m.ply"), v, f)
    print(f"{a.out_dir}/terrain_1m.ply: {len(f)} triangles")
    if a.dragon:
        v, f = subdivide(*read_ascii_ply(a.dragon))
        write_ply(os.path.join(a.out_dir, "dragon_x4.ply"), v, f)
        print(f"{a.out_dir}/dragon_x4.ply: {len(f)} triangles")


if __name__ == "__main__":
    main()
