#!/usr/bin/env python3
"""Picture of the bed: particles as circles to scale, coloured by a field, and the walls.

Usage:
    plot_bed.py PARTICLES.vtp [--walls walls.csv] -o bed.png [--title T] [--field temperature]
                [--ylim LOW_MM HIGH_MM]
                [--gas GAS.vtu [--arrow-spacing MM] [--arrow-scale MM_PER_M_S]]

Reads the .vtp that ember writes (VTK XML PolyData, raw appended binary, UInt64 headers) with
numpy alone, and the walls CSV (x0,y0,x1,y1,wall). With --gas, also the gas .vtu of the same time
(UnstructuredGrid, cell fields u_x and u_y): gas velocity arrows on a regular grid, each the
velocity of the cell that holds the grid point, with a key. Lengths are drawn in mm. Needs only
numpy and matplotlib (Agg backend: no display).
"""

import argparse
import csv
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402
from matplotlib.tri import Triangulation  # noqa: E402

VTK_TYPES = {
    "Float32": "f4", "Float64": "f8",
    "Int8": "i1", "Int16": "i2", "Int32": "i4", "Int64": "i8",
    "UInt8": "u1", "UInt16": "u2", "UInt32": "u4", "UInt64": "u8",
}
APPENDED = b'<AppendedData encoding="raw">'


def read_vtp(path):
    """Returns {array name: numpy array of shape (n, components) or (n,)} of a raw-appended .vtp."""
    with open(path, "rb") as f:
        data = f.read()
    start = data.find(APPENDED)
    if start < 0:
        sys.exit(f"{path}: no raw <AppendedData> block (not a .vtp written by ember?)")
    header = data[:start].decode("utf-8")
    base = data.index(b"_", start + len(APPENDED)) + 1  # offsets count from after '_'

    root = re.search(r"<VTKFile([^>]*)>", header)
    attributes = dict(re.findall(r'(\w+)="([^"]*)"', root.group(1))) if root else {}
    endian = "<" if attributes.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
    size_type = np.dtype(endian + VTK_TYPES[attributes.get("header_type", "UInt32")])

    arrays = {}
    for tag in re.findall(r"<DataArray([^>]*)/?>", header):
        a = dict(re.findall(r'(\w+)="([^"]*)"', tag))
        if a.get("format") != "appended":
            continue
        at = base + int(a["offset"])
        nbytes = int(np.frombuffer(data, size_type, 1, at)[0])
        dtype = np.dtype(endian + VTK_TYPES[a["type"]])
        values = np.frombuffer(data, dtype, nbytes // dtype.itemsize, at + size_type.itemsize)
        components = int(a.get("NumberOfComponents", "1"))
        arrays[a["Name"]] = values.reshape(-1, components) if components > 1 else values
    return arrays


def read_walls(path):
    """Returns an (n, 2, 2) array of segment end points [m]."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return np.zeros((0, 2, 2))
    return np.array([[[float(r["x0"]), float(r["y0"])], [float(r["x1"]), float(r["y1"])]]
                     for r in rows])


def fan_triangles(connectivity, offsets):
    """Splits each cell (a convex polygon: its points in order) into a fan of triangles.

    Returns (triangles as an (m, 3) array of point indices, the cell of each triangle)."""
    starts = np.concatenate([[0], offsets[:-1]])
    sizes = offsets - starts
    triangles, owners = [], []
    for k in np.unique(sizes):
        if k < 3:
            continue
        cells = np.nonzero(sizes == k)[0]
        corners = connectivity[starts[cells][:, None] + np.arange(k)]
        for i in range(1, k - 1):
            triangles.append(corners[:, [0, i, i + 1]])
            owners.append(cells)
    if not triangles:
        return np.zeros((0, 3), dtype=int), np.zeros(0, dtype=int)
    return np.concatenate(triangles), np.concatenate(owners)


def cells_holding(gas, xy):
    """Index of the gas cell that holds each point of xy (n, 2) [m]; -1 outside the mesh.

    Exact through matplotlib's triangle finder; should the mesh not make a valid triangulation
    for it, the nearest cell centre within a cell size instead."""
    points = gas["Points"][:, :2]
    connectivity = gas["connectivity"].astype(np.int64)
    offsets = gas["offsets"].astype(np.int64)
    triangles, owners = fan_triangles(connectivity, offsets)
    try:
        finder = Triangulation(points[:, 0], points[:, 1], triangles).get_trifinder()
        found = finder(xy[:, 0], xy[:, 1])
        return np.where(found >= 0, owners[np.maximum(found, 0)], -1)
    except (RuntimeError, ValueError):
        pass
    starts = np.concatenate([[0], offsets[:-1]])
    sums = np.add.reduceat(points[connectivity], starts, axis=0)
    centres = sums / (offsets - starts)[:, None]
    reach = np.sqrt(np.ptp(points, axis=0).prod() / len(offsets))  # a mean cell size
    cells = np.full(len(xy), -1)
    for at in range(0, len(xy), 512):  # in blocks: a (512, cells) distance table at a time
        d2 = ((xy[at:at + 512, None, :] - centres[None, :, :]) ** 2).sum(axis=2)
        nearest = d2.argmin(axis=1)
        close = d2[np.arange(len(nearest)), nearest] <= reach ** 2
        cells[at:at + 512] = np.where(close, nearest, -1)
    return cells


def gas_arrows(gas, spacing):
    """Grid points every `spacing` [m] over the mesh and the gas velocity there.

    Returns (xy (n, 2) [m], velocity (n, 2) [m/s]) for the grid points inside the mesh."""
    points = gas["Points"][:, :2]
    low, high = points.min(axis=0), points.max(axis=0)
    axes = [np.arange(lo + 0.5 * spacing, hi, spacing) for lo, hi in zip(low, high)]
    gx, gy = np.meshgrid(*axes)
    xy = np.column_stack([gx.ravel(), gy.ravel()])
    cells = cells_holding(gas, xy)
    inside = cells >= 0
    velocity = np.column_stack([gas["u_x"], gas["u_y"]])[cells[inside]]
    return xy[inside], velocity


def round_speed(speed):
    """The largest of 1, 2, 5 x 10^k that is at most `speed` (1 for no speed): the key's arrow."""
    if not np.isfinite(speed) or speed <= 0:
        return 1.0
    decade = 10.0 ** np.floor(np.log10(speed))
    return max(m * decade for m in (1.0, 2.0, 5.0) if m * decade <= speed * (1 + 1e-9))


def read_gas(path):
    """The arrays of a gas .vtu written by ember; exits with a message when it lacks some."""
    gas = read_vtp(path)
    for name in ("u_x", "u_y", "Points", "connectivity", "offsets"):
        if name not in gas:
            sys.exit(f"{path}: no array '{name}' (not a gas .vtu written by ember?)")
    return gas


def draw_gas(ax, gas, spacing_mm, scale_mm):
    """Draws the gas velocity arrows on ax (mm), with a key; returns the gas time or None."""
    mm = 1e3
    if spacing_mm is None:  # 4 mm, or 30 arrows across a wider bed
        spacing_mm = max(4.0, np.ptp(gas["Points"][:, 0]) * mm / 30)
    xy, velocity = gas_arrows(gas, spacing_mm / mm)
    speed = np.hypot(velocity[:, 0], velocity[:, 1])
    fast = float(np.percentile(speed, 99)) if len(speed) else 1.0
    if scale_mm is None:  # the fastest arrows (99th percentile) one grid spacing long
        scale_mm = spacing_mm / (fast if fast > 0 else 1.0)
    arrows = ax.quiver(xy[:, 0] * mm, xy[:, 1] * mm, velocity[:, 0], velocity[:, 1],
                       angles="xy", scale_units="xy", scale=1.0 / scale_mm, color="black",
                       units="xy", width=0.06 * spacing_mm, headwidth=3.5, headlength=4.0,
                       headaxislength=3.5, zorder=3)
    key = round_speed(fast)
    label = ax.quiverkey(arrows, 0.12, 0.975, key, f"gas {key:g} m/s", labelpos="E",
                         coordinates="axes", fontproperties={"size": 8}, zorder=5)
    label.text.set_bbox(dict(facecolor="white", edgecolor="none", alpha=0.8, pad=1.5))
    return float(gas["TimeValue"][0]) if "TimeValue" in gas else None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("particles", help="particles .vtp written by ember")
    parser.add_argument("--walls", help="wall segments CSV (x0,y0,x1,y1,wall)")
    parser.add_argument("-o", "--output", default="bed.png", help="picture to write (PNG)")
    parser.add_argument("--title", help="title over the picture")
    parser.add_argument("--field", default="temperature",
                        help="point array to colour by (vectors: their magnitude)")
    parser.add_argument("--cmap", default="coolwarm", help="matplotlib colour map")
    parser.add_argument("--vmin", type=float, help="low end of the colour scale")
    parser.add_argument("--vmax", type=float, help="high end of the colour scale")
    parser.add_argument("--dpi", type=int, default=200)
    parser.add_argument("--ylim", type=float, nargs=2, metavar=("LOW", "HIGH"),
                        help="show only this range of heights [mm] (default: everything)")
    parser.add_argument("--gas", help="gas .vtu written by ember: velocity arrows over the bed")
    parser.add_argument("--arrow-spacing", type=float,
                        help="distance between gas arrows [mm] (default 4, or a thirtieth of "
                             "a bed wider than 120 mm)")
    parser.add_argument("--arrow-scale", type=float,
                        help="arrow length per gas speed [mm per m/s] (default: the 99th "
                             "percentile speed one spacing long)")
    args = parser.parse_args(argv)

    arrays = read_vtp(args.particles)
    if args.field not in arrays:
        names = ", ".join(sorted(k for k in arrays if k not in ("Points", "connectivity",
                                                                "offsets", "TimeValue")))
        sys.exit(f"{args.particles}: no array '{args.field}' (arrays: {names})")
    mm = 1e3
    xy = arrays["Points"][:, :2] * mm
    diameter = arrays["diameter"] * mm
    field = arrays[args.field]
    if field.ndim > 1:
        field = np.linalg.norm(field, axis=1)
    walls = read_walls(args.walls) * mm if args.walls else np.zeros((0, 2, 2))

    gas = read_gas(args.gas) if args.gas else None
    gas_points = gas["Points"][:, :2] * mm if gas is not None else np.zeros((0, 2))

    # Extent of everything drawn, with a margin: EllipseCollection does not autoscale.
    points = [xy - diameter[:, None] / 2, xy + diameter[:, None] / 2, walls.reshape(-1, 2),
              gas_points]
    points = np.concatenate([p for p in points if len(p)]) if any(len(p) for p in points) \
        else np.array([[0.0, 0.0], [1.0, 1.0]])
    low, high = points.min(axis=0), points.max(axis=0)
    if args.ylim:
        low[1], high[1] = sorted(args.ylim)
    margin = 0.02 * max(high - low) + 1e-9
    width, height = high - low + 2 * margin
    aspect = height / width
    fig_width = 6.0 if aspect > 1 else 9.0
    fig, ax = plt.subplots(figsize=(fig_width, min(max(fig_width * aspect, 3.0), 14.0)))

    # Circles in data units (units="xy"): to scale whatever the zoom, and fast for 1e5 particles.
    style = dict(units="xy", offsets=xy, cmap=args.cmap, linewidths=0)
    try:
        circles = EllipseCollection(diameter, diameter, np.zeros_like(diameter),
                                    offset_transform=ax.transData, **style)
    except TypeError:  # matplotlib before 3.6 calls it transOffset
        circles = EllipseCollection(diameter, diameter, np.zeros_like(diameter),
                                    transOffset=ax.transData, **style)
    circles.set_array(np.asarray(field, dtype=float))
    circles.set_clim(args.vmin, args.vmax)
    ax.add_collection(circles)
    if len(walls):
        ax.add_collection(LineCollection(walls, colors="black", linewidths=1.0))

    gas_time = draw_gas(ax, gas, args.arrow_spacing, args.arrow_scale) if gas is not None else None

    ax.set_xlim(low[0] - margin, high[0] + margin)
    ax.set_ylim(low[1] - margin, high[1] + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    title = args.title
    if title is None and "TimeValue" in arrays:
        title = f"t = {float(arrays['TimeValue'][0]):.4g} s, {len(diameter)} particles"
        if gas_time is not None and abs(gas_time - float(arrays["TimeValue"][0])) > 1e-9:
            title += f" (gas at t = {gas_time:.4g} s)"
    if title:
        ax.set_title(title)
    units = {"temperature": "K", "diameter": "m", "velocity": "m/s", "angular_velocity": "rad/s"}
    label = args.field + (f" [{units[args.field]}]" if args.field in units else "")
    fig.colorbar(circles, ax=ax, label=label, shrink=0.8)
    fig.savefig(args.output, dpi=args.dpi, bbox_inches="tight")
    plt.close(fig)


if __name__ == "__main__":
    main()
