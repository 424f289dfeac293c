"""The membrane_<step>.vtp snapshots of mpcflow (ASCII XML PolyData, src/io/membrane_vtp.cpp), read
back for the analysis scripts (plot_run.py, membrane_fluidity.py, validate_bending_rigidity.py)."""
import re

import numpy as np


def read_vtp(path):
    """Vertices (n x 3), triangles (m x 3; none in a file of points only) and membrane ids (0 where
    the file has none)."""
    text = open(path).read()

    def array(name):
        m = re.search(r'<DataArray[^>]*Name="%s"[^>]*>(.*?)</DataArray>' % name, text, re.S)
        return np.array(m.group(1).split(), float) if m else None

    pts = re.search(r"<Points><DataArray[^>]*>(.*?)</DataArray>", text, re.S).group(1)
    x = np.array(pts.split(), float).reshape(-1, 3)
    con, ids = array("connectivity"), array("membrane_id")
    tri = con.astype(int).reshape(-1, 3) if con is not None else np.zeros((0, 3), int)
    return x, tri, (ids.astype(int) if ids is not None else np.zeros(len(x), int))


def read_points(path):
    """The vertices alone."""
    return read_vtp(path)[0]
