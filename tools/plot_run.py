#!/usr/bin/env python3
"""Pictures of a particle run folder: the bed while it fills, once it has settled, and at the end.

Usage: plot_run.py RUN_FOLDER

Reads RUN_FOLDER/particles.pvd, summary.json and walls.csv (written by `ember run`) and writes
bed_filling.png, bed_settled.png and bed_final.png beside them, through plot_bed.py.
"""

import json
import pathlib
import re
import subprocess
import sys


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    run = pathlib.Path(sys.argv[1])
    pvd = (run / "particles.pvd").read_text()
    entries = [(float(t), f) for t, f in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', pvd)]
    if not entries:
        sys.exit(f"{run}/particles.pvd lists no snapshots")
    summary = json.loads((run / "summary.json").read_text())
    settled = summary.get("settle_time", 0.0)

    def nearest(t):
        return min(entries, key=lambda e: abs(e[0] - t))

    picks = {"bed_final.png": entries[-1]}
    if settled > 0:
        picks["bed_filling.png"] = nearest(0.4 * settled)
        picks["bed_settled.png"] = nearest(settled)
    plot_bed = pathlib.Path(__file__).with_name("plot_bed.py")
    for name, (t, f) in picks.items():
        title = f"{summary['case']}: t = {t:.3f} s"
        subprocess.run([sys.executable, str(plot_bed), str(run / f), "--walls", str(run / "walls.csv"),
                        "-o", str(run / name), "--title", title], check=True)
        print(f"wrote {run / name}")


if __name__ == "__main__":
    main()
