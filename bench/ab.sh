#!/usr/bin/env bash
# ab.sh: two ember binaries on the same coupled case, in turns (A B A B ...), from the same bed:
# each part's own time per round, the medians, B against A, and whether the two give the same
# bits (the last rows of probes.csv). The way every speed change in docs/results.md ("Cost")
# was measured: this machine's speed swings by 20-30% within minutes, so only runs in turns
# compare. On one thread (the default) the parts' own times usually repeat to within 1-2%, but
# the host can still slow a round by 20%: a gain counts when it holds with A and B swapped too.
#
#   bash bench/ab.sh BIN_A BIN_B [--case FILE | --resume DIR] [--until SECONDS] [--rounds N]
#                    [--threads T]
#
# --case: a case that starts from a bed (restart.read); default Case 1 from its packed bed, the
# case file bench/case1.sh writes (made on first use by a short bench/case1.sh run). --until:
# gas time of each run (default 0.01 s, 200 gas steps). --resume: a run's output folder
# instead (a developed bed: its newest checkpoint, its CSVs and lists copied afresh for each
# run, without its snapshot folders), resumed with `ember resume --until`; --until is then the
# run phase's time to stop at, past the checkpoint's (run.log's "resumed from" line gives it).
# Stop other runs first (`kill -STOP`): a second job on the two cores shows up in the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=bench/resume_copy.sh
source bench/resume_copy.sh

usage="usage: bash bench/ab.sh BIN_A BIN_B [--case FILE | --resume DIR] [--until SECONDS] [--rounds N] [--threads T]"
[ $# -ge 2 ] || { echo "$usage" >&2; exit 2; }
bin_a=$1
bin_b=$2
shift 2
case_file=runs/bench/case1/case1_from_bed.yaml
resume=
until=0.01
rounds=3
threads=1
while [ $# -gt 0 ]; do
  case "$1" in
    --case) case_file="$2"; shift 2 ;;
    --resume) resume="$2"; shift 2 ;;
    --until) until="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    *) echo "ab.sh: unknown option '$1'; $usage" >&2; exit 2 ;;
  esac
done
for b in "$bin_a" "$bin_b"; do
  [ -x "$b" ] || { echo "ab.sh: '$b' is not an executable ember" >&2; exit 2; }
done
if [ -n "$resume" ]; then
  checkpoint=$(ls "$resume"/checkpoint_*.h5 2> /dev/null | sort | tail -n 1)
  [ -n "$checkpoint" ] || { echo "ab.sh: no checkpoint_*.h5 in '$resume'" >&2; exit 2; }
  case_file="$resume (from $(basename "$checkpoint"))"
elif [ "$case_file" = runs/bench/case1/case1_from_bed.yaml ] && [ ! -f "$case_file" ]; then
  echo "== making Case 1's bed and case file (bash bench/case1.sh --window 0.0005 --threads 1)"
  bash bench/case1.sh --window 0.0005 --threads 1 > /dev/null
fi
[ -n "$resume" ] || [ -f "$case_file" ] || { echo "ab.sh: no case file '$case_file'" >&2; exit 2; }

work=runs/bench/ab
mkdir -p "$work"
if [ -n "$resume" ]; then
  echo "== $case_file, resumed to $until s of the run phase on $threads thread(s), $rounds rounds; A = $bin_a, B = $bin_b"
else
  echo "== $case_file, $until s of gas on $threads thread(s), $rounds rounds; A = $bin_a, B = $bin_b"
fi
echo "== load average $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
for r in $(seq 1 "$rounds"); do
  for w in a b; do
    bin=$bin_a
    [ "$w" = b ] && bin=$bin_b
    out="$work/$w"
    set +e
    if [ -n "$resume" ]; then
      copy_for_resume "$resume" "$out"
      "$bin" resume "$out" --until "$until" -t "$threads" > "$out.log" 2>&1
    else
      "$bin" run "$case_file" -o "$out" --overwrite --until "$until" -t "$threads" > "$out.log" 2>&1
    fi
    code=$?
    set -e
    if [ "$code" -ne 0 ] && [ "$code" -ne 4 ]; then
      cat "$out.log" >&2
      echo "ab.sh: $bin failed (exit code $code)" >&2
      exit "$code"
    fi
    cp "$out/summary.json" "$work/summary_${w}_$r.json"
    tail -n 3 "$out/probes.csv" > "$work/probes_tail_${w}_$r.csv"
  done
done

/usr/bin/python3 - "$work" "$rounds" <<'PY'
import json, statistics, sys
work, rounds = sys.argv[1], int(sys.argv[2])
parts = ["dem", "locate_and_void_fraction", "exchange", "gas_sources", "gas",
         "energy_beside_turbulence", "dem_and_gas", "step"]
own = {w: {p: [] for p in parts} for w in "ab"}
for r in range(1, rounds + 1):
    for w in "ab":
        seconds = json.load(open(f"{work}/summary_{w}_{r}.json"))["seconds"]
        for p in parts:
            own[w][p].append(seconds.get(p, 0.0))
        print(f"round {r} {w.upper()}: " + ", ".join(f"{p} {own[w][p][-1]:.3f}" for p in parts))
print("medians [s], and B against A:")
for p in parts:
    a, b = statistics.median(own["a"][p]), statistics.median(own["b"][p])
    change = f"{100 * (b - a) / a:+.1f}%" if a > 0 else "-"
    print(f"  {p:<26} A {a:8.3f}  B {b:8.3f}  {change}")
same = all(open(f"{work}/probes_tail_a_{r}.csv").read() == open(f"{work}/probes_tail_b_{r}.csv").read()
           for r in range(1, rounds + 1))
print("probes: the same bits" if same else "probes: differ (another round-off, or another physics)")
PY
