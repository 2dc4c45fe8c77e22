#!/usr/bin/env python3
"""Writes a scene of many meshes, to time how fast a big scene sets up.

    tools/make_many_meshes.py OUT_DIR [--meshes 300] [--triangles 1500000] [--instanced 0]
                              [--seed 1]
    build/tools/zrak/zrak render OUT_DIR/many_meshes.json --size 64 -o /tmp/x.png

OUT_DIR gets `many_meshes.json` (docs/scene-format.md) and `meshes/mesh_NNN.ply` (binary PLY):
a 20 x 6 x 20 room (floor, walls and ceiling are meshes too) with displaced spheres, rocks
and terrain patches of 1K to 20K triangles each (sizes spread evenly on a log scale, then
scaled so the total is about --triangles) standing around it and on shelves. Every mesh is
static geometry, so `zrak render` bakes them all into one kd-tree; with --instanced K, K of
them are sub-scenes instead, each placed by one or two instances (one kd-tree each, built
side by side). The same seed writes the same files. Pure Python: no packages needed.
"""

import argparse
import json
import math
import os
import random
import struct
import sys


def write_ply(path, vertices, faces):
    """Binary little-endian PLY: float x y z, faces as uchar count + int indices."""
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        f"element vertex {len(vertices)}\n"
        "property float x\nproperty float y\nproperty float z\n"
        f"element face {len(faces)}\n"
        "property list uchar int vertex_indices\nend_header\n"
    )
    with open(path, "wb") as f:
        f.write(header.encode("ascii"))
        f.write(b"".join(struct.pack("<3f", *v) for v in vertices))
        f.write(b"".join(struct.pack("<B3i", 3, *t) for t in faces))


def bumps(rng, count):
    """A few random sine waves over the unit sphere: a smooth, seeded displacement."""
    waves = []
    for _ in range(count):
        d = [rng.gauss(0, 1) for _ in range(3)]
        n = math.sqrt(sum(c * c for c in d)) or 1.0
        waves.append(([c / n for c in d], rng.uniform(2, 9), rng.uniform(0, 6.3), rng.uniform(0.02, 0.09)))

    def at(x, y, z):
        return sum(a * math.sin(k * (d[0] * x + d[1] * y + d[2] * z) + p) for d, k, p, a in waves)

    return at


def displaced_sphere(rng, triangles):
    """A UV sphere of about `triangles` triangles, radius 1 ± bumps, centred at the origin."""
    slices = max(6, int(round(math.sqrt(triangles))))
    stacks = max(3, triangles // (2 * slices) + 1)
    bump = bumps(rng, 6)
    vertices = [(0.0, 1.0 + bump(0, 1, 0), 0.0)]
    for i in range(1, stacks):
        theta = math.pi * i / stacks
        for j in range(slices):
            phi = 2 * math.pi * j / slices
            x, y, z = math.sin(theta) * math.cos(phi), math.cos(theta), math.sin(theta) * math.sin(phi)
            r = 1.0 + bump(x, y, z)
            vertices.append((r * x, r * y, r * z))
    vertices.append((0.0, -1.0 + bump(0, -1, 0), 0.0))
    bottom = len(vertices) - 1
    ring = lambda i, j: 1 + (i - 1) * slices + j % slices
    faces = [(0, ring(1, j + 1), ring(1, j)) for j in range(slices)]
    for i in range(1, stacks - 1):
        for j in range(slices):
            a, b, c, d = ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)
            faces += [(a, b, c), (a, c, d)]
    faces += [(ring(stacks - 1, j), ring(stacks - 1, j + 1), bottom) for j in range(slices)]
    return vertices, faces


def displaced_grid(rng, triangles, size=2.0, height=0.4):
    """A size x size height field of about `triangles` triangles in y = 0 ± height."""
    n = max(2, int(round(math.sqrt(triangles / 2))))
    bump = bumps(rng, 5)
    vertices = []
    for i in range(n + 1):
        for j in range(n + 1):
            u, v = i / n - 0.5, j / n - 0.5
            vertices.append((u * size, height * bump(u * 2, 0.3, v * 2) / 0.09, v * size))
    faces = []
    for i in range(n):
        for j in range(n):
            a, b = i * (n + 1) + j, (i + 1) * (n + 1) + j
            faces += [(a, a + 1, b + 1), (a, b + 1, b)]
    return vertices, faces


def flat_grid(n, corner, edge_u, edge_v):
    """A flat n x n quad grid (2 n² triangles): the room's floor, walls and ceiling."""
    vertices = [
        tuple(corner[k] + edge_u[k] * i / n + edge_v[k] * j / n for k in range(3))
        for i in range(n + 1)
        for j in range(n + 1)
    ]
    faces = []
    for i in range(n):
        for j in range(n):
            a, b = i * (n + 1) + j, (i + 1) * (n + 1) + j
            faces += [(a, b, b + 1), (a, b + 1, a + 1)]
    return vertices, faces


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out_dir")
    parser.add_argument("--meshes", type=int, default=300, help="meshes in all, the room's six included")
    parser.add_argument("--triangles", type=int, default=1_500_000, help="about this many in all")
    parser.add_argument("--instanced", type=int, default=0, help="meshes that are sub-scenes placed by instances")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    if args.meshes < 7 or args.triangles < 1000 * args.meshes or not 0 <= args.instanced <= args.meshes - 6:
        sys.exit("make_many_meshes.py: need --meshes >= 7, --triangles >= 1000 per mesh, "
                 "0 <= --instanced <= --meshes - 6")

    rng = random.Random(args.seed)
    os.makedirs(os.path.join(args.out_dir, "meshes"), exist_ok=True)

    # The room: six 40 x 40 grids (3200 triangles each).
    room = [
        ((-10, 0, -10), (20, 0, 0), (0, 0, 20)),  # floor
        ((-10, 6, -10), (0, 0, 20), (20, 0, 0)),  # ceiling
        ((-10, 0, -10), (0, 6, 0), (20, 0, 0)),   # back
        ((-10, 0, 10), (20, 0, 0), (0, 6, 0)),    # front
        ((-10, 0, -10), (0, 0, 20), (0, 6, 0)),   # left
        ((10, 0, -10), (0, 6, 0), (0, 0, 20)),    # right
    ]
    room_triangles = 2 * 40 * 40 * len(room)

    # The other meshes' sizes: log-uniform over 1K … 20K, scaled to the total.
    others = args.meshes - len(room)
    sizes = [math.exp(rng.uniform(math.log(1000), math.log(20000))) for _ in range(others)]
    scale = max(1.0, args.triangles - room_triangles) / sum(sizes)
    sizes = [max(200, int(s * scale)) for s in sizes]

    objects, sub_scenes, instances = [], {}, []
    total = 0
    for k, (corner, u, v) in enumerate(room):
        name = f"mesh_{k:03d}"
        vertices, faces = flat_grid(40, corner, u, v)
        write_ply(os.path.join(args.out_dir, "meshes", name + ".ply"), vertices, faces)
        objects.append({"mesh": f"meshes/{name}.ply", "name": name, "material": "wall"})
        total += len(faces)

    instanced = set(rng.sample(range(others), args.instanced))
    kinds = ["sphere", "rock", "terrain"]
    for i, triangles in enumerate(sizes):
        name = f"mesh_{i + len(room):03d}"
        kind = kinds[i % 3]
        if kind == "terrain":
            vertices, faces = displaced_grid(rng, triangles)
        else:
            vertices, faces = displaced_sphere(rng, triangles)
        write_ply(os.path.join(args.out_dir, "meshes", name + ".ply"), vertices, faces)
        total += len(faces)
        # On the floor, or on one of the shelves along the back and side walls.
        size = rng.uniform(0.25, 0.9)
        if rng.random() < 0.3:
            x, z = rng.choice([(rng.uniform(-9, 9), -9.2), (-9.2, rng.uniform(-9, 9)), (9.2, rng.uniform(-9, 9))])
            y = rng.choice([1.5, 3.0, 4.5]) + size * 0.5
        else:
            x, z, y = rng.uniform(-8.5, 8.5), rng.uniform(-8.5, 8.5), size * (0.4 if kind == "terrain" else 1.0)
        transform = {
            "translate": [round(x, 3), round(y, 3), round(z, 3)],
            "rotate": {"axis": [0, 1, 0], "angle": round(rng.uniform(0, 360), 1)},
            "scale": round(size if kind != "terrain" else size * 1.5, 3),
        }
        material = rng.choice(["clay", "stone", "plastic", "metal"])
        if i in instanced:
            sub_scenes[name] = {"objects": [{"mesh": f"meshes/{name}.ply", "material": material}]}
            instances.append({"sub_scene": name, "transform": transform})
            if rng.random() < 0.5:  # a second copy elsewhere on the floor
                again = dict(transform, translate=[round(rng.uniform(-8.5, 8.5), 3), transform["translate"][1],
                                                   round(rng.uniform(-8.5, 8.5), 3)])
                instances.append({"sub_scene": name, "transform": again})
        else:
            objects.append({"mesh": f"meshes/{name}.ply", "name": name, "material": material,
                            "transform": transform})

    scene = {
        "camera": {"position": [0, 3.5, 9.5], "look_at": [0, 1.2, 0], "fov": 60},
        "settings": {"size": [640, 400], "spp": 1, "depth": 2, "area_samples": 4},
        "lights": [
            {"type": "point", "name": "key", "position": [3, 5.5, 4], "intensity": 0.8},
            {"type": "rectangle", "name": "ceiling", "position": [0, 5.95, 0], "edge_u": [4, 0, 0],
             "edge_v": [0, 0, -4], "intensity": 1.5},
        ],
        "materials": {
            "wall": {"color": [0.75, 0.72, 0.68]},
            "clay": {"color": [0.7, 0.35, 0.2]},
            "stone": {"color": [0.5, 0.5, 0.52], "ks": 0.1},
            "plastic": {"color": [0.1, 0.35, 0.8], "ks": 0.5, "shininess": 60},
            "metal": {"color": [0.9, 0.8, 0.5], "kd": 0.3, "ks": 0.6, "kr": 0.3},
        },
        "objects": objects,
    }
    if sub_scenes:
        scene["sub_scenes"] = sub_scenes
        scene["instances"] = instances
    path = os.path.join(args.out_dir, "many_meshes.json")
    with open(path, "w") as f:
        # One key per line at the top, one entry per line in the arrays and objects below it.
        f.write("// Written by tools/make_many_meshes.py " + " ".join(sys.argv[1:]) + "\n{\n")
        keys = list(scene)
        for k, key in enumerate(keys):
            value = scene[key]
            f.write(f' "{key}": ')
            if isinstance(value, list):
                f.write("[\n" + ",\n".join("  " + json.dumps(e) for e in value) + "\n ]")
            elif key in ("materials", "sub_scenes"):
                f.write("{\n" + ",\n".join(f"  {json.dumps(n)}: {json.dumps(e)}" for n, e in value.items()) + "\n }")
            else:
                f.write(json.dumps(value))
            f.write(",\n" if k + 1 < len(keys) else "\n")
        f.write("}\n")
    print(f"{path}: {args.meshes} meshes ({len(sub_scenes)} as sub-scenes, {len(instances)} instances), "
          f"{total} triangles")


if __name__ == "__main__":
    main()
