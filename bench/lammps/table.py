#!/usr/bin/python3
"""Print the ember / LAMMPS table of bench/lammps_dem.sh.

Usage: table.py EMBER_LOG LAMMPS_LOG_DIR STEPS THREAD...

EMBER_LOG is the output of `ember bench dem`; LAMMPS_LOG_DIR holds {rest,agitated}_np{T}.log from
bench/lammps/dem.in (one untimed run, then the timed runs). LAMMPS's rate is
particles * steps / "Loop time", the median over the timed runs.
"""

import re
import statistics
import sys

LOOP = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")
BUILDS = re.compile(r"^Neighbor list builds = (\d+)")
DANGEROUS = re.compile(r"^Dangerous builds = (\d+)")
CPU = re.compile(r"^(\S+)% CPU use with")


def lammps(path):
    """(rate, contacts per particle, steps per rebuild, CPU use %) over the timed runs of a log.

    CPU use is LAMMPS's CPU time / wall time per rank: well below 100 means the ranks shared
    the cores with something else and the timing is not to be trusted."""
    runs = []
    cpu = []          # (loop time, steps, atoms, builds, last c_cavg)
    header = None
    last_row = None
    pending = None
    with open(path) as f:
        for line in f:
            words = line.split()
            if words[:2] == ["Step", "Time"]:
                header = words
                continue
            if header and len(words) == len(header):
                try:
                    last_row = dict(zip(header, map(float, words)))
                    continue
                except ValueError:
                    pass
            m = LOOP.match(line)
            if m:
                pending = [float(m[1]), int(m[3]), int(m[4]), None, last_row["c_cavg"]]
                header = None
                continue
            m = CPU.match(line)
            if m:
                cpu.append(float(m[1]))
                continue
            m = BUILDS.match(line)
            if m and pending is not None:
                pending[3] = int(m[1])
                runs.append(pending)
                pending = None
                continue
            m = DANGEROUS.match(line)
            if m and int(m[1]) != 0:
                print(f"warning: {path}: {m[1]} dangerous neighbour-list builds", file=sys.stderr)
    timed = runs[1:]  # the first run is the untimed start (ember's advance(100))
    if not timed:
        sys.exit(f"table.py: no timed runs in {path}")
    rate = statistics.median(atoms * steps / t for t, steps, atoms, _, _ in timed)
    contacts = statistics.mean(c for *_, c in timed) / 2.0  # contact/atom counts each pair twice
    builds = sum(r[3] for r in timed)
    per_rebuild = sum(r[1] for r in timed) / builds if builds else float("inf")
    return rate, contacts, per_rebuild, statistics.median(cpu[1:len(runs)])


def ember(path):
    """{(state, threads): (rate, contacts per particle, steps per rebuild)}, rolling=off rows."""
    rows = {}
    with open(path) as f:
        for line in f:
            w = line.split()
            if len(w) == 6 and w[0] in ("rest", "agitated") and w[1] == "off":
                rows[(w[0], int(w[2]))] = (float(w[3]), float(w[4]), float(w[5]))
    return rows


def main():
    ember_log, lammps_dir, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
    threads = [int(t) for t in sys.argv[4:]]
    e = ember(ember_log)
    print(f"DEM benchmark, Case 1 bed, {steps} timed steps, median of the repeats; "
          f"rolling friction off; ratio = ember / LAMMPS")
    print(f"{'state':>9} {'threads':>7} {'ember p-steps/s':>16} {'LAMMPS p-steps/s':>17} "
          f"{'ratio':>6} {'contacts/p e|L':>15} {'steps/rebuild e|L':>18} {'LAMMPS cpu%':>11}")
    for state in ("rest", "agitated"):
        for t in threads:
            er, ec, eb = e[(state, t)]
            lr, lc, lb, lcpu = lammps(f"{lammps_dir}/{state}_np{t}.log")
            print(f"{state:>9} {t:>7} {er:>16.4g} {lr:>17.4g} {er / lr:>6.2f} "
                  f"{ec:>7.3f}|{lc:<7.3f} {eb:>9.1f}|{lb:<8.1f} {lcpu:>11.1f}")
            if lcpu < 90:
                print(f"warning: LAMMPS {state} on {t}: {lcpu:.0f}% CPU use per rank; the machine "
                      "was busy", file=sys.stderr)
            print(f"ember-vs-lammps dem state={state} threads={t} ember_particle_steps_per_s={er:.6g} "
                  f"lammps_particle_steps_per_s={lr:.6g} ratio={er / lr:.4g}")


if __name__ == "__main__":
    main()
