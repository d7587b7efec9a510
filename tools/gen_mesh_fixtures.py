#!/usr/bin/env python3
"""Writes the mesh fixtures of tests/urdf/pkg/my_erector/meshes/: one unit cube (edges 1 m,
centred at the origin: every coordinate is +-0.5, exact in the f32 an STL stores) as
ASCII STL, binary STL and OBJ (quads), 12 triangles counter-clockwise seen from outside,
and a stub COLLADA file (the loader refuses .dae by its extension, as a real one).

Run `python3 tools/gen_mesh_fixtures.py` from the repository root.
"""
import os
import struct

OUT = "tests/urdf/pkg/my_erector/meshes"

# the 8 corners, index = 4 x + 2 y + z with each bit 0 -> -0.5, 1 -> +0.5
CORNERS = [((i >> 2 & 1) - 0.5, (i >> 1 & 1) - 0.5, (i & 1) - 0.5) for i in range(8)]
# each face as a quad counter-clockwise seen from outside, with its outward normal
QUADS = [
    ((0, 1, 3, 2), (-1, 0, 0)),
    ((4, 6, 7, 5), (1, 0, 0)),
    ((0, 4, 5, 1), (0, -1, 0)),
    ((2, 3, 7, 6), (0, 1, 0)),
    ((0, 2, 6, 4), (0, 0, -1)),
    ((1, 5, 7, 3), (0, 0, 1)),
]


def triangles():
    for (a, b, c, d), n in QUADS:
        yield (a, b, c), n
        yield (a, c, d), n


def check_winding():
    """Each triangle's (b - a) x (c - a) points along its stated outward normal."""
    for (a, b, c), n in triangles():
        pa, pb, pc = CORNERS[a], CORNERS[b], CORNERS[c]
        u = [pb[k] - pa[k] for k in range(3)]
        v = [pc[k] - pa[k] for k in range(3)]
        cross = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
        assert sum(cross[k] * n[k] for k in range(3)) > 0, (a, b, c)


def ascii_stl(path):
    with open(path, "w") as f:
        f.write("solid unit_cube\n")
        for tri, n in triangles():
            f.write("  facet normal %g %g %g\n    outer loop\n" % n)
            for i in tri:
                f.write("      vertex %g %g %g\n" % CORNERS[i])
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid unit_cube\n")


def binary_stl(path):
    tris = list(triangles())
    with open(path, "wb") as f:
        f.write(b"unit cube, binary STL, by tools/gen_mesh_fixtures.py".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for tri, n in tris:
            f.write(struct.pack("<3f", *n))
            for i in tri:
                f.write(struct.pack("<3f", *CORNERS[i]))
            f.write(struct.pack("<H", 0))


def obj(path):
    with open(path, "w") as f:
        f.write("# unit cube, quads counter-clockwise seen from outside\no unit_cube\n")
        for c in CORNERS:
            f.write("v %g %g %g\n" % c)
        for (a, b, c, d), _ in QUADS:
            f.write("f %d %d %d %d\n" % (a + 1, b + 1, c + 1, d + 1))


def main():
    check_winding()
    os.makedirs(OUT + "/collision", exist_ok=True)
    os.makedirs(OUT + "/visual", exist_ok=True)
    ascii_stl(OUT + "/collision/cube.stl")
    binary_stl(OUT + "/collision/cube_binary.stl")
    obj(OUT + "/collision/cube.obj")
    obj(OUT + "/visual/cube.obj")
    with open(OUT + "/visual/cube.dae", "w") as f:
        f.write('<?xml version="1.0"?>\n<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1"/>\n')


if __name__ == "__main__":
    main()
