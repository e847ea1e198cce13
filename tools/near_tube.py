#!/usr/bin/env python3
"""The beads beside the tube in a run's particle snapshots: how many, how warm, how fast.

Usage:
    near_tube.py RUN_FOLDER [--centre X Y] [--radius R] [--gap G] [--sector A B]
    near_tube.py SNAPSHOT.vtp [SNAPSHOT.vtp ...] [the same options]

A bead counts when its surface is within G [m] of the tube's circle (default 1e-4 m: a tenth of a
bead, more than the 1.6 um that the mesh's polygon lies inside the circle, so the count does not
hang on which contact the polygon makes) and its angle, clockwise from the top of the tube as the
tube bins (docs/coupling.md), lies in the sector from A to B degrees (default -30 30: the top;
A > B wraps through 0). For every snapshot the beads in the sector give a count, a mean
temperature [K] and a mean speed [m/s]; printed are the means of these over the snapshots that
have beads there (the count over all of them). With the tube's segments (--walls, by default
RUN_FOLDER/walls.csv) also their contacts on the mesh's polygon, as the DEM takes them (Eqs.
16-17): how many touch, the mean contact radius, the contact conduction 2 k a (T_wall - T) and
the particle-tube h it makes over the sector's tube surface (R x angle x d_p) and T_wall - T_bed.

With RUN_FOLDER the snapshots are those of its particles.pvd from the statistics window of
summary.json on (settle_time + tube.statistics_start, in the snapshots' simulated time), a
repeat less than half an interval after the snapshot before it dropped; with .vtp files, those
files. The tube defaults to the paper's cases (cases/paper: centre 0.075
0.08 m, radius 0.02 m). It explains what the tube's particle-tube h sees: beads that rest on
the tube warm towards it and carry less heat away (docs/results.md, the full Case 4). Needs
only numpy (it reads the .vtp with plot_bed.py's reader).
"""

import argparse
import math
import pathlib
import re
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from plot_bed import read_vtp  # noqa: E402
from run_folder import kept_after_repeats, read_summary  # noqa: E402


def fail(message):
    print(f"near_tube.py: {message}", file=sys.stderr)
    sys.exit(2)


def window_snapshots(run, summary):
    """The .vtp files of RUN/particles.pvd from the statistics window's start on (its summary.json
    read as summary)."""
    try:
        series = (run / "particles.pvd").read_text()
    except OSError as e:
        fail(f"cannot read {e.filename}: {e.strerror}")
    tube = summary.get("tube") or {}
    if "statistics_start" not in tube:
        fail(f"{run / 'summary.json'} has no tube.statistics_start (a run without a tube?)")
    start = float(summary.get("settle_time") or 0.0) + float(tube["statistics_start"])
    entries = [(float(t), run / f)
               for t, f in re.findall(r'timestep="([^"]*)"[^>]*file="([^"]*)"', series)
               if float(t) >= start - 1e-9]
    if not entries:
        fail(f"{run / 'particles.pvd'}: no snapshot at or after {start:g} s")
    # A snapshot less than half the usual interval after the one kept before it is a repeat.
    keep, _ = kept_after_repeats([t for t, _ in entries])
    return [entries[i][1] for i in keep]


def tube_segments(path, name):
    """(start points, end points) of the wall `name` in a walls.csv (x0,y0,x1,y1,wall)."""
    try:
        rows = [line.strip().split(",") for line in open(path)][1:]
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    segments = np.array([[float(v) for v in r[:4]] for r in rows if len(r) == 5 and r[4] == name])
    if len(segments) == 0:
        fail(f"{path}: no segment of the wall '{name}'")
    return segments[:, :2], segments[:, 2:]


def distance_to_segments(points, a, b):
    """Each point's distance to the nearest of the segments a-b."""
    ab = b - a
    length2 = np.maximum((ab * ab).sum(axis=1), 1e-300)
    rel = points[:, None, :] - a[None, :, :]
    t = np.clip((rel * ab[None, :, :]).sum(axis=2) / length2[None, :], 0.0, 1.0)
    nearest = a[None, :, :] + t[:, :, None] * ab[None, :, :]
    return np.sqrt(((points[:, None, :] - nearest) ** 2).sum(axis=2)).min(axis=1)


def in_sector(angle, sector):
    low, high = (a % 360.0 for a in sector)
    return (angle >= low) & (angle <= high) if low <= high else (angle >= low) | (angle <= high)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("paths", nargs="+", help="a run folder, or .vtp snapshots")
    parser.add_argument("--centre", type=float, nargs=2, default=[0.075, 0.08], metavar=("X", "Y"))
    parser.add_argument("--radius", type=float, default=0.02)
    parser.add_argument("--gap", type=float, default=1e-4)
    parser.add_argument("--sector", type=float, nargs=2, default=[-30.0, 30.0], metavar=("A", "B"))
    parser.add_argument("--walls", help="walls.csv: the tube's segments, for the contacts "
                        "(default RUN_FOLDER/walls.csv)")
    parser.add_argument("--tube-wall", default="tube", help="the tube's wall in walls.csv")
    parser.add_argument("--wall-temperature", type=float, default=373.0, help="T_wall [K]")
    parser.add_argument("--conductivity", type=float, default=0.77,
                        help="contact.wall_conductivity [W/m/K] (the cases': the beads' 0.77)")
    parser.add_argument("--bed-temperature", type=float,
                        help="T_bed [K] (default summary.json's tube.bed_temperature)")
    args = parser.parse_args()
    if not args.radius > 0:
        fail(f"--radius must be > 0, got {args.radius}")
    if not args.gap >= 0:
        fail(f"--gap must be >= 0, got {args.gap}")

    paths = [pathlib.Path(p) for p in args.paths]
    run = paths[0] if len(paths) == 1 and paths[0].is_dir() else None
    summary = read_summary(run, "near_tube.py") if run else {}
    files = window_snapshots(run, summary) if run else paths
    walls = args.walls or (run / "walls.csv" if run and (run / "walls.csv").exists() else None)
    segments = tube_segments(walls, args.tube_wall) if walls else None
    bed_temperature = args.bed_temperature
    if bed_temperature is None and run:
        bed_temperature = (summary.get("tube") or {}).get("bed_temperature")
    counts, temperatures, speeds = [], [], []
    touching, radii, conduction = [], [], []
    for f in files:
        if not f.is_file():
            fail(f"no snapshot {f}")
        p = read_vtp(f)
        for name in ("Points", "diameter", "temperature", "velocity"):
            if name not in p:
                fail(f"{f}: no '{name}' array")
        dx = p["Points"][:, 0] - args.centre[0]
        dy = p["Points"][:, 1] - args.centre[1]
        gap = np.hypot(dx, dy) - args.radius - 0.5 * p["diameter"]
        angle = np.degrees(np.arctan2(dx, dy)) % 360.0  # clockwise from the top
        near = (gap <= args.gap) & in_sector(angle, args.sector)
        counts.append(int(near.sum()))
        if near.any():
            temperatures.append(float(p["temperature"][near].mean()))
            v = p["velocity"][near]
            speeds.append(float(np.hypot(v[:, 0], v[:, 1]).mean()))
        if segments is not None:
            # Eqs. 16-17 on the mesh's polygon: contact radius a^2 = r^2 - dist^2.
            r = 0.5 * p["diameter"][near]
            dist = distance_to_segments(p["Points"][near, :2], *segments) if near.any() else r
            touch = dist < r
            a = np.sqrt(np.maximum(r[touch] ** 2 - dist[touch] ** 2, 0.0))
            touching.append(int(touch.sum()))
            radii.extend(a.tolist())
            depth = float(p["diameter"][0])
            conduction.append(float((2 * args.conductivity * a *
                                     (args.wall_temperature - p["temperature"][near][touch])).sum()))

    print(f"{len(files)} snapshots; beads within {args.gap:g} m of the tube, "
          f"{args.sector[0]:g} to {args.sector[1]:g} deg:")
    print(f"beads {np.mean(counts):.4g}")
    print(f"temperature {np.mean(temperatures) if temperatures else math.nan:.6g} K")
    print(f"speed {np.mean(speeds) if speeds else math.nan:.4g} m/s")
    if segments is not None:
        print(f"touching the tube's polygon {np.mean(touching):.4g}, contact radius "
              f"{1e6 * np.mean(radii) if radii else math.nan:.4g} um")
        low, high = (a % 360.0 for a in args.sector)
        span = (high - low) % 360.0 or 360.0
        arc = args.radius * math.radians(span) * depth  # the sector's tube surface [m^2]
        heat = np.mean(conduction)
        print(f"contact conduction {heat:.4g} W (Eqs. 16-17)")
        if bed_temperature is not None:
            h = heat / (arc * (args.wall_temperature - bed_temperature))
            print(f"h particle {h:.4g} W/m2/K (T_bed {bed_temperature:.6g} K)")


if __name__ == "__main__":
    main()
