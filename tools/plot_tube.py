#!/usr/bin/env python3
"""Pictures of the heat transfer around the tube of a coupled run (the paper's Figs. 5 and 6).

Usage: plot_tube.py RUN_FOLDER

Reads RUN_FOLDER/probes.csv (time, bed_temperature, then solids_fraction_A, h_gas_A, h_particle_A
for each probe angle A, then, from session 14 on, the tube averages solids_fraction_tube,
h_gas_tube, h_particle_tube, drawn dashed black) and RUN_FOLDER/tube_profile.csv ('#' comment line, then
angle,solids_fraction,h_gas,h_particle), and summary.json for the statistics window if it is
there; writes beside them:
  probes.png        the three quantities against time at each probe angle, three stacked panels;
                    the statistics window shaded;
  tube_profile.png  the time-averaged profiles around the tube: polar (0 deg at the top of the
                    tube, clockwise, as the paper) above, unrolled against angle below.
Either file is skipped, with a message, when its CSV is missing. Angles are degrees clockwise
from the top of the tube. Needs only numpy and matplotlib (Agg backend: no display).
"""

import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

QUANTITIES = [  # column prefix, axis label
    ("solids_fraction", "solids fraction [-]"),
    ("h_gas", "h gas-tube [W/m$^2$/K]"),
    ("h_particle", "h particle-tube [W/m$^2$/K]"),
]


def read_csv(path):
    """Returns (the '#' comment lines without '#', {column: numpy array}) of a numeric CSV."""
    comments, rows, header = [], [], None
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                comments.append(line.lstrip("#").strip())
            elif header is None:
                header = [name.strip() for name in line.split(",")]
            else:
                rows.append([float(v) for v in line.split(",")])
    if header is None:
        sys.exit(f"{path}: no header line")
    table = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return comments, {name: table[:, i] for i, name in enumerate(header)}


def read_summary(run):
    """summary.json of the run as a dict ({} when it is missing or unreadable)."""
    try:
        return json.loads((run / "summary.json").read_text())
    except (OSError, ValueError):
        return {}


def statistics_window(summary):
    """(start, end) of the time averages in simulated time [s], or None.

    summary.json gives them in run-phase time; the run phase began at time - statistics_end."""
    tube = summary.get("tube")
    if not tube or "time" not in summary:
        return None
    run_start = summary["time"] - tube["statistics_end"]
    start, end = run_start + tube["statistics_start"], summary["time"]
    return (start, end) if end > start else None


def probe_angles(columns):
    """The probe angles [deg] named by the solids_fraction_A columns, in order."""
    prefix = "solids_fraction_"
    return [name[len(prefix):] for name in columns
            if name.startswith(prefix) and name != prefix + "tube"]


def plot_probes(run, summary):
    """probes.png: solids fraction, h gas-tube and h particle-tube against time per angle."""
    _, columns = read_csv(run / "probes.csv")
    angles = probe_angles(columns)
    time = columns["time"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 8.5), sharex=True)
    colours = plt.cm.viridis(np.linspace(0, 0.9, max(len(angles), 1)))
    window = statistics_window(summary)
    for ax, (prefix, label) in zip(axes, QUANTITIES):
        for angle, colour in zip(angles, colours):
            name = f"{prefix}_{angle}"
            if name in columns:
                ax.plot(time, columns[name], color=colour, lw=1.0, label=f"{angle}$^\\circ$")
        if f"{prefix}_tube" in columns:  # the tube average (runs from session 14 on)
            ax.plot(time, columns[f"{prefix}_tube"], color="k", lw=1.2, ls="--", label="tube")
        if window:
            ax.axvspan(*window, color="0.9", zorder=0)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(title="angle", ncol=len(angles) + 1, fontsize=8, loc="upper center",
                   bbox_to_anchor=(0.5, 1.32))
    axes[-1].set_xlabel("t [s]")
    title = f"{summary.get('case', run.name)}: at the probes around the tube"
    if window:
        title += f" (grey: averaged, {window[0]:.4g}-{window[1]:.4g} s)"
    fig.suptitle(title)
    fig.tight_layout()
    out = run / "probes.png"
    fig.savefig(out, dpi=150)
    plt.close(fig)
    return out


def profile_title(run, summary, comments):
    """Title of tube_profile.png: the case and the averaging window."""
    title = f"{summary.get('case', run.name)}: time-averaged around the tube"
    tube = summary.get("tube")
    if tube and tube["samples"] > 0:
        title += (f", run-phase t = {tube['statistics_start']:g}-{tube['statistics_end']:.4g} s "
                  f"({tube['samples']} gas steps)")
    elif tube:
        title += (f": no samples yet (averages from run-phase t = {tube['statistics_start']:g} s,"
                  f" the run reached {tube['statistics_end']:.4g} s)")
    elif comments:
        title += "\n" + comments[0].split(";")[0]
    return title


def plot_profile(run, summary):
    """tube_profile.png: the three time-averaged profiles, polar above and unrolled below."""
    comments, columns = read_csv(run / "tube_profile.csv")
    angle = columns["angle"]
    order = np.argsort(angle)
    fig = plt.figure(figsize=(13, 8.5))
    for i, (name, label) in enumerate(QUANTITIES):
        values = columns[name][order]
        polar = fig.add_subplot(2, 3, i + 1, projection="polar")
        polar.set_theta_zero_location("N")  # 0 deg at the top of the tube
        polar.set_theta_direction(-1)  # clockwise
        closed = np.radians(np.append(angle[order], angle[order][0] + 360.0))
        polar.plot(closed, np.append(values, values[0]), "o-", ms=3, color=f"C{i}")
        top = float(values.max())
        polar.set_ylim(0, 1.1 * top if top > 0 else 1.0)
        polar.set_title(label, pad=14)
        flat = fig.add_subplot(2, 3, i + 4)
        flat.plot(angle[order], values, "o-", ms=3, color=f"C{i}")
        flat.set_xlim(0, 360)
        flat.set_xticks(range(0, 361, 45))
        flat.set_xlabel("angle from the top, clockwise [deg]")
        flat.set_ylabel(label)
        flat.set_ylim(bottom=0)
        flat.grid(alpha=0.3)
    fig.suptitle(profile_title(run, summary, comments))
    fig.tight_layout()
    out = run / "tube_profile.png"
    fig.savefig(out, dpi=150)
    plt.close(fig)
    return out


def plot_tube(run):
    """Writes probes.png and tube_profile.png of the run folder; returns the files written."""
    run = pathlib.Path(run)
    summary = read_summary(run)
    written = []
    for csv_name, plot in (("probes.csv", plot_probes), ("tube_profile.csv", plot_profile)):
        if (run / csv_name).exists():
            written.append(plot(run, summary))
        else:
            print(f"{run / csv_name}: not there, no picture of it")
    return written


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    for out in plot_tube(sys.argv[1]):
        print(f"wrote {out}")


if __name__ == "__main__":
    main()
