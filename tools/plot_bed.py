#!/usr/bin/env python3
"""Picture of the bed: particles as circles to scale, coloured by a field, and the walls.

Usage:
    plot_bed.py PARTICLES.vtp [--walls walls.csv] -o bed.png [--title T] [--field temperature]

Reads the .vtp that ember writes (VTK XML PolyData, raw appended binary, UInt64 headers) with
numpy alone, and the walls CSV (x0,y0,x1,y1,wall). Lengths are drawn in mm. Needs only numpy and
matplotlib (Agg backend: no display).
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

    # Extent of everything drawn, with a margin: EllipseCollection does not autoscale.
    points = [xy - diameter[:, None] / 2, xy + diameter[:, None] / 2, walls.reshape(-1, 2)]
    points = np.concatenate([p for p in points if len(p)]) if any(len(p) for p in points) \
        else np.array([[0.0, 0.0], [1.0, 1.0]])
    low, high = points.min(axis=0), points.max(axis=0)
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

    ax.set_xlim(low[0] - margin, high[0] + margin)
    ax.set_ylim(low[1] - margin, high[1] + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    title = args.title
    if title is None and "TimeValue" in arrays:
        title = f"t = {float(arrays['TimeValue'][0]):.4g} s, {len(diameter)} particles"
    if title:
        ax.set_title(title)
    units = {"temperature": "K", "diameter": "m", "velocity": "m/s", "angular_velocity": "rad/s"}
    label = args.field + (f" [{units[args.field]}]" if args.field in units else "")
    fig.colorbar(circles, ax=ax, label=label, shrink=0.8)
    fig.savefig(args.output, dpi=args.dpi, bbox_inches="tight")
    plt.close(fig)


if __name__ == "__main__":
    main()
