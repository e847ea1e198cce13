#!/usr/bin/env python3
"""Pictures of the five-case sweep: tube averages against inlet velocity and particle diameter
(the paper's Figs. 14 and 15).

Usage:
    plot_sweep.py RUN_FOLDER [RUN_FOLDER ...] [-o OUT_FOLDER]
    plot_sweep.py PARENT_FOLDER [-o OUT_FOLDER]    (its sub-folders that hold a summary.json)
    plot_sweep.py SWEEP.csv [RUN_FOLDER ...] -o OUT_FOLDER

A .csv among the inputs is a sweep.csv written earlier: its rows join those of the run folders,
so that a figure can be redrawn with a new run when the earlier runs' folders are gone (a row of
a run that is also named as a folder is replaced by the folder's).

For each run: the tube averages from summary.json ("tube": solids_fraction, h_gas, h_particle,
samples...), the inlet gas velocity and the particle diameter from summary.json when it has them
(inlet_velocity, particle_diameter), else from the resolved case at the top of run.log
(gas.boundaries[type velocity_inlet].velocity, its magnitude, and particles.diameter). A run is
the paper's case N when its case name or folder name says caseN, else when its velocity and
diameter are those of case N (Table 2: 1-3: d 1 mm at 1.2, 1.6, 2.0 m/s; 4: 1.5 mm, 5: 0.5 mm,
both at 1.2 m/s). Writes to OUT_FOLDER (default: the parent of the runs):
  fig14.png  the three averages against inlet velocity, runs with d = 1 mm (cases 1-3);
  fig15.png  the three averages against particle diameter, runs at 1.2 m/s (cases 1, 4, 5);
  sweep.csv  one row per run.
Where a run's summary.json has the standard errors of its averages (batch means, ember from
session 12), the figures draw two standard errors either side and sweep.csv keeps them.
Works with any subset of the cases and says which are missing; runs with no samples in their
averages are listed in sweep.csv but left out of the figures. Needs only numpy and matplotlib.
"""

import argparse
import csv
import json
import math
import os
import pathlib
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PAPER_CASES = {1: (1.2, 1.0e-3), 2: (1.6, 1.0e-3), 3: (2.0, 1.0e-3), 4: (1.2, 1.5e-3),
               5: (1.2, 0.5e-3)}  # case: (inlet velocity [m/s], particle diameter [m])
QUANTITIES = [("solids_fraction", "solids fraction [-]"),
              ("h_gas", "h gas-tube [W/m$^2$/K]"),
              ("h_particle", "h particle-tube [W/m$^2$/K]")]
COLUMNS = ["case", "paper_case", "folder", "inlet_velocity", "particle_diameter", "samples",
           "statistics_start", "statistics_end", "wall_temperature", "bed_temperature",
           "solids_fraction", "h_gas", "h_particle", "blocks", "se_solids_fraction", "se_h_gas",
           "se_h_particle"]
INTEGER_COLUMNS = ("paper_case", "samples", "blocks")


def resolved_case(log_path):
    """Lines of the last resolved case YAML that ember wrote into run.log ([] if none)."""
    try:
        lines = pathlib.Path(log_path).read_text().splitlines()
    except OSError:
        return []
    starts = [i for i, line in enumerate(lines) if line.rstrip().endswith("resolved case:")]
    if not starts:
        return []
    block = []
    for line in lines[starts[-1] + 1:]:
        if re.match(r"\[\d\d:\d\d:\d\d\]", line):  # the next log line ends the YAML
            break
        block.append(line)
    return block


def top_level_block(lines, key):
    """The indented lines under the top-level `key:` of a block-style YAML text."""
    block, inside = [], False
    for line in lines:
        if line and not line[0].isspace():
            inside = line.split(":")[0].strip() == key
        elif inside:
            block.append(line)
    return block


def scalar(text):
    """A YAML scalar or flow sequence of numbers: float, [floats], or the unquoted string."""
    text = text.split(" #")[0].strip()
    if text.startswith("[") and text.endswith("]"):
        return [float(v) for v in text[1:-1].split(",") if v.strip()]
    try:
        return float(text)
    except ValueError:
        return text.strip('"\'')


def list_items(lines, key):
    """The items ({key: value}) of the block sequence under `key:` among lines."""
    items, inside, indent = [], False, None
    for line in lines:
        stripped = line.strip()
        depth = len(line) - len(line.lstrip())
        if stripped.startswith(f"{key}:"):
            inside, indent = True, depth
            continue
        if not inside or not stripped:
            continue
        if depth <= indent and not stripped.startswith("- "):
            break
        if stripped.startswith("- "):
            items.append({})
            stripped = stripped[2:]
        if items and ":" in stripped:
            k, v = stripped.split(":", 1)
            items[-1][k.strip()] = scalar(v)
    return items


def case_parameters(run, summary):
    """(inlet velocity [m/s], particle diameter [m]) of a run; None where not found."""
    velocity = summary.get("inlet_velocity")
    diameter = summary.get("particle_diameter")
    yaml = resolved_case(run / "run.log") if velocity is None or diameter is None else []
    if diameter is None:
        for line in top_level_block(yaml, "particles"):
            if line.strip().startswith("diameter:"):
                diameter = scalar(line.split(":", 1)[1])
    if velocity is None:
        for item in list_items(top_level_block(yaml, "gas"), "boundaries"):
            if item.get("type") == "velocity_inlet" and "velocity" in item:
                velocity = item["velocity"]
                break
    if isinstance(velocity, list):
        velocity = math.hypot(*velocity)
    number = (int, float)
    return (velocity if isinstance(velocity, number) else None,
            diameter if isinstance(diameter, number) else None)


def paper_case(name, folder, velocity, diameter):
    """The paper's case number of a run (by name, else by parameters), or None."""
    for text in (name, folder):
        found = re.search(r"case[ _-]?0*([1-5])(?![0-9])", str(text), re.IGNORECASE)
        if found:
            return int(found.group(1))
    for number, (u, d) in PAPER_CASES.items():
        if velocity is not None and diameter is not None and \
                math.isclose(velocity, u, rel_tol=0.01) and math.isclose(diameter, d, rel_tol=0.01):
            return number
    return None


def read_run(folder):
    """One row of sweep.csv for a run folder, or None (with a message) without a summary."""
    folder = pathlib.Path(folder)
    try:
        summary = json.loads((folder / "summary.json").read_text())
    except (OSError, ValueError) as error:
        print(f"{folder}: no readable summary.json ({error}); left out")
        return None
    tube = summary.get("tube")
    if not tube:
        print(f"{folder}: summary.json has no tube averages (a run without gas?); left out")
        return None
    velocity, diameter = case_parameters(folder, summary)
    name = summary.get("case", folder.name)
    row = {"case": name, "folder": str(folder), "inlet_velocity": velocity,
           "particle_diameter": diameter,
           "paper_case": paper_case(name, folder.name, velocity, diameter)}
    for key in COLUMNS:
        if key in tube:
            row[key] = tube[key]
    # The standard errors by batch means (docs/output.md), where the run has them (null: too
    # few blocks; absent: an ember before session 12).
    for key, _ in QUANTITIES:
        row["se_" + key] = (tube.get("standard_error") or {}).get(key)
    if velocity is None or diameter is None:
        print(f"{folder}: inlet velocity or particle diameter not found in summary.json or "
              f"run.log; left out of the figures")
    return row


def read_table(path):
    """The rows of a sweep.csv written earlier, numbers as numbers (empty cells: None)."""
    rows = []
    with open(path, newline="") as f:
        for record in csv.DictReader(f):
            row = {}
            for key, text in record.items():
                if key not in COLUMNS:
                    continue
                if text is None or text == "":
                    row[key] = None
                elif key in ("case", "folder"):
                    row[key] = text
                else:
                    number = float(text)
                    row[key] = int(number) if key in INTEGER_COLUMNS else number
            rows.append(row)
    print(f"{path}: {len(rows)} earlier runs")
    return rows


def run_folders(paths):
    """The run folders named, or the sub-folders of a single parent folder that hold a run."""
    paths = [pathlib.Path(p) for p in paths]
    if len(paths) == 1 and not (paths[0] / "summary.json").exists():
        children = sorted(p for p in paths[0].iterdir() if (p / "summary.json").exists())
        if not children:
            sys.exit(f"{paths[0]}: no summary.json in it or in its sub-folders")
        return children, paths[0]
    parents = [str(p.resolve().parent) for p in paths]
    return paths, pathlib.Path(os.path.commonpath(parents))


def plottable(row):
    """Whether a row can go into the figures: parameters known and averages sampled."""
    return row["inlet_velocity"] is not None and row["particle_diameter"] is not None and \
        (row.get("samples") or 0) > 0


def draw_figure(rows, x_of, x_label, title, missing, out):
    """Three panels (solids fraction, h gas-tube, h particle-tube) of rows against x_of(row)."""
    rows = sorted(rows, key=x_of)
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    for ax, (key, label) in zip(axes, QUANTITIES):
        xs, ys = [x_of(r) for r in rows], [r[key] for r in rows]
        ax.plot(xs, ys, "o-", color="C0")
        # Two standard errors of the time average either side, for the runs that have them.
        bars = [(x, y, 2 * r["se_" + key]) for x, y, r in zip(xs, ys, rows)
                if r.get("se_" + key) is not None]
        if bars:
            ax.errorbar([b[0] for b in bars], [b[1] for b in bars], yerr=[b[2] for b in bars],
                        fmt="none", ecolor="C0", capsize=3)
        for x, y, r in zip(xs, ys, rows):
            ax.annotate(r["case"], (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
        ax.set_xlabel(x_label)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        if not rows:
            ax.text(0.5, 0.5, "no run", transform=ax.transAxes, ha="center", color="0.5")
    note = f"missing: {', '.join(f'case {n}' for n in missing)}" if missing else "all cases"
    if any(r.get("se_" + key) is not None for r in rows for key, _ in QUANTITIES):
        note += "; bars: 2 standard errors of the time average (batch means)"
    fig.suptitle(f"{title} ({note})")
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)
    print(f"wrote {out}")


def write_table(rows, out):
    """sweep.csv: one row per run, the columns of COLUMNS."""
    with open(out, "w", newline="") as f:
        writer = csv.DictWriter(f, COLUMNS, extrasaction="ignore")
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ("" if row.get(k) is None else row.get(k)) for k in COLUMNS})
    print(f"wrote {out}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", help="run folders, or one folder holding them")
    parser.add_argument("-o", "--output", help="folder for fig14.png, fig15.png and sweep.csv")
    args = parser.parse_args(argv)
    tables = [p for p in args.runs if p.endswith(".csv")]
    earlier = [row for t in tables for row in read_table(t)]
    named = [p for p in args.runs if not p.endswith(".csv")]
    if not named and not args.output:
        sys.exit("plot_sweep.py: with only sweep.csv inputs, -o OUT_FOLDER is needed")
    folders, parent = run_folders(named) if named else ([], None)
    out = pathlib.Path(args.output) if args.output else parent
    out.mkdir(parents=True, exist_ok=True)
    rows = [r for r in (read_run(f) for f in folders) if r is not None]
    from_folders = {r["case"] for r in rows}
    rows = [r for r in earlier if r.get("case") not in from_folders] + rows
    write_table(rows, out / "sweep.csv")
    for r in rows:
        if (r.get("samples") or 0) <= 0:
            print(f"{r['folder']}: no samples in the tube averages yet; left out of the figures")

    good = [r for r in rows if plottable(r)]
    present = {r["paper_case"] for r in good}
    d1 = [r for r in good if math.isclose(r["particle_diameter"], 1.0e-3, rel_tol=0.01)]
    u12 = [r for r in good if math.isclose(r["inlet_velocity"], 1.2, rel_tol=0.01)]
    missing14 = [n for n in (1, 2, 3) if n not in present]
    missing15 = [n for n in (1, 4, 5) if n not in present]
    draw_figure(d1, lambda r: r["inlet_velocity"], "inlet gas velocity [m/s]",
                "Tube averages against inlet velocity, d = 1 mm", missing14, out / "fig14.png")
    draw_figure(u12, lambda r: r["particle_diameter"] * 1e3, "particle diameter [mm]",
                "Tube averages against particle diameter, 1.2 m/s", missing15, out / "fig15.png")
    missing = sorted(set(PAPER_CASES) - present)
    if missing:
        print("missing from the sweep: " + ", ".join(f"case {n}" for n in missing))


if __name__ == "__main__":
    main()
