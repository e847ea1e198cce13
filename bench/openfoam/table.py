#!/usr/bin/python3
"""The table of bench/openfoam_cfd.sh: ms per time step of pimpleFoam (from the ExecutionTime
lines of its logs, warm-up steps left out) and of `ember bench cfd`, and their ratio.

  table.py EMBER_LOG WORK_DIR WARMUP STEPS REPEATS THREADS...
"""
import pathlib
import re
import statistics
import sys


def ember_rows(log):
    rows = {}
    for line in pathlib.Path(log).read_text().splitlines():
        m = re.match(r"ember-bench cfd threads=(\d+) ms_per_step=(\S+) .*cells=(\d+)", line)
        if m:
            rows[int(m.group(1))] = (float(m.group(2)), int(m.group(3)))
    return rows


def foam_run(log, warmup, steps, repeats):
    """Median ms per step over the timed blocks, linear iterations per step, last continuity."""
    text = pathlib.Path(log).read_text()
    times = [float(t) for t in re.findall(r"^ExecutionTime = (\S+) s", text, re.M)]
    if len(times) < warmup + repeats * steps:
        return None
    blocks = []
    for r in range(repeats):
        start = times[warmup + r * steps - 1] if warmup + r * steps > 0 else 0.0
        end = times[warmup + (r + 1) * steps - 1]
        blocks.append(1e3 * (end - start) / steps)
    # Linear-solver iterations per step over the timed steps (the log's step blocks).
    chunks = re.split(r"^Time = ", text, flags=re.M)[1:]
    timed = chunks[warmup:warmup + repeats * steps]
    iterations = {}
    for chunk in timed:
        for eq, n in re.findall(r"Solving for (\w+),.*No Iterations (\d+)", chunk):
            iterations[eq] = iterations.get(eq, 0) + int(n)
    per_step = {eq: n / len(timed) for eq, n in iterations.items()}
    continuity = re.findall(r"sum local = (\S+),", text)
    return statistics.median(blocks), per_step, float(continuity[-1]) if continuity else float("nan")


def main():
    ember_log, work = sys.argv[1], pathlib.Path(sys.argv[2])
    warmup, steps, repeats = (int(v) for v in sys.argv[3:6])
    threads = [int(t) for t in sys.argv[6:]]
    ember = ember_rows(ember_log)
    print(f"CFD benchmark, bed-with-tube mesh, dt 5e-5 s, {steps} timed steps x {repeats} "
          f"after {warmup} warm-up steps, median; ratio = ember / OpenFOAM (below 0.5 meets the "
          "target)")
    print(f"{'cores':>5} {'ember ms/step':>14} {'OF tuned':>10} {'OF shipped':>11} "
          f"{'ratio tuned':>12} {'ratio shipped':>14}")
    details = []
    for n in threads:
        e = ember.get(n, (float("nan"), 0))[0]
        of = {}
        for label in ("tuned", "untuned"):
            log = work / f"pimpleFoam_{label}_np{n}.log"
            of[label] = foam_run(log, warmup, steps, repeats) if log.exists() else None
        t = of["tuned"][0] if of["tuned"] else float("nan")
        u = of["untuned"][0] if of["untuned"] else float("nan")
        print(f"{n:>5} {e:>14.3f} {t:>10.3f} {u:>11.3f} {e / t:>12.3f} {e / u:>14.3f}")
        if of["tuned"]:
            its = ", ".join(f"{eq} {v:.1f}" for eq, v in sorted(of["tuned"][1].items()))
            details.append(f"OpenFOAM {n} core(s), tuned: iterations per step: {its}; "
                           f"continuity (sum local, last) {of['tuned'][2]:.2e}")
    cells = next(iter(ember.values()))[1] if ember else 0
    for n in threads:
        if n in ember:
            print(f"ember {n} thread(s): {1e6 * ember[n][0] / cells:.0f} ns per cell-step "
                  f"({cells} cells)")
    for d in details:
        print(d)


if __name__ == "__main__":
    main()
