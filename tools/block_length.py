#!/usr/bin/env python3
"""The standard error of the tube's time averages against the block length of batch means, from
a run's probe series: the check behind `tube.block_time` (docs/output.md).

Usage:
    block_length.py RUN_FOLDER [--start T] [--end T] [--blocks B [B ...]] [--csv OUT.csv]

Reads RUN_FOLDER/probes.csv (the series at the probe angles) and RUN_FOLDER/summary.json. The
series' time is the simulated time, fill and settling included; the window is in the gas's
time (the run phase, as `tube.statistics_start`): by default the run's statistics window from
summary.json (tube.statistics_start to tube.statistics_end), shifted by its settle_time.

For every probe column (solids fraction, h gas, h particle at each angle, and their tube averages,
the *_tube columns, in runs from session 14 on) and every block
length B [s] (default 0.05 0.1 0.25 0.5 1 2): the series over the window cut into whole blocks
of B, and the standard error of its mean, s_blocks / sqrt(n_blocks) (Flyvbjerg & Petersen 1989;
empty below two blocks). Blocks shorter than the series' correlation time give too small an
error; the error grows with B and levels off once a block outlasts it: a block length from the
level part is one that `tube.block_time` can take.

Rows one probe interval apart are the series; a row less than half an interval after the row
kept before it is a repeat and is dropped (runs before session 12 wrote some rows twice, one gas
step apart). The run's first row, one gas step after it began, is usually less than an interval
before the schedule's first whole interval: it is dropped without counting as a repeat. Needs
only numpy.
"""

import argparse
import csv
import math
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from run_folder import kept_after_repeats, read_summary  # noqa: E402

DEFAULT_BLOCKS = [0.05, 0.1, 0.25, 0.5, 1.0, 2.0]
PREFIXES = ("solids_fraction_", "h_gas_", "h_particle_")


def fail(message):
    print(f"block_length.py: {message}", file=sys.stderr)
    sys.exit(2)


def read_series(path):
    """The header's names and the rows of probes.csv, repeats dropped."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        fail(f"cannot read {path}: {e.strerror}")
    if len(rows) < 3:
        fail(f"{path}: fewer than two rows of data")
    names = rows[0]
    if not names or names[0] != "time":
        fail(f"{path}: the first column is '{names[0] if names else ''}', not 'time'")
    try:
        data = np.array([[float(v) for v in r] for r in rows[1:] if r], dtype=float)
    except ValueError as e:
        fail(f"{path}: {e}")
    if data.shape[1] != len(names):
        fail(f"{path}: {data.shape[1]} values a row against {len(names)} names")
    if not np.median(np.diff(data[:, 0])) > 0:
        fail(f"{path}: the time column does not increase")
    keep, start_up = kept_after_repeats(data[:, 0], start_up=True)
    return names, data[keep], len(data) - len(keep) - int(start_up)


def standard_error(series, samples_per_block):
    """Batch-means standard error of the series' mean (nan below two whole blocks)."""
    blocks = len(series) // samples_per_block
    if blocks < 2:
        return math.nan
    means = series[: blocks * samples_per_block].reshape(blocks, samples_per_block).mean(axis=1)
    return means.std(ddof=1) / math.sqrt(blocks)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run", help="a run's output folder (probes.csv, summary.json)")
    parser.add_argument("--start", type=float, help="window start, gas time [s]")
    parser.add_argument("--end", type=float, help="window end, gas time [s]")
    parser.add_argument("--blocks", type=float, nargs="+", default=DEFAULT_BLOCKS,
                        help="block lengths [s]")
    parser.add_argument("--csv", help="also write the table to this CSV file")
    args = parser.parse_args()
    if any(not b > 0 for b in args.blocks):
        fail(f"--blocks: every block length must be > 0, got {args.blocks}")

    run = pathlib.Path(args.run)
    summary = read_summary(run, "block_length.py")
    tube = summary.get("tube") or {}
    settle = float(summary.get("settle_time") or 0.0)
    start = args.start if args.start is not None else tube.get("statistics_start")
    end = args.end if args.end is not None else tube.get("statistics_end")
    if start is None:
        fail(f"{run / 'summary.json'} has no tube.statistics_start: give --start")

    names, data, repeats = read_series(run / "probes.csv")
    gas_time = data[:, 0] - settle
    end = gas_time[-1] if end is None else end
    # Half an interval of slack at both ends: a row written at the start or the end counts.
    spacing = float(np.median(np.diff(gas_time)))
    window = (gas_time >= start - 0.5 * spacing) & (gas_time <= end + 0.5 * spacing)
    rows = int(window.sum())
    if rows < 2:
        fail(f"{run / 'probes.csv'}: {rows} rows in the window {start}-{end} s of gas time")
    columns = [i for i, n in enumerate(names) if n.startswith(PREFIXES)]
    if not columns:
        fail(f"{run / 'probes.csv'}: no column named {', '.join(p + '*' for p in PREFIXES)}")

    print(f"{run}: {rows} rows every {spacing:.4g} s over {start:g}-{end:g} s of gas"
          f"{f' ({repeats} repeated rows dropped)' if repeats else ''}")
    print("standard error of the mean, blocks of [s]:")
    print("column".ljust(24) + "".join(f"{b:>11g}" for b in args.blocks) + "        mean")
    table = []
    for i in columns:
        series = data[window, i]
        errors = [standard_error(series, max(1, int(round(b / spacing)))) for b in args.blocks]
        table.append((names[i], errors, float(series.mean())))
        print(names[i].ljust(24) + "".join(f"{e:11.4g}" for e in errors) +
              f"  {series.mean():10.5g}")
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["column", "mean"] + [f"se_block_{b:g}" for b in args.blocks])
            for name, errors, mean in table:
                w.writerow([name, f"{mean:.10g}"] +
                           ["" if math.isnan(e) else f"{e:.6g}" for e in errors])


if __name__ == "__main__":
    main()
