"""What the tools share about a run's output folder: its summary.json, and the rule that drops
repeated rows of a time series (probes.csv rows, particles.pvd snapshots). Needs only numpy.
"""

import json
import sys

import numpy as np


def read_summary(run, tool):
    """RUN/summary.json as a dict; on failure a message naming the file and exit code 2."""
    path = run / "summary.json"
    try:
        return json.loads(path.read_text())
    except OSError as e:
        message = f"cannot read {path}: {e.strerror}"
    except json.JSONDecodeError as e:
        message = f"{path}: not JSON ({e})"
    print(f"{tool}: {message}", file=sys.stderr)
    sys.exit(2)


def kept_after_repeats(times, start_up=False):
    """The indices of a series' times to keep, and whether a start-up row was dropped.

    A time less than half the median spacing after the one kept before it is a repeat (runs
    before session 12 wrote some rows and snapshots twice, one gas step apart). With start_up,
    a second time that close to the first marks the run's start-up row (written one gas step
    after it began, before the schedule's first whole interval): the later one is kept, and
    the drop is not a repeat.
    """
    times = np.asarray(times, dtype=float)
    spacing = float(np.median(np.diff(times))) if len(times) > 1 else 0.0
    keep = [0]
    dropped_start_up = False
    for i in range(1, len(times)):
        if times[i] - times[keep[-1]] >= 0.5 * spacing:
            keep.append(i)
        elif start_up and i == 1:
            keep[0] = 1
            dropped_start_up = True
    return keep, dropped_start_up
