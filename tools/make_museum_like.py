#!/usr/bin/env python3
"""Writes a Museum-like BART scene: the animated art piece of museum5 as far as
docs/bart-format.md describes it -- 1,024 animated triangles (`tpa`), 5 keys each at t = 0 … 4,
normals unit only at t = 3 and about 1e-3 long elsewhere, frozen before 0 and after 4 -- in a
room with pillars, lit by two lights at (±4, 4.5, 0), `a -1.0 5.0 300`, 800 × 600, 45°. BART's own
museum5 is not in the repository; this one has its shape, not its geometry: a tetrahedron
subdivided 4 times (4 · 4^4 = 1,024 triangles) that goes from a flat disk (t = 0) to a sphere
(t = 2) to a twisted one (t = 3) to its triangles flying apart (t = 4). The camera is static.

  tools/make_museum_like.py out/museum_like.aff [--pillars N]
  build/tools/zrak/zrak bart out/museum_like.aff --size 256x192 --frames 0:59
"""
import argparse
import math


def normalize(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def subdivided_tetrahedron(levels):
    verts = [normalize(v) for v in [(1, 1, 1), (-1, -1, 1), (-1, 1, -1), (1, -1, -1)]]
    tris = [(verts[0], verts[1], verts[2]), (verts[0], verts[3], verts[1]),
            (verts[0], verts[2], verts[3]), (verts[1], verts[3], verts[2])]
    for _ in range(levels):
        out = []
        for a, b, c in tris:
            ab = normalize(tuple((x + y) / 2 for x, y in zip(a, b)))
            bc = normalize(tuple((x + y) / 2 for x, y in zip(b, c)))
            ca = normalize(tuple((x + y) / 2 for x, y in zip(c, a)))
            out += [(a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)]
        tris = out
    return tris


def key_shape(p, t, tri_index, centroid):
    """Where sphere point p (unit) is at key time t (0 … 4); returns position, normal."""
    x, y, z = p
    cy = 2.5
    if t == 0:  # a flat disk at y = 1.5
        return (0.46 * x, 1.5 + 0.07 * y, 0.47 * z), (0.0, 1e-3, 0.0)
    if t == 1:  # an ellipsoid
        return (0.5 * x, cy - 0.5 + 0.6 * y, 0.5 * z), (1e-3 * x, 1e-3 * y, 1e-3 * z)
    if t == 2:  # the sphere of radius 0.5 around (0, 2.5, 0)
        return (0.5 * x, cy + 0.5 * y, 0.5 * z), (1e-3 * x, 1e-3 * y, 1e-3 * z)
    if t == 3:  # twisted about y, unit normals
        a = 1.2 * y
        c, s = math.cos(a), math.sin(a)
        return (0.5 * (c * x - s * z), cy + 0.5 * y, 0.5 * (s * x + c * z)), (c * x - s * z, y, s * x + c * z)
    # t == 4: every triangle pushed out along its centroid, spread over the room's corner
    k = 0.6 + 0.4 * ((tri_index * 7919) % 101) / 100.0
    cx, cy2, cz = centroid
    return (0.25 + 0.5 * x + k * cx, 2.95 + 0.5 * y + 1.45 * k * cy2, 0.5 * z + 0.55 * k * cz), \
        (1e-3 * x, 1e-3 * y, 1e-3 * z)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--pillars", type=int, default=8, help="pillars around the art piece (cylinders)")
    a = ap.parse_args()
    lines = [
        "% Museum-like BART scene written by tools/make_museum_like.py (not BART's museum5)",
        "v from 0 2.2 6.5 at 0 2.4 0 up 0 1 0 angle 45 hither 0.1 resolution 800 600",
        "a -1.0 5.0 300  % the last number is the number of frames",
        "b 0.5 0.5 1.0",
        "l -4 4.5 0 0.5 0.5 0.5",
        "l 4 4.5 0 0.5 0.5 0.5",
        # the room: floor, back wall, two side walls
        "fm 0.2 0.2 0.2  0.7 0.65 0.6  0 0 0  1 0 1",
        "p 4 -6 0 -6  -6 0 6  6 0 6  6 0 -6",
        "fm 0.2 0.2 0.2  0.8 0.8 0.75  0 0 0  1 0 1",
        "p 4 -6 0 -6  6 0 -6  6 6 -6  -6 6 -6",
        "p 4 -6 0 -6  -6 6 -6  -6 6 6  -6 0 6",
        "p 4 6 0 -6  6 0 6  6 6 6  6 6 -6",
        "fm 0.1 0.1 0.1  0.3 0.3 0.35  0.5 0.5 0.5  40 0 1",
    ]
    for i in range(a.pillars):
        ang = 2 * math.pi * i / a.pillars
        x, z = 2.5 * math.cos(ang), 2.5 * math.sin(ang) - 1.0
        lines.append(f"c {x:.5f} 0 {z:.5f} 0.08  {x:.5f} 3.5 {z:.5f} 0.08")
    lines.append("fm 0.2 0.15 0.1  0.9 0.6 0.3  0.4 0.4 0.4  30 0 1")
    tris = subdivided_tetrahedron(4)
    assert len(tris) == 1024
    for i, tri in enumerate(tris):
        centroid = normalize(tuple(sum(c) / 3 for c in zip(*tri)))
        lines.append("tpa 5")
        for t in range(5):
            lines.append(str(t))
            for p in tri:
                pos, nrm = key_shape(p, t, i, centroid)
                lines.append("  %.6g %.6g %.6g  %.6g %.6g %.6g" % (pos + nrm))
    with open(a.out, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
