#!/usr/bin/env python3
"""Write the paper's surfaces (geometry/) and the STL test files
(tests/data/geometry/) as STL, coordinates in metres unless said otherwise.

    python3 tools/make_geometry.py            # from the repository root

Every closed surface is written with outward normals (counter-clockwise
seen from outside), the convention of include/ibdem/geometry/solid_shape.hpp.
Plain Python 3, no numpy; the output is deterministic.
"""
import math
import os
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def normal(t):
    (ax, ay, az), (bx, by, bz), (cx, cy, cz) = t
    ux, uy, uz = bx - ax, by - ay, bz - az
    vx, vy, vz = cx - ax, cy - ay, cz - az
    n = (uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx)
    length = math.sqrt(sum(c * c for c in n))
    return tuple(c / length for c in n) if length > 0 else (0.0, 0.0, 0.0)


def write_binary(path, triangles, header):
    """80-byte header, uint32 count, 50-byte records (little-endian float32)."""
    head = header.encode("ascii")[:80].ljust(80, b" ")
    with open(path, "wb") as f:
        f.write(head)
        f.write(struct.pack("<I", len(triangles)))
        for t in triangles:
            f.write(struct.pack("<12fH", *normal(t), *t[0], *t[1], *t[2], 0))


def write_ascii(path, triangles, name):
    with open(path, "w") as f:
        f.write("solid %s\n" % name)
        for t in triangles:
            f.write("  facet normal %.9g %.9g %.9g\n    outer loop\n" % normal(t))
            for v in t:
                f.write("      vertex %.17g %.17g %.17g\n" % v)
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid %s\n" % name)


def cylinder(radius, length, segments, axis):
    """Closed cylinder centred on the origin: the side as quads split in two,
    each cap a fan around its centre. axis 'z' or 'x' (a cyclic permutation
    of the coordinates, so the orientation is kept)."""
    h = 0.5 * length

    def place(u, v, w):
        return (u, v, w) if axis == "z" else (w, u, v)

    ring = [(radius * math.cos(2 * math.pi * i / segments), radius * math.sin(2 * math.pi * i / segments))
            for i in range(segments)]
    tris = []
    for i in range(segments):
        (u0, v0), (u1, v1) = ring[i], ring[(i + 1) % segments]
        b0, b1, t0, t1 = place(u0, v0, -h), place(u1, v1, -h), place(u0, v0, h), place(u1, v1, h)
        tris += [(b0, b1, t1), (b0, t1, t0)]
        tris.append((place(0.0, 0.0, h), t0, t1))   # top cap, normal +axis
        tris.append((place(0.0, 0.0, -h), b1, b0))  # bottom cap, normal -axis
    return tris


def box(lo, hi):
    """Axis-aligned box, two triangles a face, outward."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    c = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    quads = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (1, 2, 6, 5), (0, 4, 7, 3)]
    tris = []
    for a, b, cc, d in quads:
        tris += [(c[a], c[b], c[cc]), (c[a], c[cc], c[d])]
    return tris


def icosphere(radius, levels):
    """Icosahedron refined LEVELS times, vertices on the sphere."""
    p = (1 + math.sqrt(5)) / 2
    v = [(-1, p, 0), (1, p, 0), (-1, -p, 0), (1, -p, 0), (0, -1, p), (0, 1, p),
         (0, -1, -p), (0, 1, -p), (p, 0, -1), (p, 0, 1), (-p, 0, -1), (-p, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
         (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5),
         (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]

    def unit(a):
        s = math.sqrt(sum(c * c for c in a))
        return tuple(c / s for c in a)

    v = [unit(a) for a in v]
    for _ in range(levels):
        mid = {}

        def middle(i, j):
            key = (min(i, j), max(i, j))
            if key not in mid:
                mid[key] = len(v)
                v.append(unit(tuple(0.5 * (a + b) for a, b in zip(v[i], v[j]))))
            return mid[key]

        g = []
        for a, b, c in f:
            ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
            g += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = g
    return [tuple(tuple(radius * c for c in v[i]) for i in t) for t in f]


def flipped(t):
    return (t[0], t[2], t[1])


def repairable_cube(side):
    """A closed cube with what the pipeline repairs: the front face split at
    the midpoint m of its bottom edge a-b, closed by the zero-area triangle
    (a, b, m); a triangle with a repeated vertex; one triangle twice."""
    s = side
    a, b, m = (0.0, 0.0, 0.0), (s, 0.0, 0.0), (0.5 * s, 0.0, 0.0)
    c, d = (s, 0.0, s), (0.0, 0.0, s)
    tris = [t for t in box((0, 0, 0), (s, s, s)) if not all(v[1] == 0.0 for v in t)]  # without the y = 0 face
    tris += [(a, m, d), (m, c, d), (m, b, c)]  # the y = 0 face through m, normal -y
    tris.append((a, b, m))                     # zero area, closes the edge a-b against the bottom face
    tris.append((a, a, b))                     # repeated vertex
    tris.append(tris[0])                       # duplicate
    return tris


def holed_sphere(radius, levels):
    """An icosphere without two adjacent triangles: a small hole of four edges."""
    tris = icosphere(radius, levels)
    first = tris[0]
    other = next(i for i, t in enumerate(tris[1:], 1) if len(set(t) & set(first)) == 2)
    return [t for i, t in enumerate(tris) if i not in (0, other)]


def sphere_with_boss(radius, levels, boss_radius, boss_levels):
    """A sphere and a small sphere centred on its surface (at +z), in one
    file: two shells crossing along a small circle, as a CAD export of a
    part with an unmerged boss."""
    big = icosphere(radius, levels)
    boss = [tuple((v[0], v[1], v[2] + radius) for v in t) for t in icosphere(boss_radius, boss_levels)]
    return big + boss


def main():
    geo = os.path.join(ROOT, "geometry")
    data = os.path.join(ROOT, "tests", "data", "geometry")
    os.makedirs(geo, exist_ok=True)
    os.makedirs(data, exist_ok=True)
    mm = 1e-3

    # The paper's surfaces, in metres.
    write_binary(os.path.join(geo, "tube_d5mm.stl"), cylinder(2.5 * mm, 10 * mm, 256, "z"),
                 "ibdem tube: cylinder r 2.5 mm, axis z, length 10 mm, 256 segments, m")
    write_binary(os.path.join(geo, "vibrated_box_8.25x13.2mm.stl"), box((0, 0, -2 * mm), (8.25 * mm, 13.2 * mm, 2 * mm)),
                 "ibdem vibrated box: x 0..8.25 mm, y 0..13.2 mm, z -2..2 mm, m")
    write_binary(os.path.join(geo, "pipe_d6mm.stl"), cylinder(3 * mm, 12 * mm, 256, "x"),
                 "ibdem pipe: cylinder r 3 mm, axis x, length 12 mm, 256 segments, m")

    # Test files, coordinates in mm (read with --units mm / scale 1e-3).
    cube = box((0, 0, 0), (10, 10, 10))
    write_ascii(os.path.join(data, "cube_ascii.stl"), cube, "cube")
    write_binary(os.path.join(data, "cube_binary.stl"), cube, "ibdem test: cube 0..10 mm")
    write_binary(os.path.join(data, "cube_binary_solid_header.stl"), cube, "solid cube, but binary")
    write_binary(os.path.join(data, "cube_inward.stl"), [flipped(t) for t in cube], "ibdem test: cube, normals inward")
    write_binary(os.path.join(data, "cube_one_face_flipped.stl"), [flipped(t) if i < 2 else t for i, t in enumerate(cube)],
                 "ibdem test: cube, z = 0 face flipped")
    write_binary(os.path.join(data, "cube_repairable.stl"), repairable_cube(10), "ibdem test: cube with defects")
    write_binary(os.path.join(data, "cube_open.stl"), cube[2:], "ibdem test: cube without its z = 0 face")
    write_binary(os.path.join(data, "two_boxes_overlapping.stl"), box((0, 0, 0), (10, 10, 10)) + box((5, 5, 5), (15, 15, 15)),
                 "ibdem test: two overlapping cubes")
    write_ascii(os.path.join(data, "sphere_ascii.stl"), icosphere(1.0, 2), "icosphere_r1mm_320")
    write_binary(os.path.join(data, "sphere_with_boss.stl"), sphere_with_boss(10.0, 4, 0.8, 2),
                 "ibdem test: sphere r 10 mm with an unmerged boss r 0.8 mm at +z")
    write_binary(os.path.join(data, "sphere_holed.stl"), holed_sphere(10.0, 3),
                 "ibdem test: sphere r 10 mm, 1280 triangles less two: a hole")
    whole = os.path.join(data, "cube_binary.stl")
    with open(whole, "rb") as f:
        b = f.read()
    with open(os.path.join(data, "truncated.stl"), "wb") as f:
        f.write(b[:84 + 50 * 5 + 17])  # header says 12 triangles, 5 and a bit are there
    return 0


if __name__ == "__main__":
    sys.exit(main())
