#!/usr/bin/env python3
"""Pictures of a run folder: the bed while it fills, once it has settled and at the end; with gas,
the bed with gas velocity arrows and the heat transfer around the tube.

Usage: plot_run.py RUN_FOLDER

Reads RUN_FOLDER/particles.pvd, summary.json and walls.csv (written by `ember run`) and writes
bed_filling.png, bed_settled.png and bed_final.png beside them, through plot_bed.py. When the
folder has gas.pvd, also bed_gas_<time>.png (particles and gas arrows, plot_bed.py --gas) for the
last gas snapshot and for the one nearest the middle of the run phase (a bed more than 4 widths
tall shown up to 2.5 times the height of its particles); when it has probes.csv or
tube_profile.csv, probes.png and tube_profile.png through plot_tube.py.
"""

import pathlib
import re
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import plot_bed  # noqa: E402
import plot_tube  # noqa: E402
from run_folder import read_summary  # noqa: E402


def read_pvd(path):
    """[(time, file relative to the .pvd's folder)] of a .pvd series, in its order."""
    text = pathlib.Path(path).read_text()
    return [(float(t), f) for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text)]


def nearest(entries, t):
    """The (time, file) entry whose time is nearest t."""
    return min(entries, key=lambda e: abs(e[0] - t))


def gas_picks(summary, gas, particles):
    """{picture name: (particles file, gas file, time)}: the last gas snapshot and the one
    nearest the middle of the run phase, each with the particle snapshot nearest its time."""
    last = gas[-1]
    tube = summary.get("tube")
    run_start = summary["time"] - tube["statistics_end"] if tube and "time" in summary \
        else gas[0][0]
    middle = nearest(gas, 0.5 * (run_start + last[0]))
    picks = {}
    for t, f in ([middle] if middle != last else []) + [last]:
        picks[f"bed_gas_{t:.4f}.png"] = (nearest(particles, t)[1], f, t)
    return picks


def bed_view(run, particles_file):
    """[low, high] heights [mm] to show of a bed more than 4 widths tall: from the bottom to 2.5
    times the bed's height (its 99th percentile particle); None (all of it) for a shorter one."""
    walls = plot_bed.read_walls(run / "walls.csv").reshape(-1, 2) * 1e3
    if not len(walls):
        return None
    low, high = walls.min(axis=0), walls.max(axis=0)
    width, height = high - low
    if height <= 4 * width:
        return None
    y = plot_bed.read_vtp(run / particles_file)["Points"][:, 1] * 1e3
    top = low[1] + 2.5 * (float(np.percentile(y, 99)) - low[1]) if len(y) else high[1]
    return [low[1], min(max(top, low[1] + width), high[1])]


def draw(run, name, particles_file, title, gas_file=None):
    """One bed picture through plot_bed.py (in this process: no second matplotlib start-up)."""
    argv = [str(run / particles_file), "--walls", str(run / "walls.csv"), "-o", str(run / name),
            "--title", title]
    if gas_file:
        argv += ["--gas", str(run / gas_file)]
        view = bed_view(run, particles_file)
        if view:
            argv += ["--ylim", str(view[0]), str(view[1])]
    plot_bed.main(argv)
    print(f"wrote {run / name}")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    run = pathlib.Path(sys.argv[1])
    entries = read_pvd(run / "particles.pvd")
    if not entries:
        sys.exit(f"{run}/particles.pvd lists no snapshots")
    summary = read_summary(run, "plot_run.py")
    settled = summary.get("settle_time", 0.0)

    picks = {"bed_final.png": entries[-1]}
    if settled > 0:
        picks["bed_filling.png"] = nearest(entries, 0.4 * settled)
        picks["bed_settled.png"] = nearest(entries, settled)
    for name, (t, f) in picks.items():
        draw(run, name, f, f"{summary['case']}: t = {t:.3f} s")

    gas = read_pvd(run / "gas.pvd") if (run / "gas.pvd").exists() else []
    if gas:
        for name, (particles_file, gas_file, t) in gas_picks(summary, gas, entries).items():
            draw(run, name, particles_file, f"{summary['case']}: t = {t:.3f} s, gas arrows",
                 gas_file)

    if (run / "probes.csv").exists() or (run / "tube_profile.csv").exists():
        for out in plot_tube.plot_tube(run):
            print(f"wrote {out}")


if __name__ == "__main__":
    main()
