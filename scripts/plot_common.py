"""Helpers shared by the plotting scripts (plot_run.py, plot_saturated.py, plot_drainage.py)."""
import os
import re
import sys


def fail(message):
    """Prints 'SCRIPT: error: message' to stderr and exits with status 2 (bad input)."""
    print(f"{os.path.basename(sys.argv[0])}: error: {message}", file=sys.stderr)
    sys.exit(2)


def read_xy(path):
    """The first two columns of a granflow profile CSV ('#' comments, an 'x,...' header)."""
    xs, ys = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or line.startswith("x"):
                continue
            x, y = line.strip().split(",")[:2]
            xs.append(float(x))
            ys.append(float(y))
    return xs, ys


def vtk_frames(run):
    """[(time, path of the .pvtr)] of a run's fields.pvd, in time order."""
    pvd = os.path.join(run, "fields.pvd")
    if not os.path.exists(pvd):
        return []
    with open(pvd) as f:
        text = f.read()
    frames = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text)
    return sorted((float(t), os.path.join(run, name)) for t, name in frames)


def read_pvtr(path):
    """Cell arrays of one granflow frame (a .pvtr and its raw-appended .vtr pieces, any number of
    ranks): ({name: numpy array of shape (n_z, n_x[, components])}, x faces, z faces), 2-D runs."""
    import numpy as np  # here, so that the scripts reading only CSV do not need numpy

    with open(path) as f:
        header = f.read()
    whole = [int(v) for v in re.search(r'WholeExtent="([^"]+)"', header).group(1).split()]
    if whole[5] != whole[4]:
        fail(f"{path}: a 3-D frame; only 2-D runs are plotted")
    nx, nz = whole[1] - whole[0], whole[3] - whole[2]
    arrays, x_faces, z_faces = {}, np.zeros(nx + 1), np.zeros(nz + 1)
    for extent, source in re.findall(r'<Piece Extent="([^"]+)" Source="([^"]+)"', header):
        e = [int(v) for v in extent.split()]
        with open(os.path.join(os.path.dirname(path), source), "rb") as f:
            raw = f.read()
        head, _, data = raw.partition(b'<AppendedData encoding="raw">')
        data = data[data.index(b"_") + 1:]
        blocks = {}
        for name, components, offset in re.findall(
                r'Name="(\w+)" NumberOfComponents="(\d)" format="appended" offset="(\d+)"',
                head.decode()):
            offset = int(offset)
            size = int(np.frombuffer(data[offset:offset + 8], dtype="<u8")[0])
            blocks[name] = (int(components),
                            np.frombuffer(data[offset + 8:offset + 8 + size], dtype="<f8"))
        px, pz = e[1] - e[0], e[3] - e[2]
        x_faces[e[0]:e[1] + 1] = blocks.pop("x")[1]
        z_faces[e[2]:e[3] + 1] = blocks.pop("y")[1]
        blocks.pop("z", None)
        for name, (components, values) in blocks.items():
            shape = (nz, nx, components) if components > 1 else (nz, nx)
            target = arrays.setdefault(name, np.zeros(shape))
            target[e[2]:e[3], e[0]:e[1]] = values.reshape((pz, px, components)[:len(shape)])
    return arrays, x_faces, z_faces
