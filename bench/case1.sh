#!/usr/bin/env bash
# case1.sh: Case 1 of the paper (17,100 beads of 1 mm, gas at 1.2 m/s, k-epsilon, energy, the hot
# tube) for a short window from its packed bed, on 1 and 2 threads: simulated seconds per wall
# hour and where the time goes (DEM, locating + void fraction, exchange, gas solver, output).
#
#   bash bench/case1.sh [--window SECONDS] [--threads "1 2"] [--repeat N] [--developed]
#
# --developed: from a developed bed instead of the packed one: Case 1 run 1.5 s from its packed
# bed on two threads (once, some 6 minutes; kept as runs/bench/case1_developed_<key>), and each
# run resumes a copy of its checkpoint for the window. A 20 s run spends nearly all its time in
# a developed bed, where the DEM is cheaper than in the packed start (fewer contacts) and the
# gas is the longer side (docs/results.md, "Cost", session 20). The gas's work varies with the
# bed's state: the first 0.02 s from 1.5 s read some 5% quicker than 0.2 s do (session 24), so
# quote windows of 0.1 s or more, and a full run for the target.
#
# With --repeat N each thread count runs N times, interleaved (1 2 1 2 ...), and the median of
# the simulated seconds per wall hour and of each part's share is printed after the runs.
# The packed bed is made once by cases/paper/case1.yaml itself (`--until 0`: fill and settle on
# the case's own mesh; about two minutes) and kept as runs/bench/case1_case_bed_<key>.h5, the key
# a checksum of case1.yaml and the mesh file, so that a changed case fills a new bed
# (`ember bench dem` and LAMMPS use case1_fill.yaml's bed, on the
# 1.5 mm tube of the DEM benchmarks). Issue 4's target: the full 20 s of Case 1 in an hour (20 simulated
# seconds per wall hour) on this 2-core machine. Needs a build (bash tools/quickstart.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=bench/resume_copy.sh
source bench/resume_copy.sh

window=0.05
threads="1 2"
repeat=1
developed=0
while [ $# -gt 0 ]; do
  case "$1" in
    --window) window="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --repeat) repeat="$2"; shift 2 ;;
    --developed) developed=1; shift ;;
    *) echo "case1.sh: unknown option '$1' (--window, --threads, --repeat, --developed)" >&2; exit 2 ;;
  esac
done
ember=build/ember
[ -x "$ember" ] || { echo "case1.sh: no $ember; run bash tools/quickstart.sh first" >&2; exit 2; }

work=runs/bench
key=$(cat cases/paper/case1.yaml cases/paper/bed_with_tube.geo | md5sum | cut -c1-8)
bed="$work/case1_case_bed_$key.h5"
if [ ! -f "$bed" ]; then
  echo "== filling the Case 1 bed (once): $ember run cases/paper/case1.yaml --until 0"
  OMP_WAIT_POLICY=PASSIVE "$ember" run cases/paper/case1.yaml -o "$work/case1_case_fill" \
    --overwrite --until 0
  cp "$work/case1_case_fill/packed_bed.h5" "$bed"
fi

# Case 1 from the packed bed: the fill and restart blocks of case1.yaml give way to restart.read.
mkdir -p "$work/case1"
cp cases/paper/bed_with_tube.geo "$work/case1/"
case_file="$work/case1/case1_from_bed.yaml"
awk -v bed="$(realpath "$bed")" '
  /^fill:/ || /^restart:/ { skip = 1; next }
  skip && /^[^ #]/ { skip = 0 }
  !skip { print }
  END { print "restart:\n  read: " bed }
' cases/paper/case1.yaml | sed 's/^name: case1$/name: case1_bench/' > "$case_file"

# The developed bed (--developed): 1.5 s of Case 1 from the packed bed, made once.
developed_time=1.5
if [ "$developed" -eq 1 ]; then
  developed_dir="$work/case1_developed_$key"
  if ! ls "$developed_dir"/checkpoint_*.h5 > /dev/null 2>&1; then
    echo "== developing the Case 1 bed (once): $developed_time s of gas from the packed bed"
    set +e
    OMP_WAIT_POLICY=PASSIVE "$ember" run "$case_file" -o "$developed_dir" --overwrite \
      --until "$developed_time" -t 2 > "$work/case1_developed_$key.log" 2>&1
    code=$?
    set -e
    if [ "$code" -ne 4 ]; then
      cat "$work/case1_developed_$key.log" >&2
      echo "case1.sh: developing the bed failed (exit code $code)" >&2
      exit 1
    fi
  fi
  until_time=$(/usr/bin/python3 -c "print($developed_time + $window)")
fi

# OpenMP's waiting: left to the environment. libgomp's default (OMP_WAIT_POLICY unset: spin a
# while, then sleep) is the fastest on a machine whose cores are free; with another job on the
# cores, two spinning threads collapse and OMP_WAIT_POLICY=PASSIVE is the one to use (measured
# in docs/results.md, "Cost"). The machine's load is printed beside the figures.
echo "== OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-(unset)} GOMP_SPINCOUNT=${GOMP_SPINCOUNT:-(unset)}; load average $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
summaries=()
for r in $(seq 1 "$repeat"); do
for t in $threads; do
  out="$work/case1/run_t${t}_r$r"
  set +e
  if [ "$developed" -eq 1 ]; then
    echo "== Case 1 in its developed bed ($developed_time s), $window s of gas on $t thread(s) (run $r of $repeat)"
    copy_for_resume "$developed_dir" "$out"
    "$ember" resume "$out" --until "$until_time" -t "$t" > "$out.log" 2>&1
  else
    echo "== Case 1, $window s of gas on $t thread(s) (run $r of $repeat)"
    "$ember" run "$case_file" -o "$out" --overwrite --until "$window" -t "$t" \
      > "$out.log" 2>&1
  fi
  code=$?
  set -e
  if [ "$code" -ne 0 ] && [ "$code" -ne 4 ]; then
    cat "$out.log" >&2
    echo "case1.sh: the run failed (exit code $code)" >&2
    exit "$code"
  fi
  /usr/bin/python3 - "$out/summary.json" "$t" "$window" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
window = float(sys.argv[3])  # this run's simulated time (a resumed run's run_phase_time is more)
sec = s["seconds"]
# On two or more threads the DEM and the gas run side by side, and the next step's void fraction
# follows the DEM beside the gas (src/coupling/coupled_solver.hpp): each one's own time is
# printed, and the wall time of the pair counts once in the total (`step`, the wall time of the
# steps; older summaries lack it).
pair = sec.get("dem_and_gas", sec["dem"] + sec["gas"])
step = sec.get("step", sec["locate_and_void_fraction"] + sec["exchange"] + pair)
output = sec["tube_statistics_and_gas_output"] + s["particle_output_and_checkpoint_seconds"]
parts = {"exchange (drag, heat; its gas side below)": sec["exchange"],
         "DEM + void fraction, and gas (wall time of the pair)": pair,
         "rest of the steps (the first void fraction)": step - sec["exchange"] - pair,
         "output (tube statistics, gas, particles, checkpoints)": output}
total = sum(parts.values())
print(f"threads {sys.argv[2]}: {window:.4g} s simulated in {total:.1f} s of wall "
      f"time: {s['simulated_seconds_per_wall_hour']:.3g} simulated s per wall hour "
      f"(20 s of Case 1 in {20 / max(s['simulated_seconds_per_wall_hour'], 1e-12):.1f} h)")
for name, v in parts.items():
    print(f"  {name:55s} {v:8.2f} s  {100 * v / total:5.1f}%")
side = "side by side" if pair < 0.99 * (sec["dem"] + sec["gas"]) else "one after the other"
print(f"    {'DEM (contacts, integration), own time':53s} {sec['dem']:8.2f} s")
print(f"    {'locating + void fraction, own time':53s} {sec['locate_and_void_fraction']:8.2f} s")
print(f"    {'gas solver, own time':53s} {sec['gas']:8.2f} s  ({side})")
if "gas_sources" in sec:
    print(f"    {'the gas side of the exchange (smoothing), own time':53s} "
          f"{sec['gas_sources']:8.2f} s  (before the gas, beside the DEM)")
print(f"  gas steps of {s['gas_time_step']:g} s on {s['gas_cells']} cells: "
      f"{1e3 * sec['gas'] / (window / s['gas_time_step']):.2f} ms each; DEM "
      f"{s['particle_steps_per_second']:.3g} particle-steps/s over the run")
PY
  summaries+=("$t:$out/summary.json")
done
done
if [ "$repeat" -gt 1 ]; then
  echo "== medians over $repeat runs"
  /usr/bin/python3 - "$window" "${summaries[@]}" <<'PY'
import json, statistics, sys
window = float(sys.argv[1])
runs = {}
for arg in sys.argv[2:]:
    t, path = arg.split(":", 1)
    runs.setdefault(t, []).append(json.load(open(path)))
for t, ss in runs.items():
    rate = [s["simulated_seconds_per_wall_hour"] for s in ss]
    gas_ms = [1e3 * s["seconds"]["gas"] / (window / s["gas_time_step"]) for s in ss]
    def share(key):
        def wall(s):
            sec = s["seconds"]
            step = sec.get("step", sec["locate_and_void_fraction"] + sec["exchange"] +
                           sec.get("dem_and_gas", sec["dem"] + sec["gas"]))
            return step + sec["tube_statistics_and_gas_output"]
        return statistics.median(100 * s["seconds"][key] / wall(s) for s in ss)
    print(f"threads {t}: median {statistics.median(rate):.3g} simulated s per wall hour "
          f"(runs: {', '.join(f'{v:.3g}' for v in rate)}); gas step median "
          f"{statistics.median(gas_ms):.2f} ms; own time against the wall time: DEM "
          f"{share('dem'):.0f}%, gas {share('gas'):.0f}%, locating + void fraction "
          f"{share('locate_and_void_fraction'):.0f}% (the three side by side on 2+ threads), "
          f"exchange {share('exchange'):.0f}%")
# How much of the cores' worth the threads reach: t threads against t times the one-thread
# rate. At 100% the target of 20 simulated s per wall hour still needs a one-thread rate of 20/t.
if "1" in runs:
    one = statistics.median(s["simulated_seconds_per_wall_hour"] for s in runs["1"])
    for t, ss in runs.items():
        if t == "1":
            continue
        rate = statistics.median(s["simulated_seconds_per_wall_hour"] for s in ss)
        print(f"threads {t}: {100 * rate / (int(t) * one):.0f}% of {t} times the one-thread "
              f"rate; the target of 20 needs a one-thread rate of {20 / int(t):.3g} even at 100% "
              f"(now {one:.3g})")
PY
fi
