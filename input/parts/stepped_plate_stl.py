#!/usr/bin/env python3
"""Write stepped_plate.stl: the part of input/parts/stepped_plate.prm.

A foundry's stepped test plate, in mm: three steps 40 mm long (x) and
40 mm wide (z), 8, 16 and 24 mm thick (y), lying on y = 0. The solid is the
union of the cells of a grid (x: 0, 40, 80, 120; y: 0, 8, 16, 24; z: 0, 40);
every grid face between a filled and an empty cell becomes two triangles,
counter-clockwise seen from outside, so the surface is closed, oriented and
free of T-junctions. Python 3 standard library:
    python3 stepped_plate_stl.py > stepped_plate.stl
"""
xs, ys, zs = [0, 40, 80, 120], [0, 8, 16, 24], [0, 40]
height = [1, 2, 3]  # filled cells in y per x column


def filled(i, j, k):
    return 0 <= i < 3 and 0 <= k < 1 and 0 <= j < height[i] if i >= 0 else False


def quad(p, u, v):
    """Two triangles of the rectangle p, p+u, p+u+v, p+v (normal u x v)."""
    a = p
    b = [p[n] + u[n] for n in range(3)]
    c = [p[n] + u[n] + v[n] for n in range(3)]
    d = [p[n] + v[n] for n in range(3)]
    return [(a, b, c), (a, c, d)]


tris = []
for i in range(-1, 3):
    for j in range(-1, 3):
        for k in range(-1, 1):
            for axis in range(3):
                # the face between cell (i, j, k) and its + neighbour along axis
                n = [i, j, k]
                n[axis] += 1
                a, b = filled(i, j, k), filled(*n)
                if a == b:
                    continue
                lo = [xs[max(n[0], 0)] if axis == 0 else xs[max(i, 0)],
                      ys[max(n[1], 0)] if axis == 1 else ys[max(j, 0)],
                      zs[max(n[2], 0)] if axis == 2 else zs[max(k, 0)]]
                grid = [xs, ys, zs]
                e = [(axis + 1) % 3, (axis + 2) % 3]
                idx = [i, j, k]
                u = [0, 0, 0]
                v = [0, 0, 0]
                u[e[0]] = grid[e[0]][idx[e[0]] + 1] - grid[e[0]][idx[e[0]]]
                v[e[1]] = grid[e[1]][idx[e[1]] + 1] - grid[e[1]][idx[e[1]]]
                lo[e[0]] = grid[e[0]][idx[e[0]]]
                lo[e[1]] = grid[e[1]][idx[e[1]]]
                # u x v points along +axis; outward is +axis when the cell
                # below is filled
                tris += quad(lo, u, v) if a else quad(lo, v, u)

print("solid stepped_plate")
for t in tris:
    print("  facet normal 0 0 0\n    outer loop")
    for p in t:
        print("      vertex %g %g %g" % tuple(p))
    print("    endloop\n  endfacet")
print("endsolid stepped_plate")
