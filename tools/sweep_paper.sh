#!/usr/bin/env bash
# sweep_paper.sh: runs the five cases of the paper's Table 2 (cases/paper/case1..5.yaml) and draws
# its Figs. 14 and 15 (tube-averaged solids fraction and heat transfer coefficients against gas
# velocity and particle diameter) with tools/plot_sweep.py.
#
#   bash tools/sweep_paper.sh [--until SECONDS] [--cases "1 2 3 4 5"] [--output runs/paper]
#
# Each case runs in <output>/case<N>: filled, settled, then 20 s with the gas on (statistics from
# 10 s). A case whose folder holds a checkpoint is resumed from it instead of started again, so
# the sweep can be stopped (Ctrl-C writes a checkpoint) and run again to go on. --until stops
# every case at that run-phase time (exit code 4 of ember, not an error here): a shorter window
# whose figures plot_sweep.py draws all the same. Needs a build (bash tools/quickstart.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

until_time=""
cases="1 2 3 4 5"
output="runs/paper"
while [ $# -gt 0 ]; do
  case "$1" in
    --until) until_time="$2"; shift 2 ;;
    --cases) cases="$2"; shift 2 ;;
    --output) output="$2"; shift 2 ;;
    *) echo "sweep_paper.sh: unknown option '$1' (--until, --cases, --output)" >&2; exit 2 ;;
  esac
done

ember=build/ember
[ -x "$ember" ] || { echo "sweep_paper.sh: no $ember; run bash tools/quickstart.sh first" >&2; exit 2; }
mkdir -p "$output"
folders=()
for n in $cases; do
  folder="$output/case$n"
  args=()
  [ -n "$until_time" ] && args+=(--until "$until_time")
  if grep -q '"finished": true' "$folder/summary.json" 2> /dev/null; then
    echo "== case $n: done already in $folder"
    folders+=("$folder")
    continue
  elif ls "$folder"/checkpoint_*.h5 > /dev/null 2>&1; then
    echo "== case $n: resuming $folder"
    cmd=("$ember" resume "$folder" "${args[@]}")
  else
    echo "== case $n: new run in $folder"
    cmd=("$ember" run "cases/paper/case$n.yaml" -o "$folder" --overwrite "${args[@]}")
  fi
  set +e
  "${cmd[@]}" 2> >(tee "$output/.case$n.stderr" >&2)
  code=$?
  set -e
  # 0: done; 4: stopped at --until or on request, with a checkpoint; 2 with "nothing to resume":
  # the checkpoint is at --until already.
  if [ "$code" -eq 2 ] && grep -q "nothing to resume" "$output/.case$n.stderr"; then
    code=0
  fi
  rm -f "$output/.case$n.stderr"
  if [ "$code" -ne 0 ] && [ "$code" -ne 4 ]; then
    echo "sweep_paper.sh: case $n failed (exit code $code); see $folder/run.log" >&2
    exit "$code"
  fi
  folders+=("$folder")
done
/usr/bin/python3 tools/plot_sweep.py "${folders[@]}" -o "$output"
