#!/usr/bin/env bash
# study_tube_mesh.sh: how the gas-tube heat transfer coefficient depends on the mesh at the tube.
# Runs the quick case (cases/quick/case.yaml) with the tube's cell size at 1, 0.5 and 0.25 mm
# (the rest of the mesh as shipped), 0.25 s of gas, statistics from 0.05 s, and prints per size
# the cells, the tube-averaged, lowest and highest gas-tube h and the tube-averaged solids
# fraction (docs/results.md, "Gas-tube h and the tube's first cell").
#
#   bash tools/study_tube_mesh.sh [--sizes "0.001 0.0005 0.00025"] [--smoothing WIDTH]
#                                 [--output runs/study_tube_mesh]
#
# --smoothing sets coupling.smoothing_width (m) in every run (coupling/smoothing.hpp): the solids
# fraction then stays a property of the bed in cells smaller than a bead. The runs go to
# OUTPUT/tube_SIZE, or OUTPUT/smoothed_WIDTH/tube_SIZE with --smoothing.
#
# About 2-4 minutes per size on one core. Needs a build (bash tools/quickstart.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

sizes="0.001 0.0005 0.00025"
output="runs/study_tube_mesh"
smoothing=""
while [ $# -gt 0 ]; do
  case "$1" in
    --sizes) sizes="$2"; shift 2 ;;
    --output) output="$2"; shift 2 ;;
    --smoothing) smoothing="$2"; shift 2 ;;
    *) echo "study_tube_mesh.sh: unknown option '$1' (--sizes, --smoothing, --output)" >&2; exit 2 ;;
  esac
done
ember="$(pwd)/build/ember"
[ -x "$ember" ] || { echo "study_tube_mesh.sh: no $ember; run bash tools/quickstart.sh first" >&2; exit 2; }
[ -n "$smoothing" ] && output="$output/smoothed_$smoothing"
mkdir -p "$output"
cp cases/quick/bed_with_tube.geo "$output/"
for s in $sizes; do
  case_file="$output/tube_$s.yaml"
  sed -e "s/tube_cell_size: 0.001}/tube_cell_size: $s}/" -e "s/^name: quick/name: quick_tube_$s/" \
    -e "s/end_time: 0.15/end_time: 0.25/" cases/quick/case.yaml > "$case_file"
  if [ -n "$smoothing" ]; then
    sed -i "s/^coupling:.*/&\n  smoothing_width: $smoothing/" "$case_file"
    grep -q "smoothing_width: $smoothing" "$case_file" || { echo "study_tube_mesh.sh: could not set the smoothing" >&2; exit 1; }
  fi
  grep -q "tube_cell_size: $s}" "$case_file" || { echo "study_tube_mesh.sh: could not set the size" >&2; exit 1; }
  if ! grep -q '"finished": true' "$output/tube_$s/summary.json" 2> /dev/null; then
    echo "== tube cell size $s m: $ember run $case_file"
    OMP_WAIT_POLICY=PASSIVE "$ember" run "$case_file" -o "$output/tube_$s" --overwrite > "$output/tube_$s.log" 2>&1
  fi
done
/usr/bin/python3 - "$output" $sizes <<'EOF'
import csv, re, sys
out = sys.argv[1]
print(f"{'tube cell [mm]':>14} {'cells':>6} {'h_gas mean':>10} {'min':>6} {'max':>6} {'solids':>7}")
for s in sys.argv[2:]:
    folder = f"{out}/tube_{s}"
    rows = list(csv.DictReader(l for l in open(f"{folder}/tube_profile.csv") if not l.startswith("#")))
    h = [float(r["h_gas"]) for r in rows]
    solids = [float(r["solids_fraction"]) for r in rows]
    cells = re.search(r"(\d+) cells", open(f"{folder}/run.log").read()).group(1)
    print(f"{1e3 * float(s):>14g} {cells:>6} {sum(h) / len(h):>10.1f} {min(h):>6.1f} {max(h):>6.1f} "
          f"{sum(solids) / len(solids):>7.3f}")
EOF
