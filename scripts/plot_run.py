#!/usr/bin/env python3
"""Pictures of one sphcast run.

    python3 scripts/plot_run.py RESULTS_DIR [--snapshots N] [--dpi DPI]
                                [--liquidus T_C --solidus T_C]

Reads what `sphcast run` writes into RESULTS_DIR and writes PNGs into
RESULTS_DIR/plots/, each only when its inputs exist:

  mould_temperature.png without particles (`sphcast mould`): mould
                        temperature snapshots (3D: the mid-plane z slice)
  fill_sequence.png     4-6 snapshots of the melt particles (kind != wall)
                        coloured by temperature (by speed without one) over
                        the mould temperature field; wall particles grey.
                        3D: a slice through the middle of the casting,
                        across its thinnest direction.
  cooling_curves.png    temperature vs time at the mould's thermocouples
                        (mould_probes.csv; probes.csv of `sphcast mould`)
  probes.png            the scene's probes (probes.csv of `sphcast run`),
                        one panel per kind and quantity: point probes'
                        pressure, speed, temperature, solid fraction (drawn
                        only where valid), wall pressure sensors, level
                        gauges
  solid_fraction.png    solid fraction vs time (solid_fraction.csv, else
                        the mean over the melt particles of each snapshot)
  casting_maps.png      solidification time and Niyama criterion of the last
                        snapshot (particle fields solidification_time, niyama)
  fill_indicators.png   the fill's indicators on the last snapshot: time at
                        the free surface (oxide films), where fronts met
                        (entrapped air) and how hot they were (cold shuts)
  ledger.png            energy and mass ledger vs time (ledger.csv), one
                        panel per unit
  fill_fraction.png     fill fraction vs time (fill.csv or ledger.csv)
  <name>.png            any other CSV series, one panel per unit

Inputs: particles.pvd + particles_NNNNN.vtu and mould.pvd + mould_NNNNN.vtu
(or .pvtu + per-rank .vtu), as deal.II's DataOutBase::write_vtu / DataOut
write them (ascii, raw binary or zlib-compressed base64, UInt32 or UInt64
headers); CSV series whose first row names the columns with their units
(`time_s`, `kinetic_energy_J`, ...); summary.json (case name for titles,
probe arrival times).

Needs Python 3 with numpy and matplotlib (Debian: python3-numpy,
python3-matplotlib). If the python3 on PATH lacks them, the script re-runs
itself with /usr/bin/python3.
"""

import os
import sys

try:
    import numpy as np
    import matplotlib
except ImportError:  # e.g. a pyenv python3 first on PATH: use Debian's
    if os.path.exists("/usr/bin/python3") and os.path.realpath(sys.executable) != os.path.realpath("/usr/bin/python3"):
        os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
    sys.exit("plot_run.py needs numpy and matplotlib (apt-get install python3-numpy python3-matplotlib)")

matplotlib.use("Agg")
import argparse  # noqa: E402
import base64  # noqa: E402
import csv  # noqa: E402
import json  # noqa: E402
import math  # noqa: E402
import xml.etree.ElementTree as ET  # noqa: E402
import zlib  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402
from matplotlib.tri import Triangulation  # noqa: E402

STYLE = {
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.6,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.fontsize": 9,
    "legend.frameon": False,
    "lines.linewidth": 1.6,
}
WALL_GREY = "#b8b8b8"
MELT_CMAP = "turbo"
SPEED_CMAP = "viridis"

# ---------------------------------------------------------------------------
# VTK XML reading (what deal.II writes)

VTK_DTYPES = {
    "Int8": "i1", "UInt8": "u1", "Int16": "i2", "UInt16": "u2",
    "Int32": "i4", "UInt32": "u4", "Int64": "i8", "UInt64": "u8",
    "Float32": "f4", "Float64": "f8",
}


def _b64len(nbytes):
    return 4 * ((nbytes + 2) // 3)


def _split_header(text, n_header, header_dtype):
    """Decode a base64 DataArray that starts with n_header integers.

    deal.II (and VTK) encode the header and the data as two base64 strings
    written one after the other; some writers encode both in one. Try the
    former, fall back to the latter. Returns (header ints, data bytes)."""
    hsz = header_dtype.itemsize
    hbytes = n_header * hsz
    hlen = _b64len(hbytes)
    header = np.frombuffer(base64.b64decode(text[:hlen])[:hbytes], header_dtype)
    return header, hlen, hbytes


def decode_binary(text, dtype, header_dtype, compressed):
    text = "".join(text.split())
    hsz = header_dtype.itemsize
    if not text:
        return np.zeros(0, dtype)
    if compressed:
        # header: [number of blocks, block size, size of the last block,
        #          compressed size of each block]
        first = np.frombuffer(base64.b64decode(text[:_b64len(3 * hsz)])[:3 * hsz], header_dtype)
        n_blocks = int(first[0])
        header, hlen, hbytes = _split_header(text, 3 + n_blocks, header_dtype)
        sizes = [int(s) for s in header[3:]]
        total = sum(sizes)
        data = None
        try:
            data = base64.b64decode(text[hlen:])
            if len(data) < total:
                data = None
        except ValueError:
            data = None
        if data is None:
            data = base64.b64decode(text)[hbytes:]
        out, offset = [], 0
        for s in sizes:
            out.append(zlib.decompress(data[offset:offset + s]))
            offset += s
        raw = b"".join(out)
    else:
        # header: [number of bytes]
        header, hlen, hbytes = _split_header(text, 1, header_dtype)
        nbytes = int(header[0])
        data = None
        try:
            data = base64.b64decode(text[hlen:])
            if len(data) < nbytes:
                data = None
        except ValueError:
            data = None
        if data is None:
            data = base64.b64decode(text)[hbytes:]
        raw = data[:nbytes]
    return np.frombuffer(raw, dtype)


class VtkFile:
    """One .vtu (or a .pvtu and its pieces): points, cells, point and cell
    data. Arrays are decoded on first use."""

    def __init__(self, path):
        self.path = path
        self._arrays = {}
        if path.endswith(".pvtu"):
            root = ET.parse(path).getroot()
            base = os.path.dirname(path)
            self.pieces = [VtkFile(os.path.join(base, p.get("Source")))
                           for p in root.iter("Piece")]
            self.time = self.pieces[0].time if self.pieces else None
            return
        self.pieces = None
        root = ET.parse(path).getroot()
        if root.get("type") != "UnstructuredGrid":
            raise ValueError(f"{path}: not a VTK UnstructuredGrid ({root.get('type')})")
        order = "<" if root.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
        self._order = order
        self._header = np.dtype(order + VTK_DTYPES[root.get("header_type", "UInt32")])
        self._compressed = root.get("compressor") is not None
        if root.find(".//AppendedData") is not None:
            raise ValueError(f"{path}: appended data is not supported")
        self.time = None
        for a in root.iter("DataArray"):
            if a.get("Name") == "TIME":
                self.time = float(a.text.split()[0])
        piece = root.find(".//Piece")
        self.n_points = int(piece.get("NumberOfPoints"))
        self.n_cells = int(piece.get("NumberOfCells"))
        self._elements = {
            "points": piece.find("Points/DataArray"),
        }
        for a in piece.findall("Cells/DataArray"):
            self._elements["cells/" + a.get("Name")] = a
        for a in piece.findall("PointData/DataArray"):
            self._elements["point/" + a.get("Name")] = a
        for a in piece.findall("CellData/DataArray"):
            self._elements["cell/" + a.get("Name")] = a

    def _array(self, key):
        if self.pieces is not None:
            parts = [p._array(key) for p in self.pieces]
            if key == "cells/connectivity":
                shift = np.cumsum([0] + [p.n_points_total() for p in self.pieces[:-1]])
                parts = [c + s for c, s in zip(parts, shift)]
            if key == "cells/offsets":
                shift = np.cumsum([0] + [len(p._array("cells/connectivity")) for p in self.pieces[:-1]])
                parts = [c + s for c, s in zip(parts, shift)]
            return np.concatenate(parts)
        if key not in self._arrays:
            e = self._elements[key]
            dtype = np.dtype(self._order + VTK_DTYPES[e.get("type")])
            fmt = e.get("format", "ascii")
            if fmt == "ascii":
                a = np.array((e.text or "").split(), dtype=dtype)
            elif fmt == "binary":
                a = decode_binary(e.text or "", dtype, self._header, self._compressed)
            else:
                raise ValueError(f"{self.path}: DataArray format '{fmt}' is not supported")
            nc = int(e.get("NumberOfComponents", "1"))
            if nc > 1:
                a = a.reshape(-1, nc)
            self._arrays[key] = a.astype(np.float64) if a.dtype.kind == "f" else a
        return self._arrays[key]

    def n_points_total(self):
        if self.pieces is not None:
            return sum(p.n_points_total() for p in self.pieces)
        return self.n_points

    def names(self, where="point"):
        if self.pieces is not None:
            return self.pieces[0].names(where) if self.pieces else []
        return [k.split("/", 1)[1] for k in self._elements if k.startswith(where + "/")]

    def has(self, name, where="point"):
        return name in self.names(where)

    @property
    def points(self):
        return self._array("points")

    def point(self, name):
        return self._array("point/" + name)

    def cell(self, name):
        return self._array("cell/" + name)

    def cells(self):
        return (self._array("cells/connectivity"), self._array("cells/offsets"),
                self._array("cells/types"))


def read_pvd(path):
    """[(time, file path)] of a .pvd collection, sorted by time."""
    root = ET.parse(path).getroot()
    base = os.path.dirname(path)
    out = [(float(d.get("timestep", "nan")), os.path.join(base, d.get("file")))
           for d in root.iter("DataSet")]
    return sorted(out, key=lambda r: r[0])


def read_csv(path):
    """Header and columns of a CSV series ({name: float array}), or None."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    if len(rows) < 2:
        return None
    header = [h.strip() for h in rows[0]]
    cols = {}
    for k, name in enumerate(header):
        vals = []
        for r in rows[1:]:
            try:
                vals.append(float(r[k]))
            except (ValueError, IndexError):
                vals.append(math.nan)
        cols[name] = np.array(vals)
    return header, cols


# ---------------------------------------------------------------------------
# helpers

UNITS = {
    "J": "J", "kJ": "kJ", "MJ": "MJ", "kg": "kg", "g": "g", "W": "W", "K": "K",
    "C": "°C", "degC": "°C", "s": "s", "m": "m", "mm": "mm", "Pa": "Pa",
    "MPa": "MPa", "bar": "bar", "m_s": "m/s", "kg_s": "kg/s", "W_m2": "W/m²",
    "W_m2K": "W/(m² K)", "m2": "m²", "m3": "m³", "kg_m3": "kg/m³", "J_kg": "J/kg",
    "percent": "%", "pct": "%", "K_s": "K/s", "C_s": "°C/s", "Hz": "Hz",
    "1_s": "1/s", "bytes": "bytes",
}


def label_unit(name):
    """('kinetic energy', 'J') from 'kinetic_energy_J'."""
    parts = name.split("_")
    for n in (2, 1):
        if len(parts) > n and "_".join(parts[-n:]) in UNITS:
            return " ".join(parts[:-n]), UNITS["_".join(parts[-n:])]
    return " ".join(parts), ""


def time_column(header, cols):
    for h in header:
        if h.lower() in ("time_s", "t_s", "time", "t"):
            return h
    return header[0]


def to_celsius(name, values):
    """Temperatures in °C: names with _K/kelvin are converted; plain
    T/temperature count as kelvin when all values exceed 250."""
    low = name.lower()
    if low.endswith("_k") or "kelvin" in low:
        return values - 273.15
    if low.endswith("_c") or "celsius" in low or "degc" in low:
        return values
    finite = values[np.isfinite(values)]
    if finite.size and finite.min() > 250.0:
        return values - 273.15
    return values


def temperature_name(vtk):
    names = vtk.names("point")
    for n in ("temperature_C", "T_C", "temperature_K", "T_K", "temperature", "T"):
        if n in names:
            return n
    for n in names:
        if "temperature" in n.lower():
            return n
    return None


def title_prefix(summary):
    case = summary.get("case") if summary else None
    return f"{case}: " if case else ""


def estimate_spacing(xy, dim):
    """Typical particle spacing: nearest-neighbour distances of a sample."""
    n = len(xy)
    if n < 2:
        return 1e-3
    rng = np.random.default_rng(0)
    ref = xy if n <= 20000 else xy[rng.choice(n, 20000, replace=False)]
    sample = ref[rng.choice(len(ref), min(300, len(ref)), replace=False)]
    best = np.full(len(sample), np.inf)
    for start in range(0, len(ref), 5000):
        d = np.linalg.norm(sample[:, None, :] - ref[None, start:start + 5000, :], axis=2)
        d[d == 0] = np.inf
        best = np.minimum(best, d.min(axis=1))
    dp = float(np.median(best[np.isfinite(best)])) if np.isfinite(best).any() else 1e-3
    return dp * (len(ref) / n) ** (1.0 / dim)


def melt_mask(kind):
    """Melt particles: fluid (0) and frozen (2). Walls (1) and the inlet
    buffer (3), which waits outside the cavity to be poured, are not melt."""
    return (kind == 0) | (kind == 2)


def boundary_mask(kind):
    """Wall particles and the inlet buffer, drawn grey."""
    return (kind == 1) | (kind == 3)


class Snapshot:
    """The particles of one output, reduced to the plotting plane."""

    def __init__(self, time, path, plane=None):
        self.time = time
        self.vtk = VtkFile(path)
        pts = self.vtk.points
        self.dim3 = bool(np.ptp(pts[:, 2]) > 0) if len(pts) else False
        self.kind = self.vtk.point("kind") if self.vtk.has("kind") else np.zeros(len(pts))
        self.pts = pts

    def fields(self):
        return self.vtk.names("point")

    def value(self, name):
        if name == "speed":
            v = self.vtk.point("velocity")
            return np.linalg.norm(v.reshape(len(self.pts), -1), axis=1)
        return self.vtk.point(name)


class Plane:
    """Which plane the pictures show: 2D x-y, or a slice of a 3D run across
    the casting's thinnest direction, through its middle."""

    def __init__(self, last_snapshot):
        pts = last_snapshot.pts
        melt = melt_mask(last_snapshot.kind)
        self.dim = 3 if last_snapshot.dim3 else 2
        self.axes = (0, 1)
        self.normal = None
        self.level = 0.0
        sel = pts[melt] if melt.any() else pts
        if self.dim == 3:
            extent = np.ptp(sel, axis=0)
            self.normal = int(np.argmin(extent))
            self.axes = tuple(a for a in range(3) if a != self.normal)
            self.level = float(0.5 * (sel[:, self.normal].min() + sel[:, self.normal].max()))
        self.dp = estimate_spacing(sel[:, :self.dim] if self.dim == 2 else sel, self.dim)
        names = "xyz"
        self.xlabel = f"{names[self.axes[0]]} [m]"
        self.ylabel = f"{names[self.axes[1]]} [m]"

    def describe(self):
        if self.dim == 2:
            return ""
        return f"slice {'xyz'[self.normal]} = {self.level * 1e3:.1f} mm"

    def select(self, pts):
        """Mask of the particles in the slice, and their 2D coordinates."""
        if self.dim == 2:
            return np.ones(len(pts), bool), pts[:, :2]
        d = pts[:, self.normal] - self.level
        # the particle layer nearest the mid-plane
        if len(d):
            nearest = d[np.argmin(np.abs(d))]
            mask = np.abs(d - nearest) < 0.5 * self.dp
        else:
            mask = np.zeros(0, bool)
        return mask, pts[:, list(self.axes)]


def mould_triangulation(vtk, plane, field):
    """Triangles (x, y, triangles, values) of the mould field on the plane."""
    conn, offsets, types = vtk.cells()
    pts = vtk.points
    values = to_celsius(field, vtk.point(field))
    starts = np.concatenate([[0], offsets[:-1]])
    if plane.dim == 2:
        tris = []
        for t, size in ((9, 4), (70, None), (8, 4)):
            sel = types == t
            if not sel.any():
                continue
            idx = starts[sel][:, None] + np.arange(4)[None, :]
            q = conn[idx]
            if t == 8:  # VTK_PIXEL vertex order
                q = q[:, [0, 1, 3, 2]]
            tris.append(q[:, [0, 1, 2]])
            tris.append(q[:, [0, 2, 3]])
        sel = types == 5
        if sel.any():
            idx = starts[sel][:, None] + np.arange(3)[None, :]
            tris.append(conn[idx])
        if not tris:
            return None
        tri = np.concatenate(tris)
        return pts[:, 0], pts[:, 1], tri, values
    # 3D: cut the hexahedra with the plane
    sel = (types == 12) | (types == 72) | (types == 11)
    if not sel.any():
        return None
    idx = starts[sel][:, None] + np.arange(8)[None, :]
    h = conn[idx]
    if (types[sel] == 11).any():  # VTK_VOXEL order
        vox = types[sel] == 11
        h[vox] = h[vox][:, [0, 1, 3, 2, 4, 5, 7, 6]]
    s = pts[h, plane.normal] - plane.level          # (n, 8)
    cut = (s.min(axis=1) <= 0) & (s.max(axis=1) >= 0) & (np.ptp(s, axis=1) > 0)
    h, s = h[cut], s[cut]
    edges = ((0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
             (0, 4), (1, 5), (2, 6), (3, 7))
    xs, ys, vs = [], [], []
    a0, a1 = plane.axes
    P = pts[h]                                       # (n, 8, 3)
    V = values[h]
    for a, b in edges:
        sa, sb = s[:, a], s[:, b]
        ok = (sa * sb <= 0) & (sa != sb)
        w = np.where(ok, sa / np.where(ok, sa - sb, 1.0), np.nan)
        p = P[:, a] + w[:, None] * (P[:, b] - P[:, a])
        xs.append(p[:, a0])
        ys.append(p[:, a1])
        vs.append(V[:, a] + w * (V[:, b] - V[:, a]))
    X, Y, Vv = np.stack(xs, 1), np.stack(ys, 1), np.stack(vs, 1)   # (n, 12)
    x_out, y_out, v_out, tri = [], [], [], []
    base = 0
    for xr, yr, vr in zip(X, Y, Vv):
        ok = np.isfinite(xr)
        xr, yr, vr = xr[ok], yr[ok], vr[ok]
        if len(xr) < 3:
            continue
        # merge duplicates (cuts through vertices), order by angle
        key = np.round(np.stack([xr, yr], 1) / 1e-12)
        _, first = np.unique(key, axis=0, return_index=True)
        xr, yr, vr = xr[first], yr[first], vr[first]
        if len(xr) < 3:
            continue
        ang = np.arctan2(yr - yr.mean(), xr - xr.mean())
        o = np.argsort(ang)
        xr, yr, vr = xr[o], yr[o], vr[o]
        n = len(xr)
        x_out.append(xr)
        y_out.append(yr)
        v_out.append(vr)
        tri.extend([(base, base + k, base + k + 1) for k in range(1, n - 1)])
        base += n
    if not tri:
        return None
    return (np.concatenate(x_out), np.concatenate(y_out), np.array(tri),
            np.concatenate(v_out))


def draw_particles(ax, xy, values, dp, cmap, norm, zorder=3):
    """Discs of about the particle spacing dp (data units), coloured by values."""
    if len(xy) == 0:
        return None
    size = 1.45 * dp  # covers a square lattice without gaps
    coll = EllipseCollection(np.full(len(xy), size), np.full(len(xy), size),
                             np.zeros(len(xy)), units="xy", offsets=xy,
                             offset_transform=ax.transData, cmap=cmap, norm=norm,
                             linewidths=0, zorder=zorder)
    coll.set_array(np.asarray(values))
    coll.set_rasterized(True)
    ax.add_collection(coll)
    return coll


def draw_walls(ax, xy, dp):
    if len(xy) == 0:
        return
    coll = EllipseCollection(np.full(len(xy), 0.6 * dp), np.full(len(xy), 0.6 * dp),
                             np.zeros(len(xy)), units="xy", offsets=xy,
                             offset_transform=ax.transData, facecolors=WALL_GREY,
                             edgecolors="none", alpha=0.8, zorder=2)
    coll.set_rasterized(True)
    ax.add_collection(coll)


def nearest(times, t):
    times = np.asarray(times)
    return int(np.argmin(np.abs(times - t))) if len(times) else None


def fill_history(results):
    """(time, fill fraction) from fill.csv or ledger.csv, or None."""
    for name in ("fill.csv", "ledger.csv"):
        path = os.path.join(results, name)
        if not os.path.exists(path):
            continue
        data = read_csv(path)
        if data is None:
            continue
        header, cols = data
        for h in header:
            if "fill" in h.lower():
                return cols[time_column(header, cols)], cols[h], h
    return None


def choose_snapshots(times, fill, n_max):
    """Indices of up to n_max snapshots: along the filling when a fill
    history exists (equal steps of fill fraction, then the last output),
    else evenly spaced."""
    n = len(times)
    if n <= n_max:
        return list(range(n))
    chosen = []
    if fill is not None:
        t, f, _ = fill
        ok = np.isfinite(f)
        t, f = t[ok], f[ok]
        if len(f) > 1 and np.nanmax(f) > np.nanmin(f):
            fmax, f0 = f.max(), f.min()
            levels = f0 + (fmax - f0) * np.arange(1, n_max) / (n_max - 1)
            for lev in levels:
                k = int(np.argmax(f >= lev - 1e-9 * max(1.0, fmax)))
                chosen.append(nearest(times, t[k]))
            chosen.append(n - 1)
            chosen = sorted(set(chosen))
    if len(chosen) < min(4, n_max):
        chosen = sorted(set(np.linspace(0, n - 1, n_max).round().astype(int).tolist()))
    return chosen


# ---------------------------------------------------------------------------
# the plots


def plot_fill_sequence(results, out, summary, args):
    pvd = os.path.join(results, "particles.pvd")
    if not os.path.exists(pvd):
        return None
    records = read_pvd(pvd)
    if not records:
        return None
    mould_records = []
    mpvd = os.path.join(results, "mould.pvd")
    if os.path.exists(mpvd):
        mould_records = read_pvd(mpvd)
    fill = fill_history(results)
    idx = choose_snapshots([r[0] for r in records], fill, args.snapshots)
    snaps = [Snapshot(*records[k]) for k in idx]
    plane = Plane(snaps[-1])

    # what colours the melt
    tname = temperature_name(snaps[-1].vtk)
    melt_field, melt_label, melt_cmap = ("speed", "Melt speed [m/s]", SPEED_CMAP)
    if tname is not None:
        melt_field, melt_label, melt_cmap = (tname, "Temperature [°C]", MELT_CMAP)

    # mould snapshots at the same times
    moulds = []
    mfield = None
    for s in snaps:
        m = None
        if mould_records:
            k = nearest([r[0] for r in mould_records], s.time)
            vtk = VtkFile(mould_records[k][1])
            mfield = temperature_name(vtk)
            if mfield is not None:
                m = mould_triangulation(vtk, plane, mfield)
        moulds.append(m)

    # colour scales shared by all panels
    melt_vals, mould_vals, data = [], [], []
    for s, m in zip(snaps, moulds):
        mask, xy = plane.select(s.pts)
        melt = melt_mask(s.kind) & mask
        wall = boundary_mask(s.kind) & mask
        v = s.value(melt_field) if (melt_field == "speed" or s.vtk.has(melt_field)) else np.zeros(len(s.pts))
        if melt_field != "speed":
            v = to_celsius(melt_field, v)
        data.append((xy[melt], v[melt], xy[wall]))
        if melt.any():
            melt_vals.append(v[melt])
        if m is not None:
            mould_vals.append(m[3])
    shared = tname is not None
    allm = np.concatenate(melt_vals) if melt_vals else np.array([0.0, 1.0])
    allo = np.concatenate(mould_vals) if mould_vals else np.array([])
    if shared:
        both = np.concatenate([allm, allo])
        norm = Normalize(np.nanmin(both), np.nanmax(both))
        mould_norm, mould_cmap = norm, MELT_CMAP
    else:
        norm = Normalize(0.0, max(np.nanpercentile(allm, 99.5), 1e-12))
        mould_norm = Normalize(np.nanmin(allo), np.nanmax(allo)) if allo.size else None
        mould_cmap = "Greys_r"

    # extent
    boxes = []
    for (mxy, _, wxy), m in zip(data, moulds):
        for p in (mxy, wxy):
            if len(p):
                boxes.append([p[:, 0].min(), p[:, 1].min(), p[:, 0].max(), p[:, 1].max()])
        if m is not None:
            boxes.append([m[0].min(), m[1].min(), m[0].max(), m[1].max()])
    boxes = np.array(boxes)
    x0, y0 = boxes[:, 0].min(), boxes[:, 1].min()
    x1, y1 = boxes[:, 2].max(), boxes[:, 3].max()
    pad = 0.02 * max(x1 - x0, y1 - y0)
    x0, x1, y0, y1 = x0 - pad, x1 + pad, y0 - pad, y1 + pad

    n = len(snaps)
    ncol = 3 if n > 4 else 2 if n > 1 else 1
    nrow = math.ceil(n / ncol)
    aspect = (y1 - y0) / max(x1 - x0, 1e-12)
    panel_w = 4.6
    fig = plt.figure(figsize=(panel_w * ncol + 1.4, panel_w * aspect * nrow + 1.3),
                     constrained_layout=True)
    axes = fig.subplots(nrow, ncol, squeeze=False, sharex=True, sharey=True)
    coll = None
    mcoll = None
    for k, (s, m, (mxy, mv, wxy)) in enumerate(zip(snaps, moulds, data)):
        ax = axes[k // ncol][k % ncol]
        ax.set_facecolor("white")
        ax.grid(False)
        if m is not None:
            mcoll = ax.tripcolor(Triangulation(m[0], m[1], m[2]), m[3], shading="gouraud",
                                 cmap=mould_cmap, norm=mould_norm, rasterized=True, zorder=1)
        draw_walls(ax, wxy, plane.dp)
        c = draw_particles(ax, mxy, mv, plane.dp, melt_cmap, norm)
        coll = c or coll
        title = f"t = {s.time:.3g} s"
        if fill is not None:
            ft, ff, _ = fill
            j = nearest(ft, s.time)
            if j is not None and np.isfinite(ff[j]):
                title += f"   fill {100 * ff[j]:.0f} %"
        ax.set_title(title)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
        if k % ncol == 0:
            ax.set_ylabel(plane.ylabel)
        if k // ncol == nrow - 1 or k + ncol >= n:
            ax.set_xlabel(plane.xlabel)
            ax.xaxis.set_tick_params(labelbottom=True)
    for k in range(n, nrow * ncol):
        axes[k // ncol][k % ncol].set_visible(False)
    if coll is not None:
        fig.colorbar(coll, ax=axes, shrink=0.85, label=melt_label, pad=0.01)
    if mcoll is not None and not shared:
        fig.colorbar(mcoll, ax=axes, shrink=0.85, label="Mould temperature [°C]", pad=0.01)
    what = "melt temperature" if shared else "melt speed"
    if mcoll is not None:
        what += " and mould temperature" if shared else ", mould temperature (grey)"
    extra = plane.describe()
    fig.suptitle(f"{title_prefix(summary)}fill sequence: {what}"
                 + (f" ({extra})" if extra else "") + "; wall particles grey",
                 fontsize=12)
    path = os.path.join(out, "fill_sequence.png")
    fig.savefig(path, dpi=args.dpi)
    plt.close(fig)
    return path


class MouldPlane:
    """The plotting plane of a mould-only run: x-y, in 3D the slice through
    the middle of the z range."""

    def __init__(self, vtk):
        pts = vtk.points
        self.dim = 3 if np.ptp(pts[:, 2]) > 0 else 2
        self.axes = (0, 1)
        self.normal = 2 if self.dim == 3 else None
        self.level = float(0.5 * (pts[:, 2].min() + pts[:, 2].max())) if self.dim == 3 else 0.0
        self.xlabel, self.ylabel = "x [m]", "y [m]"

    def describe(self):
        return f"slice z = {self.level * 1e3:.1f} mm" if self.dim == 3 else ""


def plot_mould_sequence(results, out, summary, args):
    """Mould temperature snapshots, for runs without particles (`sphcast mould`)."""
    mpvd = os.path.join(results, "mould.pvd")
    if not os.path.exists(mpvd) or os.path.exists(os.path.join(results, "particles.pvd")):
        return None
    records = read_pvd(mpvd)
    if not records:
        return None
    n_max = min(args.snapshots, 6)
    idx = sorted(set(np.linspace(0, len(records) - 1, min(n_max, len(records))).round().astype(int).tolist()))
    vtks = [VtkFile(records[k][1]) for k in idx]
    field = temperature_name(vtks[-1])
    if field is None:
        return None
    plane = MouldPlane(vtks[-1])
    tris = [mould_triangulation(v, plane, field) for v in vtks]
    vals = np.concatenate([t[3] for t in tris if t is not None])
    norm = Normalize(np.nanmin(vals), np.nanmax(vals))
    t0 = next(t for t in tris if t is not None)
    x0, x1, y0, y1 = t0[0].min(), t0[0].max(), t0[1].min(), t0[1].max()
    n = len(idx)
    ncol = 3 if n > 4 else 2 if n > 1 else 1
    nrow = math.ceil(n / ncol)
    aspect = (y1 - y0) / max(x1 - x0, 1e-12)
    fig = plt.figure(figsize=(4.6 * ncol + 1.4, 4.6 * aspect * nrow + 1.3), constrained_layout=True)
    axes = fig.subplots(nrow, ncol, squeeze=False, sharex=True, sharey=True)
    c = None
    for k, (rec, tri) in enumerate(zip([records[i] for i in idx], tris)):
        ax = axes[k // ncol][k % ncol]
        ax.grid(False)
        if tri is not None:
            c = ax.tripcolor(Triangulation(tri[0], tri[1], tri[2]), tri[3], shading="gouraud",
                             cmap=MELT_CMAP, norm=norm, rasterized=True)
        ax.set_title(f"t = {rec[0]:.3g} s")
        ax.set_aspect("equal")
        if k % ncol == 0:
            ax.set_ylabel(plane.ylabel)
        if k + ncol >= n:
            ax.set_xlabel(plane.xlabel)
            ax.xaxis.set_tick_params(labelbottom=True)
    for k in range(n, nrow * ncol):
        axes[k // ncol][k % ncol].set_visible(False)
    if c is not None:
        fig.colorbar(c, ax=axes, shrink=0.85, label="Mould temperature [°C]", pad=0.01)
    extra = plane.describe()
    fig.suptitle(f"{title_prefix(summary)}mould temperature" + (f" ({extra})" if extra else ""), fontsize=12)
    path = os.path.join(out, "mould_temperature.png")
    fig.savefig(path, dpi=args.dpi)
    plt.close(fig)
    return path


def read_series(path):
    """read_csv(path), or None when the file is missing or has no rows."""
    return read_csv(path) if os.path.exists(path) else None


def probe_kinds(header):
    """Names of the point probes, wall sensors and level gauges of a
    `sphcast run` probes.csv (NAME_valid, NAME_wetted, NAME_level_m)."""
    def names(suffix):
        return [h[:-len(suffix)] for h in header if h.endswith(suffix)]
    return names("_valid"), names("_wetted"), names("_level_m")


def plot_cooling_curves(results, out, summary, args):
    # `sphcast run` writes the mould's thermocouples to mould_probes.csv
    # (columns NAME_C); `sphcast mould` to probes.csv. A run's probes.csv
    # holds the scene's probes instead (plot_probes).
    path = os.path.join(results, "mould_probes.csv")
    if not os.path.exists(path):
        path = os.path.join(results, "probes.csv")
    data = read_series(path)
    if data is None or any(probe_kinds(data[0])):
        return None
    header, cols = data
    tc = time_column(header, cols)
    names = [h for h in header if h != tc]
    temps = [h for h in names if label_unit(h)[1] in ("°C", "K") or "temp" in h.lower()
             or h.lower().startswith("t_")]
    names = temps or names
    if not names:
        return None
    fig, ax = plt.subplots(figsize=(8, 4.8), constrained_layout=True)
    is_temp = bool(temps)
    for h in names:
        label, unit = label_unit(h)
        y = to_celsius(h, cols[h]) if is_temp else cols[h]
        for w in ("temperature", "temp"):
            label = label.replace(w, "").strip()
        ax.plot(cols[tc], y, label=label or h)
    if is_temp:
        for value, name_l in ((args.liquidus, "liquidus"), (args.solidus, "solidus")):
            if value is not None:
                ax.axhline(value, color="0.35", ls="--", lw=0.9)
                ax.annotate(f"{name_l} {value:g} °C", (1.0, value), xycoords=("axes fraction", "data"),
                            xytext=(-4, 3), textcoords="offset points", ha="right", fontsize=8, color="0.3")
    ax.set_xlabel("Time [s]")
    ax.set_ylabel("Temperature [°C]" if is_temp else "Probe value")
    ax.set_title(f"{title_prefix(summary)}temperatures at the probes ({os.path.basename(path)})")
    if len(names) > 1:
        ax.legend(loc="best", ncol=2 if len(names) > 6 else 1)
    out_path = os.path.join(out, "cooling_curves.png")
    fig.savefig(out_path, dpi=args.dpi)
    plt.close(fig)
    return out_path


def plot_probes(results, out, summary, args):
    data = read_series(os.path.join(results, "probes.csv"))
    if data is None:
        return None
    header, cols = data
    points, sensors, gauges = probe_kinds(header)
    if not (points or sensors or gauges):
        return None
    t = cols[time_column(header, cols)]

    def where_valid(name, values):
        return np.where(cols[name + "_valid"] > 0.5, values, np.nan)

    panels = []  # (title, y label, [(label, values)])
    if points:
        panels.append(("Point probes: pressure", "Pressure [Pa]",
                       [(n, where_valid(n, cols[n + "_p_Pa"])) for n in points]))
        speed = []
        for n in points:
            v2 = sum(cols[n + "_v" + c + "_m_s"] ** 2 for c in "xyz" if n + "_v" + c + "_m_s" in cols)
            speed.append((n, where_valid(n, np.sqrt(v2))))
        panels.append(("Point probes: speed", "Speed [m/s]", speed))
        temps = [(n, where_valid(n, cols[n + "_T_C"])) for n in points if n + "_T_C" in cols]
        if temps:
            panels.append(("Point probes: temperature", "Temperature [°C]", temps))
        solid = [(n, where_valid(n, cols[n + "_solid_fraction"])) for n in points
                 if n + "_solid_fraction" in cols]
        if solid:
            panels.append(("Point probes: solid fraction", "Solid fraction [-]", solid))
    if sensors:
        panels.append(("Wall pressure sensors (mean over the face)", "Pressure [Pa]",
                       [(n, cols[n + "_p_Pa"]) for n in sensors]))
    if gauges:
        panels.append(("Level gauges (distance along the gauge)", "Level [m]",
                       [(n, cols[n + "_level_m"]) for n in gauges]))
    n = len(panels)
    ncol = 2 if n > 1 else 1
    nrow = math.ceil(n / ncol)
    fig = plt.figure(figsize=(6.2 * ncol, 3.6 * nrow + 0.6), constrained_layout=True)
    axes = fig.subplots(nrow, ncol, squeeze=False)
    for k, (title, ylabel, series) in enumerate(panels):
        ax = axes[k // ncol][k % ncol]
        for j, (label, values) in enumerate(series):
            ax.plot(t, values, label=label, ls=LINESTYLES[j % 4])
        ax.set_xlabel("Time [s]")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.legend(loc="best")
    for k in range(n, nrow * ncol):
        axes[k // ncol][k % ncol].set_visible(False)
    fig.suptitle(f"{title_prefix(summary)}probes (probes.csv)", fontsize=12)
    out_path = os.path.join(out, "probes.png")
    fig.savefig(out_path, dpi=args.dpi)
    plt.close(fig)
    return out_path


def plot_solid_fraction(results, out, summary, args):
    path = os.path.join(results, "solid_fraction.csv")
    fig = None
    if os.path.exists(path):
        data = read_csv(path)
        if data is not None:
            header, cols = data
            tc = time_column(header, cols)
            names = [h for h in header if h != tc]
            fig, ax = plt.subplots(figsize=(8, 4.8), constrained_layout=True)
            for h in names:
                ax.plot(cols[tc], cols[h], label=label_unit(h)[0])
            if len(names) > 1:
                ax.legend(loc="best")
            source = "solid_fraction.csv"
    thermal = os.path.join(results, "thermal.csv")
    if fig is None and os.path.exists(thermal):
        # `sphcast run` writes the mass-weighted mean solid fraction of the
        # melt at every probe interval into thermal.csv.
        data = read_csv(thermal)
        if data is not None and "mean_solid_fraction" in data[0]:
            header, cols = data
            tc = time_column(header, cols)
            fig, ax = plt.subplots(figsize=(8, 4.8), constrained_layout=True)
            ax.plot(cols[tc], cols["mean_solid_fraction"], label="mean solid fraction of the melt")
            t_solid = summary.get("solidification_start_s") if summary else None
            if isinstance(t_solid, (int, float)):
                ax.axvline(t_solid, color="0.4", ls=":", lw=0.9)
                ax.annotate(f"first solid {t_solid:.3g} s", (t_solid, 1.0), xycoords=("data", "axes fraction"),
                            xytext=(3, -12), textcoords="offset points", fontsize=8, color="0.3")
            t_fill = summary.get("fill_time_s") if summary else None
            if isinstance(t_fill, (int, float)):
                ax.axvline(t_fill, color="0.4", ls="--", lw=0.9)
                ax.annotate(f"filled {t_fill:.3g} s", (t_fill, 0.9), xycoords=("data", "axes fraction"),
                            xytext=(3, -12), textcoords="offset points", fontsize=8, color="0.3")
            ax.legend(loc="upper left")
            source = "thermal.csv"
    if fig is None:
        pvd = os.path.join(results, "particles.pvd")
        if not os.path.exists(pvd):
            return None
        records = read_pvd(pvd)
        if not records or not VtkFile(records[-1][1]).has("solid_fraction"):
            return None
        t, mean, frozen = [], [], []
        for time, p in records:
            s = Snapshot(time, p)
            if not s.vtk.has("solid_fraction"):
                continue
            melt = melt_mask(s.kind)
            if not melt.any():
                continue
            fs = s.value("solid_fraction")[melt]
            t.append(time)
            mean.append(float(np.mean(fs)))
            frozen.append(float(np.mean(s.kind[melt] == 2)))
        if not t:
            return None
        fig, ax = plt.subplots(figsize=(8, 4.8), constrained_layout=True)
        ax.plot(t, mean, marker="o", ms=3, label="mean solid fraction of the melt particles")
        if max(frozen) > 0:
            ax.plot(t, frozen, marker="s", ms=3, ls="--", label="share of frozen particles (kind 2)")
        ax.legend(loc="best")
        source = "particle snapshots"
    ax.set_xlabel("Time [s]")
    ax.set_ylabel("Solid fraction [-]")
    # A run that ends early in the solidification (the main 2D case) has a
    # mean solid fraction of a few 1e-3: on 0 ... 1 that is a flat line.
    top = max((np.nanmax(l.get_ydata()) for l in ax.get_lines() if len(l.get_ydata())), default=1.0)
    ax.set_ylim(-0.02, 1.02) if top > 0.3 else ax.set_ylim(0.0, max(1.3 * top, 1e-3))
    ax.set_title(f"{title_prefix(summary)}solidification progress ({source})")
    out_path = os.path.join(out, "solid_fraction.png")
    fig.savefig(out_path, dpi=args.dpi)
    plt.close(fig)
    return out_path


def plot_casting_maps(results, out, summary, args):
    return plot_particle_maps(results, out, summary, args, (
        ("solidification_time_s", "Local solidification time [s]", "viridis"),
        ("solidification_time", "Local solidification time [s]", "viridis"),
        ("niyama", "Niyama criterion G/√(dT/dt)", "RdYlGn"),
    ), "casting_maps", "casting criteria")


def plot_fill_indicators(results, out, summary, args):
    return plot_particle_maps(results, out, summary, args, (
        ("surface_exposure_s", "Time at the free surface [s]", "magma"),
        ("front_meeting_time_s", "Fronts met [s]", "viridis"),
        ("front_meeting_temperature_C", "Front temperature where fronts met [°C]", "coolwarm"),
    ), "fill_indicators", "the fill's indicators")


def plot_particle_maps(results, out, summary, args, candidates, stem, what):
    pvd = os.path.join(results, "particles.pvd")
    if not os.path.exists(pvd):
        return None
    records = read_pvd(pvd)
    if not records:
        return None
    s = Snapshot(*records[-1])
    fields = [(n, lab, cmap) for n, lab, cmap in candidates if s.vtk.has(n)]
    # sphcast writes solidification_time_s; older outputs the bare name.
    if any(n == "solidification_time_s" for n, _, _ in fields):
        fields = [f for f in fields if f[0] != "solidification_time"]
    if not fields:
        return None
    plane = Plane(s)
    mask, xy = plane.select(s.pts)
    melt = melt_mask(s.kind) & mask
    wall = boundary_mask(s.kind) & mask
    pts = xy[melt | wall]
    x0, y0 = pts.min(axis=0) - 2 * plane.dp
    x1, y1 = pts.max(axis=0) + 2 * plane.dp
    aspect = (y1 - y0) / max(x1 - x0, 1e-12)
    nf = len(fields)
    fig = plt.figure(figsize=(5.6 * nf + 0.5, 5.0 * aspect + 2.2), constrained_layout=True)
    axes = fig.subplots(1, nf, squeeze=False)[0]
    for ax, (name, label, cmap) in zip(axes, fields):
        v = s.value(name)[melt]
        ok = np.isfinite(v) & (v >= 0) if name == "solidification_time" else np.isfinite(v)
        ax.grid(False)
        draw_walls(ax, xy[wall], plane.dp)
        if (~ok).any():  # not (yet) solidified or undefined
            draw_particles(ax, xy[melt][~ok], np.zeros((~ok).sum()), plane.dp,
                           matplotlib.colors.ListedColormap(["#e0e0ff"]), Normalize(0, 1))
        vals = v[ok]
        if vals.size:
            lo, hi = np.percentile(vals, [1, 99]) if name == "niyama" else (vals.min(), vals.max())
            if hi <= lo:
                hi = lo + 1e-12
            c = draw_particles(ax, xy[melt][ok], vals, plane.dp, cmap, Normalize(lo, hi))
            fig.colorbar(c, ax=ax, shrink=0.8, aspect=30, label=label, location="bottom", pad=0.02)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
        ax.set_xlabel(plane.xlabel)
        ax.set_ylabel(plane.ylabel)
        t = label.split(" [")[0]
        if name == "solidification_time" and vals.size:
            t += f"\nlast to freeze: {vals.max():.3g} s"
        if name == "niyama" and vals.size:
            t += "\nlow values: shrinkage-porosity risk"
        if name == "surface_exposure_s" and vals.size:
            t += "\nthe age of the oxide skin each particle carries"
        if name == "front_meeting_time_s":
            t += f"\n{vals.size} particles: entrapped-air risk"
        if name == "front_meeting_temperature_C" and vals.size:
            t += f"\ncoldest {vals.min():.4g} °C: cold-shut risk where low"
        if (~ok).any():
            t += f"; {(~ok).sum()} particles without a value (pale)"
        ax.set_title(t)
    extra = plane.describe()
    fig.suptitle(f"{title_prefix(summary)}{what} at t = {s.time:.3g} s"
                 + (f" ({extra})" if extra else ""), fontsize=12)
    out_path = os.path.join(out, stem + ".png")
    fig.savefig(out_path, dpi=args.dpi)
    plt.close(fig)
    return out_path


LINESTYLES = ("-", "--", "-.", ":")
QUANTITY = {"J": "Energy", "kJ": "Energy", "MJ": "Energy", "kg": "Mass",
            "W": "Power", "°C": "Temperature", "K": "Temperature",
            "kg/s": "Mass flow", "m/s": "Speed", "Pa": "Pressure", "s": "Time",
            "m": "Length", "W/m²": "Heat flux", "%": "Share", "bytes": "Memory",
            "count": "Count", "": "Dimensionless"}


def is_count(name):
    low = name.lower()
    return (low.startswith("n_") or "count" in low or low.endswith("particles")
            or low.endswith("steps") or low.endswith("iterations"))


def ledger_balances(header, cols):
    """Derived series for a ledger: total mechanical energy, relative mass
    balance error |injected - inside - removed| / injected."""
    out = []
    energies = [h for h in header if h.endswith("_energy_J")]
    if len(energies) > 1:
        out.append(("total mechanical energy", sum(cols[h] for h in energies), "J"))
    m = {k: next((h for h in header if h.startswith("mass_" + k) and h.endswith("_kg")), None)
         for k in ("injected", "inside", "removed")}
    if m["injected"] and m["inside"]:
        inj = cols[m["injected"]]
        bal = inj - cols[m["inside"]] - (cols[m["removed"]] if m["removed"] else 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = np.where(inj > 0, np.abs(bal) / np.where(inj > 0, inj, 1.0), np.nan)
        out.append(("mass balance error |in - inside - out| / in", rel, ""))
    return out


def plot_grouped(path, out_path, title, skip=(), args=None, derive=None):
    """One panel per unit of the columns of a CSV series (counts apart),
    plus derived series from derive(header, cols) -> [(label, values, unit)]."""
    data = read_csv(path)
    if data is None:
        return None
    header, cols = data
    tc = time_column(header, cols)
    names = [h for h in header if h != tc and h not in skip and np.isfinite(cols[h]).any()]
    if not names:
        return None
    groups = {}
    for h in names:
        unit = label_unit(h)[1]
        if unit == "" and is_count(h):
            unit = "count"
        groups.setdefault(unit, []).append((label_unit(h)[0], cols[h], "-"))
    for label, values, unit in (derive(header, cols) if derive else []):
        if np.isfinite(values).any():
            groups.setdefault(unit, []).append((label, values, "k"))
    for unit in groups:
        groups[unit] = [(lab, v, (LINESTYLES[k % 4] if st == "-" else "-"), st == "k")
                        for k, (lab, v, st) in enumerate(groups[unit])]
    keys = sorted(groups, key=lambda u: (u in ("", "count"), u == "count", u))
    n = len(keys)
    ncol = 2 if n > 1 else 1
    nrow = math.ceil(n / ncol)
    fig = plt.figure(figsize=(6.2 * ncol, 3.6 * nrow + 0.6), constrained_layout=True)
    axes = fig.subplots(nrow, ncol, squeeze=False)
    t = cols[tc]
    for k, unit in enumerate(keys):
        ax = axes[k // ncol][k % ncol]
        for label, values, ls, derived in groups[unit]:
            if derived:
                ax.plot(t, values, label=label, color="k", lw=1.1, ls="-", alpha=0.8)
            else:
                ax.plot(t, values, label=label, ls=ls)
        ax.set_xlabel("Time [s]")
        quantity = QUANTITY.get(unit, "Value")
        if unit == "count":
            ax.set_ylabel("Count")
            ax.set_title("Counts")
            ax.yaxis.set_major_locator(MaxNLocator(integer=True))
            if all(np.nanmax(np.abs(v)) == 0 for _, v, _, _ in groups[unit]):
                ax.set_ylim(-0.05, 1)
        elif unit:
            ax.set_ylabel(f"{quantity} [{unit}]")
            ax.set_title(f"{quantity} [{unit}]")
        else:
            ax.set_ylabel("[-]")
            ax.set_title("Dimensionless")
        y = np.concatenate([v[np.isfinite(v)] for _, v, _, _ in groups[unit]])
        if unit == "" and y.size and (y > 0).all() and y.max() / max(y.min(), 1e-300) > 30:
            ax.set_yscale("log")
        ax.legend(loc="best")
    for k in range(n, nrow * ncol):
        axes[k // ncol][k % ncol].set_visible(False)
    fig.suptitle(title, fontsize=12)
    fig.savefig(out_path, dpi=args.dpi if args else 150)
    plt.close(fig)
    return out_path


def plot_ledger(results, out, summary, args):
    path = os.path.join(results, "ledger.csv")
    if not os.path.exists(path):
        return None
    return plot_grouped(path, os.path.join(out, "ledger.png"),
                        f"{title_prefix(summary)}energy and mass ledger",
                        skip=("fill_fraction",), args=args, derive=ledger_balances)


def plot_fill_fraction(results, out, summary, args):
    fill = fill_history(results)
    if fill is None:
        return None
    t, f, name = fill
    scale = 100.0 if np.nanmax(f) <= 1.0 + 1e-9 else 1.0
    fig, ax = plt.subplots(figsize=(8, 4.8), constrained_layout=True)
    ax.plot(t, scale * f, color="C0")
    ax.fill_between(t, 0, scale * f, color="C0", alpha=0.12)
    ax.set_xlabel("Time [s]")
    ax.set_ylabel("Fill fraction [%]")
    ax.set_ylim(0, 105)
    fmax = np.nanmax(f)
    full = np.nonzero(f >= 0.99 * fmax)[0]
    zoom = ""
    if len(full) and fmax > 0:
        tf = t[full[0]]
        ax.axvline(tf, color="0.4", ls=":", lw=1)
        ax.annotate(f"{scale * fmax:.0f} % at t = {tf:.3g} s", (tf, scale * fmax * 0.5),
                    xytext=(6, 0), textcoords="offset points", color="0.3", fontsize=9)
        # the filling is what matters: do not squeeze it into a long cooling run
        if tf > 0 and np.nanmax(t) > 3 * tf:
            ax.set_xlim(0, 1.6 * tf)
            zoom = f" (first {1.6 * tf:.3g} s of {np.nanmax(t):.3g} s)"
    arrivals = (summary or {}).get("probe_arrival_times_s") or {}
    shown = 0
    for name_p, ta in arrivals.items():
        if ta is None:
            continue
        ax.axvline(ta, color="C3", lw=0.8, alpha=0.6)
        ax.annotate(name_p, (ta, 102), rotation=90, fontsize=7, color="C3",
                    ha="right", va="top")
        shown += 1
    title = f"{title_prefix(summary)}cavity fill fraction{zoom}"
    if shown:
        title += " (red: melt arrival at the probes)"
    ax.set_title(title)
    out_path = os.path.join(out, "fill_fraction.png")
    fig.savefig(out_path, dpi=args.dpi)
    plt.close(fig)
    return out_path


def plot_other_csv(results, out, summary, args):
    # Not time series: maps of places (fill_indicators.png draws the
    # meetings from the particle fields).
    done = {"ledger.csv", "probes.csv", "mould_probes.csv", "fill.csv", "solid_fraction.csv",
            "fill_sequence.csv", "mould_wall_peaks.csv", "front_meetings.csv"}
    made = []
    for name in sorted(os.listdir(results)):
        if not name.endswith(".csv") or name in done:
            continue
        stem = name[:-4]
        p = plot_grouped(os.path.join(results, name), os.path.join(out, stem + ".png"),
                         f"{title_prefix(summary)}{stem.replace('_', ' ')}", args=args)
        if p:
            made.append(p)
    return made


def read_solidification_range(results, args):
    """Liquidus and solidus [°C] from the run's parameters.prm (written by
    `sphcast run`) when solidification was on and the options did not set
    them."""
    path = os.path.join(results, "parameters.prm")
    if not os.path.exists(path) or (args.liquidus is not None and args.solidus is not None):
        return
    section, values = [], {}
    with open(path) as f:
        for line in f:
            words = line.split("#", 1)[0].split()
            if not words:
                continue
            if words[0] == "subsection":
                section.append(" ".join(words[1:]))
            elif words[0] == "end" and section:
                section.pop()
            elif words[0] == "set" and "=" in line:
                key, value = line.split("#", 1)[0][len("set"):].split("=", 1)
                values["/".join(section + [key.strip()])] = value.strip()
    if values.get("Solidification/Enabled", "false").lower() != "true":
        return
    for attr, key in (("liquidus", "Solidification/Liquidus temperature"),
                      ("solidus", "Solidification/Solidus temperature")):
        if getattr(args, attr) is None and key in values:
            try:
                setattr(args, attr, float(values[key]))
            except ValueError:
                pass


def main():
    ap = argparse.ArgumentParser(description="PNG plots of one sphcast run (into RESULTS_DIR/plots/).")
    ap.add_argument("results", help="the run's output folder")
    ap.add_argument("--snapshots", type=int, default=6, help="most panels in the fill sequence (4-6 recommended)")
    ap.add_argument("--dpi", type=int, default=150)
    ap.add_argument("--liquidus", type=float, help="liquidus [°C], drawn on the cooling curves (A356: 613)")
    ap.add_argument("--solidus", type=float, help="solidus [°C], drawn on the cooling curves (A356: 557)")
    args = ap.parse_args()
    results = args.results
    if not os.path.isdir(results):
        sys.exit(f"plot_run.py: no folder '{results}'")
    out = os.path.join(results, "plots")
    os.makedirs(out, exist_ok=True)
    summary = {}
    sp = os.path.join(results, "summary.json")
    if os.path.exists(sp):
        try:
            with open(sp) as f:
                summary = json.load(f)
        except (OSError, ValueError) as e:
            print(f"plot_run.py: ignoring {sp}: {e}", file=sys.stderr)
    read_solidification_range(results, args)
    plt.rcParams.update(STYLE)
    made, failed = [], []
    for fn in (plot_fill_sequence, plot_mould_sequence, plot_cooling_curves, plot_probes, plot_solid_fraction,
               plot_casting_maps, plot_fill_indicators, plot_ledger, plot_fill_fraction, plot_other_csv):
        try:
            r = fn(results, out, summary, args)
        except Exception as e:  # one broken input should not cost the other plots
            failed.append(f"{fn.__name__}: {type(e).__name__}: {e}")
            plt.close("all")
            continue
        for p in (r if isinstance(r, list) else [r]):
            if p:
                made.append(p)
    for p in made:
        print(p)
    for f in failed:
        print(f"plot_run.py: {f}", file=sys.stderr)
    if not made:
        print(f"plot_run.py: nothing to plot in {results}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
