"""Reading a granflow run folder into Python: manifest, monitors, profiles and field frames.

    run = granflow.read_run("runs/water_dam_break")
    run.status                      # "completed", "failed", "diverged", "interrupted", "running"
    run.monitors["front"]           # pandas DataFrame of monitors.csv
    run.profile(0.1)                # pandas DataFrame of profiles/profile_t0.100000.csv
    gamma = run.field("gamma")      # NumPy array, last frame, index [i, j] = (x, z) in 2-D
    x, z = run.grid.centres         # cell-centre coordinates, m

Fields come from the VTK frames (fields.pvd, fields/*.pvtr and one .vtr piece per rank), which
hold cell-centred values only (the writer interpolates the face velocities to cell centres).
The HDF5 checkpoints are not read: that needs h5py, which this package does not depend on.
"""

import io
import os
import re
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass

import numpy as np
import yaml

__all__ = ["Grid", "Run", "read_run"]

# Profile files are written as <kind>_t<time with %.6f>.csv (io/profile_writer.cpp).
_PROFILE_NAME = re.compile(r"^(?P<kind>.+)_t(?P<time>[0-9]+\.[0-9]+)\.csv$")


def _time_tolerance(t):
    """Two output times closer than this are the same time: profile names carry 6 decimals and
    the .pvd index 10 significant digits."""
    return 1e-6 + 1e-9 * abs(t)


def _format_times(times):
    return "[" + ", ".join(f"{t:g}" for t in times) + "]"


@dataclass(frozen=True)
class Grid:
    """The run's uniform Cartesian grid as its VTK frames give it.

    Array layout: every field is indexed by cell [i, j] in 2-D and [i, j, k] in 3-D, index a
    along grid axis a (the VTK files store x fastest; `Run.field` reorders them so). In 2-D
    the axes are (x, z), axis 1 vertical; in 3-D (x, y, z), axis 2 vertical.

    Attributes:
        axes: the axis names, ("x", "z") or ("x", "y", "z").
        shape: cells per axis.
        nodes: per axis, the cell-face (node) coordinates, shape[a] + 1 values, m.
    """

    axes: tuple
    shape: tuple
    nodes: tuple

    @property
    def dimension(self):
        return len(self.shape)

    @property
    def centres(self):
        """Per axis, the cell-centre coordinates (shape[a] values, m)."""
        return tuple(0.5 * (n[1:] + n[:-1]) for n in self.nodes)

    @property
    def spacing(self):
        """Per axis, the cell widths (shape[a] values, m)."""
        return tuple(np.diff(n) for n in self.nodes)

    @property
    def cell_volume(self):
        """Cell volumes, an array of `shape` (m^3; m^2, per unit width, in 2-D)."""
        volume = np.ones(self.shape)
        for a, widths in enumerate(self.spacing):
            view = [1] * self.dimension
            view[a] = -1
            volume = volume * widths.reshape(view)
        return volume


def _require_file(path, what):
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: no such file ({what})")
    return path


def _read_csv_exact(path):
    """A CSV written with 17 significant digits, read so that every double round-trips exactly
    (pandas' default parser may be off by one unit in the last place)."""
    import pandas as pd  # imported when used: it takes 0.15 s to load
    return pd.read_csv(path, comment="#", float_precision="round_trip")


# --- VTK -----------------------------------------------------------------------------------------

def _extent_cells(extent_text, path):
    """(lo, counts) of cells per VTK axis from an extent "x0 x1 y0 y1 z0 z1" in points."""
    values = [int(v) for v in extent_text.split()]
    if len(values) != 6:
        raise ValueError(f"{path}: extent {extent_text!r} does not have 6 values")
    lo = [values[2 * a] for a in range(3)]
    counts = [values[2 * a + 1] - values[2 * a] for a in range(3)]
    return lo, counts


def _read_piece(path):
    """One .vtr piece as the writer (io/vtk_writer.cpp) stores it: a RectilinearGrid with Float64
    CellData and Coordinates in raw appended data, each block led by its UInt64 byte count.

    Returns (lo, counts, {name: (components, flat values)}, [x, y, z node coordinates])."""
    with open(path, "rb") as f:
        content = f.read()
    marker = content.find(b"<AppendedData")
    if marker < 0:
        raise ValueError(f"{path}: no <AppendedData> (granflow writes raw appended data only)")
    start = content.find(b"_", content.find(b">", marker))  # the data follow "_"
    header = content[:marker].decode("ascii", errors="replace")
    blob = memoryview(content)[start + 1:]
    if 'byte_order="LittleEndian"' not in header or 'header_type="UInt64"' not in header:
        raise ValueError(f"{path}: expected LittleEndian data with UInt64 block headers")
    piece = re.search(r'<Piece\s+Extent="([^"]+)"', header)
    if not piece:
        raise ValueError(f"{path}: no <Piece Extent=...>")
    lo, counts = _extent_cells(piece.group(1), path)

    def block(offset):
        size = int(np.frombuffer(blob, dtype="<u8", count=1, offset=offset)[0])
        return np.frombuffer(blob, dtype="<f8", count=size // 8, offset=offset + 8)

    arrays, coordinates = {}, {}
    cell_part, _, coordinate_part = header.partition("<Coordinates>")
    for part, into in ((cell_part, arrays), (coordinate_part, coordinates)):
        for tag in re.finditer(r"<DataArray\s([^>]*)/>", part):
            attributes = dict(re.findall(r'(\w+)="([^"]*)"', tag.group(1)))
            if attributes.get("type") != "Float64" or attributes.get("format") != "appended":
                raise ValueError(f"{path}: DataArray {attributes.get('Name')!r} is "
                                 f"{attributes.get('type')}/{attributes.get('format')}, "
                                 "expected Float64/appended")
            values = block(int(attributes["offset"]))
            into[attributes["Name"]] = (int(attributes.get("NumberOfComponents", "1")), values)
    return lo, counts, arrays, [coordinates[axis][1] for axis in ("x", "y", "z")]


class _Frame:
    """One .pvtr frame: the whole grid's extent and its pieces (one per rank)."""

    def __init__(self, path):
        self.path = path
        _require_file(path, "a VTK frame named in fields.pvd")
        root = ElementTree.parse(path).getroot()
        grid = root.find("PRectilinearGrid")
        if grid is None:
            raise ValueError(f"{path}: not a PRectilinearGrid file")
        _, self.counts = _extent_cells(grid.get("WholeExtent"), path)
        self.names = [a.get("Name") for a in grid.find("PCellData").findall("PDataArray")]
        folder = os.path.dirname(path)
        self.pieces = [os.path.join(folder, p.get("Source")) for p in grid.findall("Piece")]
        if not self.pieces:
            raise ValueError(f"{path}: no pieces")

    def assemble(self, names):
        """{name: whole-grid array} (layout as `Run.field`), and the node coordinates per grid
        axis. Raises ValueError when the pieces do not tile the grid exactly once."""
        dimension = 3 if self.counts[2] > 0 else 2
        shape = tuple(max(c, 1) for c in self.counts)  # VTK's flat third axis of 2-D: 1 cell
        whole = {}
        covered = np.zeros(shape, dtype=int)
        nodes = [np.full(c + 1, np.nan) for c in self.counts[:dimension]]
        for source in self.pieces:
            lo, counts, arrays, coordinates = _read_piece(_require_file(source, "a VTK piece"))
            cells = tuple(max(c, 1) for c in counts)
            box = tuple(slice(lo[a], lo[a] + cells[a]) for a in range(3))
            covered[box] += 1
            for a in range(dimension):
                nodes[a][lo[a]:lo[a] + counts[a] + 1] = coordinates[a]
            for name in names:
                if name not in arrays:
                    raise ValueError(f"{source}: no array {name!r} (the frame lists it)")
                components, values = arrays[name]
                if name not in whole:
                    whole[name] = np.zeros(shape + (components,))
                # x fastest in the file: C order (z, y, x, component), transposed to [i, j, k].
                whole[name][box] = values.reshape(cells[::-1] + (components,)).transpose(2, 1, 0, 3)
        if not (covered == 1).all():
            raise ValueError(f"{self.path}: its pieces do not tile the grid exactly once")
        result = {}
        for name, array in whole.items():
            array = array.reshape(shape[:dimension] + array.shape[-1:])
            components = array.shape[-1]
            if components == 1:
                result[name] = array[..., 0]
            elif components == 3:
                # Vectors are written with 3 components, zero-padded in 2-D: one per grid axis.
                result[name] = array[..., :dimension]
            else:
                result[name] = array
        return result, nodes


# --- the run folder ------------------------------------------------------------------------------

class Run:
    """A granflow run folder, read lazily: each attribute reads its file when asked (monitors,
    profiles and frames afresh each time, so a running run can be followed).

    Attributes:
        folder: the run folder's absolute path.
        manifest: manifest.yaml as a dict (version, ranks, status, steps, wall_time_s, ...).
        status: the manifest's status.
        case_text: case.yaml, the case as run (with any --set overrides applied).
    """

    def __init__(self, folder):
        self.folder = os.path.abspath(os.fspath(folder))
        if not os.path.isdir(self.folder):
            raise FileNotFoundError(f"{self.folder}: no such run folder")
        manifest_path = os.path.join(self.folder, "manifest.yaml")
        if not os.path.isfile(manifest_path):
            raise FileNotFoundError(f"{manifest_path}: no such file (not a granflow run folder?)")
        with open(manifest_path, encoding="utf-8") as f:
            self.manifest = yaml.safe_load(f) or {}
        self._grid = None

    def __repr__(self):
        return f"Run({self.folder!r}, status={self.status!r})"

    def _path(self, *parts):
        return os.path.join(self.folder, *parts)

    @property
    def status(self):
        return self.manifest.get("status")

    @property
    def case_text(self):
        with open(_require_file(self._path("case.yaml"), "the case as run"),
                  encoding="utf-8") as f:
            return f.read()

    @property
    def log_text(self):
        """run.log."""
        with open(_require_file(self._path("run.log"), "the run's log"), encoding="utf-8") as f:
            return f.read()

    @property
    def checkpoints(self):
        """The HDF5 checkpoints' paths (checkpoints/step_N.h5), oldest first. They are not read
        here (that needs h5py): fields come from the VTK frames."""
        folder = self._path("checkpoints")
        if not os.path.isdir(folder):
            return []
        return sorted(os.path.join(folder, n) for n in os.listdir(folder)
                      if re.fullmatch(r"step_[0-9]+\.h5", n))

    # --- monitors ---

    @property
    def monitors(self):
        """monitors.csv as a DataFrame: one row per monitored step, columns time (s), dt (s),
        step and the case's monitors. Values are the written doubles exactly. A last line cut
        short (a run killed while appending) is left out."""
        path = _require_file(self._path("monitors.csv"), "the monitors")
        with open(path, encoding="utf-8") as f:
            text = f.read()
        if text and not text.endswith("\n"):
            text = text[:text.rfind("\n") + 1]
        return _read_csv_exact(io.StringIO(text))

    # --- profiles ---

    def _profile_files(self):
        """[(time, kind, path)] from the names in profiles/ (written times, rounded to 1e-6 s)."""
        folder = self._path("profiles")
        if not os.path.isdir(folder):
            return []
        found = []
        for name in os.listdir(folder):
            match = _PROFILE_NAME.match(name)
            if match:
                found.append((float(match["time"]), match["kind"], os.path.join(folder, name)))
        return sorted(found)

    @property
    def profile_times(self):
        """The times (s, sorted) at which some profile was written."""
        times = []
        for t, _, _ in self._profile_files():
            if not times or abs(t - times[-1]) > _time_tolerance(t):
                times.append(t)
        return times

    @property
    def profile_kinds(self):
        """The kinds of profile in profiles/ (the file-name stems: "profile" for the interface
        height h(x), "phreatic", "free_surface", a Richards section's name, ...)."""
        return sorted({kind for _, kind, _ in self._profile_files()})

    def profile(self, time, kind=None):
        """The profile written at `time` (s; the nearest within 1e-6 s) as a DataFrame, with
        the file's comment line in `.attrs["comment"]` and its path in `.attrs["path"]`.

        `kind` picks one where several kinds were written at that time (see profile_kinds).
        Raises KeyError naming the available times, or kinds."""
        files = self._profile_files()
        at = [(k, p) for t, k, p in files if abs(t - time) <= _time_tolerance(time)]
        if not at:
            raise KeyError(f"{self.folder}: no profile at t = {time:g} s; profiles at "
                           f"{_format_times(self.profile_times)} s")
        kinds = sorted(k for k, _ in at)
        if kind is None:
            if len(at) > 1:
                raise KeyError(f"{self.folder}: {len(at)} profiles at t = {time:g} s, pass "
                               f"kind= one of {kinds}")
            kind, path = at[0]
        else:
            chosen = [p for k, p in at if k == kind]
            if not chosen:
                raise KeyError(f"{self.folder}: no profile of kind {kind!r} at t = {time:g} s; "
                               f"kinds there: {kinds}")
            path = chosen[0]
        table = _read_csv_exact(path)
        with open(path, encoding="utf-8") as f:
            first = f.readline()
        table.attrs["comment"] = first[1:].strip() if first.startswith("#") else ""
        table.attrs["path"] = path
        table.attrs["kind"] = kind
        return table

    # --- field frames ---

    def _frames(self):
        """[(time, .pvtr path)] from fields.pvd, in the index's order (ascending times)."""
        index = _require_file(self._path("fields.pvd"), "the index of the VTK frames")
        root = ElementTree.parse(index).getroot()
        return [(float(d.get("timestep")), self._path(d.get("file")))
                for d in root.iter("DataSet")]

    @property
    def frame_times(self):
        """The times (s, sorted) of the VTK frames."""
        return sorted(t for t, _ in self._frames())

    def _frame_at(self, time):
        frames = self._frames()
        if not frames:
            raise KeyError(f"{self._path('fields.pvd')}: no frames")
        if time is None:
            return max(frames)
        t, path = min(frames, key=lambda f: abs(f[0] - time))
        if abs(t - time) > _time_tolerance(time):
            raise KeyError(f"{self.folder}: no frame at t = {time:g} s; frames at "
                           f"{_format_times(self.frame_times)} s")
        return t, path

    @property
    def dimension(self):
        """2 or 3: the grid's dimension (the writer gives a 2-D grid a flat third axis)."""
        return self.grid.dimension

    def field_names(self, time=None):
        """The fields stored in the frame at `time` (default the last)."""
        return list(_Frame(self._frame_at(time)[1]).names)

    def field(self, name, time=None):
        """The field `name` over the whole grid (every rank's piece in place) from the VTK frame
        at `time` (s; the nearest frame within 1e-6 s; default the last frame).

        Returns a float64 array indexed [i, j] in 2-D ((x, z) cells) and [i, j, k] in 3-D; a
        vector (velocity, darcy_flux, ...) has a last axis of one component per grid axis, e.g.
        velocity[i, j, 1] the vertical velocity in 2-D. Values are cell-centred (velocity: the
        mean of the two faces of the cell). SI units. Coordinates: `run.grid`.

        Raises KeyError naming the available fields or frame times."""
        return self.fields([name], time)[name]

    def fields(self, names=None, time=None):
        """{name: array} for several fields of one frame (default all), as `field`."""
        t, path = self._frame_at(time)
        frame = _Frame(path)
        names = list(frame.names) if names is None else list(names)
        unknown = [n for n in names if n not in frame.names]
        if unknown:
            raise KeyError(f"{path}: no field {unknown[0]!r}; fields: {frame.names}")
        arrays, nodes = frame.assemble(names)
        if self._grid is None:
            self._grid = self._make_grid(nodes)
        return arrays

    def _make_grid(self, nodes):
        axes = ("x", "z") if len(nodes) == 2 else ("x", "y", "z")
        return Grid(axes=axes, shape=tuple(len(n) - 1 for n in nodes), nodes=tuple(nodes))

    @property
    def grid(self):
        """The grid of the frames (a `Grid`: axes, shape, nodes, centres, cell_volume)."""
        if self._grid is None:
            _, path = self._frame_at(None)
            frame = _Frame(path)
            _, nodes = frame.assemble([])
            self._grid = self._make_grid(nodes)
        return self._grid


def read_run(folder):
    """Opens the granflow run folder `folder` (see `Run`). Raises FileNotFoundError naming the
    path when the folder or its manifest.yaml is missing."""
    return Run(folder)
