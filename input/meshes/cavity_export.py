#!/usr/bin/env python3
"""Check a gmsh mould mesh and export its cavity for the SPH solver.

    python3 cavity_export.py MESH.msh [--outline FILE.txt | --stl FILE.stl]

Reads an ASCII gmsh 2.2 mesh (what `gmsh -format msh22` writes) and checks
what sphcast and deal.II need of it:

* every cell of the mesh's dimension is a quadrilateral (2D) or hexahedron
  (3D), and every cell is in a named physical group;
* every boundary face of the cell mesh (a face of exactly one cell) lies in a
  named physical boundary group, and no such group holds an interior face;
* the physical groups "cavity" and "inlet" or "gate" (the opening, which is
  no face of any cell) together close the cavity: in 2D every vertex of their segments
  has two segments and they form one loop; in 3D every edge of their faces
  has two faces and the faces form one connected, orientable surface.

With --outline (2D) it writes the cavity outline as a closed, counter-
clockwise polyline, one `x y` line per vertex in metres, last point = first.
With --stl (3D) it writes the closed cavity surface as an ASCII STL with the
quadrilaterals split into two triangles each and the normals pointing out of
the cavity (into the mould). Python 3 standard library only.
"""

import argparse
import collections
import math
import sys

NODES_OF_TYPE = {1: 2, 2: 3, 3: 4, 4: 4, 5: 8, 6: 6, 7: 5, 15: 1}
DIM_OF_TYPE = {1: 1, 2: 2, 3: 2, 4: 3, 5: 3, 6: 3, 7: 3, 15: 0}
NAME_OF_TYPE = {1: "line", 2: "triangle", 3: "quadrilateral", 4: "tetrahedron",
                5: "hexahedron", 6: "prism", 7: "pyramid", 15: "point"}
# faces of a gmsh hexahedron (nodes 0-3 bottom, 4-7 top)
HEX_FACES = ((0, 3, 2, 1), (0, 1, 5, 4), (0, 4, 7, 3),
             (1, 2, 6, 5), (2, 3, 7, 6), (4, 5, 6, 7))
QUAD_EDGES = ((0, 1), (1, 2), (2, 3), (3, 0))
# boundary groups that close the cavity where the melt comes in
OPENINGS = ("inlet", "gate")


class Mesh:
    def __init__(self, path):
        self.names = {}      # (dim, tag) -> name
        self.nodes = {}      # id -> (x, y, z)
        self.elements = []   # (type, physical tag, node ids)
        with open(path) as f:
            lines = iter(f.read().splitlines())
        for line in lines:
            if line.startswith("$MeshFormat"):
                version = next(lines).split()
                if not version[0].startswith("2") or version[1] != "0":
                    sys.exit(f"{path}: need ASCII gmsh format 2.2, found {version}")
            elif line.startswith("$PhysicalNames"):
                for _ in range(int(next(lines))):
                    d, tag, name = next(lines).split(maxsplit=2)
                    self.names[(int(d), int(tag))] = name.strip('"')
            elif line.startswith("$Nodes"):
                for _ in range(int(next(lines))):
                    i, x, y, z = next(lines).split()
                    self.nodes[int(i)] = (float(x), float(y), float(z))
            elif line.startswith("$Elements"):
                for _ in range(int(next(lines))):
                    v = [int(t) for t in next(lines).split()]
                    etype, ntags = v[1], v[2]
                    tags = v[3:3 + ntags]
                    self.elements.append((etype, tags[0] if tags else 0,
                                          tuple(v[3 + ntags:])))
        self.dim = max(DIM_OF_TYPE[e[0]] for e in self.elements)

    def group(self, dim, name):
        tags = {t for (d, t), n in self.names.items() if d == dim and n == name}
        return [e for e in self.elements
                if DIM_OF_TYPE[e[0]] == dim and e[1] in tags]


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0])


def check(mesh):
    """Print the checks; return (ok, oriented cavity facets)."""
    ok = True
    dim = mesh.dim
    print(f"dimension {dim}, {len(mesh.nodes)} nodes")
    counts = collections.Counter(
        (mesh.names.get((DIM_OF_TYPE[t], tag), f"<unnamed {tag}>"), NAME_OF_TYPE[t])
        for t, tag, _ in mesh.elements)
    for (name, tname), n in sorted(counts.items()):
        print(f"  {name:16s} {n:7d} {tname}")
    cells = [e for e in mesh.elements if DIM_OF_TYPE[e[0]] == dim]
    want = 3 if dim == 2 else 5
    bad = [e for e in cells if e[0] != want]
    if bad:
        print(f"FAIL: {len(bad)} cells are not {NAME_OF_TYPE[want]}s")
        ok = False
    if any((dim, e[1]) not in mesh.names for e in cells):
        print("FAIL: cells outside a named physical group")
        ok = False

    # faces of the cells: count how many cells share each
    face_count = collections.Counter()
    for _, _, n in cells:
        faces = QUAD_EDGES if dim == 2 else HEX_FACES
        for f in faces:
            face_count[frozenset(n[k] for k in f)] += 1
    boundary = {f for f, c in face_count.items() if c == 1}
    named = {}
    for t, tag, n in mesh.elements:
        if DIM_OF_TYPE[t] == dim - 1:
            named.setdefault(frozenset(n), mesh.names.get((dim - 1, tag), f"<unnamed {tag}>"))
    missing = boundary - set(named)
    if missing:
        print(f"FAIL: {len(missing)} boundary faces are in no physical group")
        ok = False
    interior = [f for f in named if face_count.get(f, 0) > 1]
    if interior:
        print(f"FAIL: {len(interior)} named faces are interior faces")
        ok = False
    dangling = collections.Counter(named[f] for f in named if f not in face_count)
    for name, n in dangling.items():
        print(f"  note: {n} faces of '{name}' belong to no cell (an opening)")

    wall = mesh.group(dim - 1, "cavity")
    for name in OPENINGS:
        wall += mesh.group(dim - 1, name)
    if not wall:
        print("FAIL: no 'cavity' group")
        return False, []
    facets = [list(n) for _, _, n in wall]
    if dim == 2:
        degree = collections.Counter(v for f in facets for v in f)
        if any(c != 2 for c in degree.values()):
            print("FAIL: cavity outline is not closed (vertex without two segments)")
            return False, []
        # walk the loop
        nbr = collections.defaultdict(list)
        for a, b in facets:
            nbr[a].append(b)
            nbr[b].append(a)
        start = facets[0][0]
        loop, prev, cur = [start], None, start
        while True:
            nxt = nbr[cur][0] if nbr[cur][0] != prev else nbr[cur][1]
            if nxt == start:
                break
            loop.append(nxt)
            prev, cur = cur, nxt
        if len(loop) != len(degree):
            print(f"FAIL: cavity outline has several loops ({len(loop)} of {len(degree)} vertices in the first)")
            return False, []
        pts = [mesh.nodes[v] for v in loop]
        area = 0.5 * sum(pts[k][0] * pts[(k + 1) % len(pts)][1] -
                         pts[(k + 1) % len(pts)][0] * pts[k][1]
                         for k in range(len(pts)))
        if area < 0:
            loop.reverse()
            area = -area
        length = sum(math.dist(mesh.nodes[loop[k]], mesh.nodes[loop[(k + 1) % len(loop)]])
                     for k in range(len(loop)))
        print(f"cavity outline: closed, one loop, {len(loop)} vertices, "
              f"area {area * 1e6:.1f} mm^2, perimeter {length * 1e3:.1f} mm")
        return ok, loop

    # 3D: closed, connected, consistently oriented surface
    edge_faces = collections.defaultdict(list)
    for k, f in enumerate(facets):
        for a in range(len(f)):
            edge_faces[frozenset((f[a], f[(a + 1) % len(f)]))].append(k)
    if any(len(v) != 2 for v in edge_faces.values()):
        n_bad = sum(len(v) != 2 for v in edge_faces.values())
        print(f"FAIL: cavity surface is not closed ({n_bad} edges without two faces)")
        return False, []

    def directed(f):
        return {(f[a], f[(a + 1) % len(f)]) for a in range(len(f))}

    flipped = [None] * len(facets)
    flipped[0] = False
    stack, seen = [0], 1
    while stack:
        k = stack.pop()
        fk = facets[k][::-1] if flipped[k] else facets[k]
        dk = directed(fk)
        for a in range(len(fk)):
            e = frozenset((fk[a], fk[(a + 1) % len(fk)]))
            for m in edge_faces[e]:
                if m == k:
                    continue
                same = bool(directed(facets[m]) & dk)
                want_flip = same  # neighbours must run the shared edge the other way
                if flipped[m] is None:
                    flipped[m] = want_flip
                    seen += 1
                    stack.append(m)
                elif flipped[m] != want_flip:
                    print("FAIL: cavity surface is not orientable")
                    return False, []
    if seen != len(facets):
        print(f"FAIL: cavity surface has several components ({seen} of {len(facets)} faces in the first)")
        return False, []
    oriented = [f[::-1] if fl else f for f, fl in zip(facets, flipped)]
    volume, area = 0.0, 0.0
    for f in oriented:
        p = [mesh.nodes[v] for v in f]
        for a in range(1, len(p) - 1):
            c = cross(sub(p[a], p[0]), sub(p[a + 1], p[0]))
            volume += sum(p[0][i] * c[i] for i in range(3)) / 6.0
            area += 0.5 * math.sqrt(sum(x * x for x in c))
    if volume < 0:
        oriented = [f[::-1] for f in oriented]
        volume = -volume
    print(f"cavity surface: closed, connected, oriented, {len(oriented)} faces, "
          f"area {area * 1e6:.1f} mm^2, volume {volume * 1e9:.1f} mm^3")
    return ok, oriented


def snap(x):
    """@p x with round-off below a picometre removed."""
    return 0.0 if abs(x) < 1e-12 else x


def corners(points, tol=1e-9):
    """The polygon @p points without vertices on a straight edge."""
    keep = []
    n = len(points)
    for k in range(n):
        a, b, c = points[k - 1], points[k], points[(k + 1) % n]
        area2 = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
        if abs(area2) > tol * math.dist(a, c) ** 2:
            keep.append(b)
    return keep


def write_outline(mesh, loop, path, source):
    pts = corners([mesh.nodes[v][:2] for v in loop])
    # start at the lowest, then leftmost corner
    k0 = min(range(len(pts)), key=lambda k: (pts[k][1], pts[k][0]))
    pts = pts[k0:] + pts[:k0]
    opening = " + ".join(n for n in OPENINGS if mesh.group(1, n))
    with open(path, "w") as f:
        f.write(f"# cavity outline of {source} (physical groups cavity + {opening}),\n")
        f.write("# written by cavity_export.py: closed polyline, counter-clockwise,\n")
        f.write(f"# {len(pts)} corners, x y in metres, last point = first\n")
        for x, y in pts + [pts[0]]:
            f.write(f"{snap(x):.9g} {snap(y):.9g}\n")


def write_stl(mesh, faces, path, source):
    name = "cavity"
    opening = " + ".join(n for n in OPENINGS if mesh.group(2, n))
    with open(path, "w") as f:
        f.write(f"solid {name} from {source}: cavity + {opening}, normals out of the cavity, metres\n")
        for q in faces:
            p = [mesh.nodes[v] for v in q]
            for a in range(1, len(p) - 1):
                tri = (p[0], p[a], p[a + 1])
                n = cross(sub(tri[1], tri[0]), sub(tri[2], tri[0]))
                ln = math.sqrt(sum(x * x for x in n)) or 1.0
                f.write("  facet normal {:.6g} {:.6g} {:.6g}\n    outer loop\n".format(
                    *(snap(x / ln) + 0.0 for x in n)))
                for x in tri:
                    f.write("      vertex {:.9g} {:.9g} {:.9g}\n".format(*map(snap, x)))
                f.write("    endloop\n  endfacet\n")
        f.write(f"endsolid {name}\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mesh")
    ap.add_argument("--outline", help="write the 2D cavity outline here")
    ap.add_argument("--stl", help="write the 3D cavity surface here")
    a = ap.parse_args()
    mesh = Mesh(a.mesh)
    ok, cavity = check(mesh)
    if not ok:
        sys.exit(1)
    source = a.mesh.rsplit("/", 1)[-1]
    if a.outline:
        if mesh.dim != 2:
            sys.exit("--outline needs a 2D mesh")
        write_outline(mesh, cavity, a.outline, source)
    if a.stl:
        if mesh.dim != 3:
            sys.exit("--stl needs a 3D mesh")
        write_stl(mesh, cavity, a.stl, source)


if __name__ == "__main__":
    main()
