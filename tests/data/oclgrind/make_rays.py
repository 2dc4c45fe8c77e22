#!/usr/bin/env python3
"""make_rays.py OUT [N]: N rays (default 64) in zrak trace's format (8 little-endian floats:
origin xyz, tmin, direction xyz, tmax) from a ring around the unit cube of
tests/data/obj-edgecases/cube.obj (0..2 on each axis) towards points inside it, some past it,
a few with an axis-parallel direction and a finite tmax: hits, misses and the slab cases."""
import math, struct, sys

out, n = sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 64
with open(out, 'wb') as f:
    for i in range(n):
        a = 2 * math.pi * i / n
        o = (1 + 4 * math.cos(a), 1 + 1.5 * math.sin(3 * a), 1 + 4 * math.sin(a))
        target = (1 + 1.4 * math.sin(7 * a), 1 + 1.4 * math.cos(5 * a), 1 + 1.4 * math.sin(11 * a))
        d = [t - s for t, s in zip(target, o)]
        if i % 8 == 0:  # axis-parallel: along whichever axis is longest
            k = max(range(3), key=lambda j: abs(d[j]))
            d = [d[j] if j == k else 0.0 for j in range(3)]
        tmax = float('inf') if i % 5 else 3.0
        f.write(struct.pack('<8f', *o, 0.0, *d, tmax))
