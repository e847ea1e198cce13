#!/usr/bin/env bash
# lammps_dem.sh: run LAMMPS beside `ember bench dem` on the same DEM problem (the settled Case 1
# bed, at rest and agitated) and print particle-steps per second of both and their ratio.
# Run from anywhere; works in the repository root. Needs bench/install-peers.sh first.
#
#   bench/lammps_dem.sh [--steps N] [--repeats N] [--threads "1 2"] [--warmup-time S]
#                       [--ember-log FILE] [--no-build]
#
#   --steps        timed steps per measurement, both codes (default 2000, as ember bench dem)
#   --repeats      timed measurements, median reported (default 3)
#   --threads      thread / MPI rank counts (default "1 2")
#   --warmup-time  agitated bed: time the wall shakes before timing (default 0.2 s, as ember)
#   --ember-log    reuse this `ember bench dem` output instead of running ember again
#   --no-build     do not (re)build ember
#
# Work files go to runs/bench/lammps/ (data files, LAMMPS logs, ember's output, the table).
# See docs/bench-dem.md for what is matched between the two codes and what is not.
set -euo pipefail

steps=2000
repeats=3
threads="1 2"
warmup_time=0.2
ember_log=""
build=1
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --warmup-time) warmup_time=$2; shift 2 ;;
    --ember-log) ember_log=$(realpath "$2"); shift 2 ;;
    --no-build) build=0; shift ;;
    -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "lammps_dem.sh: unknown option $1" >&2; exit 2 ;;
  esac
done

cd "$(dirname "$0")/.."
root=$(pwd)
py=/usr/bin/python3           # Debian's python with h5py and numpy (not a pyenv shim)
lmp=${LMP:-lmp}
ember=$root/build/ember
bed=runs/bench/case1_bed.h5
work=runs/bench/lammps
here=bench/lammps
mkdir -p "$work"
# Timings assume an otherwise idle machine: say so when it is not.
load=$(cut -d' ' -f1 /proc/loadavg)
echo "load average at start: $load on $(nproc) cores"
export OMP_NUM_THREADS=1      # LAMMPS: MPI ranks only

command -v "$lmp" >/dev/null || { echo "lammps_dem.sh: $lmp not found; run bench/install-peers.sh" >&2; exit 1; }
"$py" -c "import h5py, numpy" 2>/dev/null || { echo "lammps_dem.sh: $py lacks h5py/numpy; run bench/install-peers.sh" >&2; exit 1; }

max_threads=1
for t in $threads; do [ "$t" -gt "$max_threads" ] && max_threads=$t; done

# How LAMMPS gets T threads: the OPENMP package if this build has it, else T MPI ranks.
if "$lmp" -h | sed -n '/^Installed packages:/,/^List of individual/p' | grep -qw OPENMP; then
  parallel=omp
else
  parallel=mpi
  mpirun=(mpirun --bind-to none)  # unpinned, like ember's OpenMP threads
  [ "$(id -u)" -eq 0 ] && mpirun+=(--allow-run-as-root)
fi
lammps() {  # lammps T ARGS...: run LAMMPS on T threads or ranks
  local t=$1; shift
  if [ "$parallel" = omp ]; then
    OMP_NUM_THREADS=$t "$lmp" -sf omp -pk omp "$t" "$@"
  elif [ "$t" -eq 1 ]; then
    "$lmp" "$@"
  else
    "${mpirun[@]}" -np "$t" "$lmp" "$@"
  fi
}

run_ember() {
  echo "== ember bench dem --steps $steps --repeats $repeats --threads $threads"
  "$ember" bench dem --steps "$steps" --repeats "$repeats" --threads $threads | tee "$work/ember.log"
  ember_log=$root/$work/ember.log
}

# (a) ember built, and the cached bed present (filled by ember bench dem itself if absent; its
# timings are then kept for (d)).
if [ "$build" -eq 1 ]; then
  if [ ! -f build/CMakeCache.txt ]; then cmake -S . -B build -DCMAKE_BUILD_TYPE=Release; fi
  cmake --build build --target ember ||
    { echo "lammps_dem.sh: building ember failed; --no-build uses the existing $ember" >&2; exit 1; }
fi
[ -x "$ember" ] || { echo "lammps_dem.sh: $ember missing" >&2; exit 1; }
echo "ember: $ember, built $(date -r "$ember" '+%F %T'), tree at $(git rev-parse --short HEAD 2>/dev/null || echo '?')"
if [ ! -f "$bed" ] && [ -z "$ember_log" ]; then run_ember; fi
[ -f "$bed" ] || { echo "lammps_dem.sh: $bed missing" >&2; exit 1; }

# (b) the bed as a LAMMPS data file (redone when the bed or the converter changes).
if [ ! "$work/bed.data" -nt "$bed" ] || [ ! "$work/bed.data" -nt "$here/bed_to_data.py" ]; then
  "$py" "$here/bed_to_data.py" "$bed" "$work/bed.data" "$work/params.lmp"
fi

# (c) LAMMPS: the bed at rest, then the agitated bed after its warm-up on the most threads
# (as ember warms up on the most threads). Each timed log: 100 untimed steps, then the repeats.
common=(-in "$here/dem.in" -echo none -screen none -var params "$work/params.lmp"
        -var steps "$steps")  # repeats given per run: an index variable keeps its first value
echo "== LAMMPS $("$lmp" -h | sed -n 's/^Large-scale.*Simulator - //p' | head -1) ($lmp; threads as $parallel)"
for t in $threads; do
  echo "LAMMPS rest, $t $parallel"
  lammps "$t" "${common[@]}" -var data "$work/bed.data" -var agitated 0 -var presteps 100 \
    -var repeats "$repeats" -var writeout 0 -var out none -log "$work/rest_np$t.log"
done
warm_steps=$("$py" -c "print(round($warmup_time / 5.0e-6))")
stamp="$warm_steps $max_threads $parallel"
if [ ! "$work/agitated.data" -nt "$work/bed.data" ] || [ ! "$work/agitated.data" -nt "$here/dem.in" ] ||
   [ "$(cat "$work/agitated.stamp" 2>/dev/null)" != "$stamp" ]; then
  echo "LAMMPS agitated warm-up: $warm_steps steps on $max_threads $parallel"
  lammps "$max_threads" "${common[@]}" -var data "$work/bed.data" -var agitated 1 \
    -var presteps "$warm_steps" -var repeats 0 -var writeout 1 -var out "$work/agitated.data" \
    -log "$work/warmup.log"
  echo "$stamp" > "$work/agitated.stamp"
fi
for t in $threads; do
  echo "LAMMPS agitated, $t $parallel"
  lammps "$t" "${common[@]}" -var data "$work/agitated.data" -var agitated 1 -var presteps 100 \
    -var repeats "$repeats" -var writeout 0 -var out none -log "$work/agitated_np$t.log"
done

# (d) ember, unless its output is already at hand.
if [ -z "$ember_log" ]; then run_ember; fi

# (e) the table.
echo
"$py" "$here/table.py" "$ember_log" "$work" "$steps" $threads | tee "$work/table.txt"
echo "LAMMPS threads: $parallel ($([ "$parallel" = mpi ] && echo "MPI ranks, no OPENMP package in this lmp" || echo "-sf omp -pk omp N"))"
