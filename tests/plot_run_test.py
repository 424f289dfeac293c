#!/usr/bin/python3
"""The membrane slices of scripts/plot_run.py: the plane cut of a regular octahedron (exact
cross-sections) and the reader of mpcflow's .vtp layout (runs in a second; tests/CMakeLists.txt)."""
import math
import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import plot_run  # noqa: E402

X = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], float)
TRI = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])


def perimeter(segs):
    return float(np.sum(np.linalg.norm(segs[:, 1] - segs[:, 0], axis=1)))


def test_plane_cut():
    # the plane z = c cuts the octahedron in the square |x| + |y| = 1 - c: perimeter 4 sqrt(2) (1 - c),
    # one segment per triangle of the upper half; every end point on the plane and on the square
    for c in (0.0, 0.3, -0.6):
        segs = plot_run.plane_cut(X, TRI, np.array([0.0, 0.0, 1.0]), c)
        assert len(segs) == 4, (c, len(segs))
        assert abs(perimeter(segs) - 4 * math.sqrt(2) * (1 - abs(c))) < 1e-12, c
        ends = segs.reshape(-1, 3)
        assert np.allclose(ends[:, 2], c) and np.allclose(np.abs(ends[:, 0]) + np.abs(ends[:, 1]), 1 - abs(c))
    # a plane that misses the body cuts nothing
    assert len(plot_run.plane_cut(X, TRI, np.array([1.0, 0.0, 0.0]), 1.5)) == 0


def test_read_vtp():
    pts = "\n".join(" ".join(f"{v:.17g}" for v in p) for p in X)
    conn = "\n".join(" ".join(str(i) for i in t) for t in TRI)
    text = (f'<?xml version="1.0"?>\n<VTKFile type="PolyData"><PolyData><Piece NumberOfPoints="6" NumberOfPolys="8">\n'
            f'<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">\n{pts}\n</DataArray></Points>\n'
            f'<Polys>\n<DataArray type="Int32" Name="connectivity" format="ascii">\n{conn}\n</DataArray>\n'
            f'<DataArray type="Int32" Name="offsets" format="ascii">\n3 6 9 12 15 18 21 24\n</DataArray>\n</Polys>\n'
            f'<PointData><DataArray type="Int32" Name="membrane_id" format="ascii">\n0 0 0 1 1 1\n</DataArray>\n'
            f'</PointData></Piece></PolyData></VTKFile>\n')
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "membrane_000000010.vtp")
        open(path, "w").write(text)
        x, tri, ids = plot_run.read_vtp(path)
    assert np.array_equal(x, X) and np.array_equal(tri, TRI) and list(ids) == [0, 0, 0, 1, 1, 1]


if __name__ == "__main__":
    test_plane_cut()
    test_read_vtp()
    print("plot_run: plane cuts and .vtp reader ok")
