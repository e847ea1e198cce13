#!/usr/bin/env bash
# openfoam_cfd.sh: run OpenFOAM's pimpleFoam beside `ember bench cfd` on the same gas problem
# (the paper's bed-with-tube mesh from cases/paper/bed_with_tube.geo, no particles, inlet 1.2
# m/s, k-epsilon with standard wall functions, a temperature equation, time step 5e-5 s) and
# print ms per time step of both and their ratio, on 1 and 2 cores, with glibc's allocator tuned
# (MALLOC_* settings) and as shipped. Needs bench/install-peers.sh first (Debian's openfoam).
#
#   bench/openfoam_cfd.sh [--steps N] [--warmup N] [--repeats N] [--threads "1 2"]
#                         [--build-dir DIR] [--ember-log FILE] [--no-build] [--no-untuned]
#
#   --steps       timed steps per measurement, both codes (default 200)
#   --warmup      untimed steps from the uniform start first, both codes (default 200)
#   --repeats     timed measurements, median reported (default 3)
#   --threads     core counts: OpenFOAM MPI ranks, ember OpenMP threads (default "1 2")
#   --build-dir   ember's build folder (default build; the executable is DIR/ember)
#   --ember-log   reuse this `ember bench cfd` output instead of running ember again
#   --no-build    do not (re)build ember
#   --no-untuned  skip the OpenFOAM runs with glibc's default allocator settings
#
# Work files go to runs/bench/openfoam/ (the case, the logs, ember's output, the table).
# docs/bench-cfd.md says what is matched between the two codes and what is not.
set -euo pipefail

steps=200
warmup=200
repeats=3
threads="1 2"
build_dir=build
ember_log=""
build=1
untuned=1
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --warmup) warmup=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --build-dir) build_dir=$2; shift 2 ;;
    --ember-log) ember_log=$(realpath "$2"); shift 2 ;;
    --no-build) build=0; shift ;;
    --no-untuned) untuned=0; shift ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "openfoam_cfd.sh: unknown option $1" >&2; exit 2 ;;
  esac
done

cd "$(dirname "$0")/.."
root=$(pwd)
py=/usr/bin/python3
ember=$root/$build_dir/ember
work=runs/bench/openfoam
here=bench/openfoam
dt=5e-5
speed=1.2
mkdir -p "$work"
load=$(cut -d' ' -f1 /proc/loadavg)
echo "load average at start: $load on $(nproc) cores"
echo "OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive} (ember threads; OpenFOAM ranks yield when idle to match)"

# Debian's OpenFOAM: the binaries are on PATH; they only need to find their etc folder. (Its
# etc/bashrc expects a source tree's bin/ and prints errors, so it is not sourced.)
export WM_PROJECT_DIR=${WM_PROJECT_DIR:-/usr/share/openfoam}
command -v pimpleFoam >/dev/null || { echo "openfoam_cfd.sh: pimpleFoam not found; run bench/install-peers.sh" >&2; exit 1; }
command -v gmsh >/dev/null || { echo "openfoam_cfd.sh: gmsh not found" >&2; exit 1; }
export OMP_NUM_THREADS=1
# Waiting threads and ranks sleep instead of spinning, in both codes: on a machine shared with
# other jobs a spinning waiter holds the core its partner needs (ember's 2-thread step went from
# 8 ms to 300-500 ms at a load average of 4 with OpenMP's default active wait). Override with
# OMP_WAIT_POLICY=active in the environment on an idle machine.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
yield_when_idle=$([ "$OMP_WAIT_POLICY" = passive ] && echo 1 || echo 0)
mpirun=(mpirun --bind-to none --mca mpi_yield_when_idle "$yield_when_idle")  # unpinned, like ember's threads
[ "$(id -u)" -eq 0 ] && mpirun+=(--allow-run-as-root)

# glibc's allocator tuned for OpenFOAM's many short-lived large fields: no trimming, a large top
# pad and no mmap for big blocks, so that freed field memory is reused instead of being handed
# back to the kernel and faulted in again every time step; one arena per process.
tuned_env=(MALLOC_ARENA_MAX=1 MALLOC_TRIM_THRESHOLD_=1073741824 MALLOC_TOP_PAD_=268435456
           MALLOC_MMAP_THRESHOLD_=1073741824)

# (a) ember built.
if [ "$build" -eq 1 ]; then
  if [ ! -f "$build_dir/CMakeCache.txt" ]; then cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release; fi
  cmake --build "$build_dir" --target ember ||
    { echo "openfoam_cfd.sh: building ember failed; --no-build uses the existing $ember" >&2; exit 1; }
fi
[ -x "$ember" ] || [ -n "$ember_log" ] || { echo "openfoam_cfd.sh: $ember missing" >&2; exit 1; }

# (b) the mesh: the same .geo, extruded by one prism layer (bench/openfoam/bed_with_tube_3d.geo).
case_dir=$work/case
rm -rf "$case_dir"
mkdir -p "$case_dir/system" "$case_dir/constant" "$case_dir/0"
cp cases/paper/bed_with_tube.geo "$here/bed_with_tube_3d.geo" "$work/"
gmsh -3 "$work/bed_with_tube_3d.geo" -o "$work/bed_with_tube_3d.msh" > "$work/gmsh.log" 2>&1 ||
  { echo "openfoam_cfd.sh: gmsh failed, see $work/gmsh.log" >&2; exit 1; }
total=$((warmup + repeats * steps))
"$py" "$here/write_case.py" "$case_dir" --dt "$dt" --steps "$total" --speed "$speed"
gmshToFoam -case "$case_dir" "$work/bed_with_tube_3d.msh" > "$work/gmshToFoam.log" 2>&1 ||
  { echo "openfoam_cfd.sh: gmshToFoam failed, see $work/gmshToFoam.log" >&2; exit 1; }
"$py" "$here/write_case.py" "$case_dir" --patch-types  # front/back empty, walls and tube walls
checkMesh -case "$case_dir" > "$work/checkMesh.log" 2>&1 ||
  { echo "openfoam_cfd.sh: checkMesh failed, see $work/checkMesh.log" >&2; exit 1; }
cells=$(sed -n 's/^ *cells: *\([0-9]*\).*/\1/p' "$work/checkMesh.log" | head -1)
echo "OpenFOAM mesh: $cells cells (checkMesh: $(grep -q 'Mesh OK' "$work/checkMesh.log" && echo 'Mesh OK' || echo "see $work/checkMesh.log"))"
cp -r "$case_dir/0" "$case_dir/0.orig"

# (c) pimpleFoam: per core count, tuned and (unless --no-untuned) as shipped.
run_foam() {  # run_foam CORES LABEL ENV...: one run of warmup + repeats x steps steps
  local n=$1 label=$2; shift 2
  local log=$root/$work/pimpleFoam_${label}_np$n.log
  rm -rf "$case_dir"/processor* "$case_dir"/0; cp -r "$case_dir/0.orig" "$case_dir/0"
  if [ "$n" -eq 1 ]; then
    (cd "$case_dir" && env "$@" pimpleFoam > "$log" 2>&1)
  else
    "$py" "$root/$here/write_case.py" "$case_dir" --decompose "$n"
    (cd "$case_dir" && decomposePar -force > "$root/$work/decomposePar_np$n.log" 2>&1)
    (cd "$case_dir" && env "$@" "${mpirun[@]}" -np "$n" pimpleFoam -parallel > "$log" 2>&1)
  fi
  echo "  $label, $n core(s): $(grep -c '^ExecutionTime' "$log") steps logged -> $log"
}
echo "== OpenFOAM $(dpkg-query -W -f='${Version}' openfoam 2>/dev/null || echo "?") pimpleFoam, $total steps ($warmup warm-up + $repeats x $steps timed)"
for n in $threads; do
  run_foam "$n" tuned "${tuned_env[@]}"
  if [ "$untuned" -eq 1 ]; then
    run_foam "$n" untuned -u MALLOC_ARENA_MAX -u MALLOC_TRIM_THRESHOLD_ -u MALLOC_TOP_PAD_ \
      -u MALLOC_MMAP_THRESHOLD_
  fi
done

# (d) ember.
if [ -z "$ember_log" ]; then
  echo "== ember bench cfd --warmup $warmup --steps $steps --repeats $repeats --threads $threads"
  "$ember" bench cfd --warmup "$warmup" --steps "$steps" --repeats "$repeats" --threads $threads \
    --dt "$dt" | tee "$work/ember.log"
  ember_log=$root/$work/ember.log
fi

# (e) the table.
echo
"$py" "$here/table.py" "$ember_log" "$work" "$warmup" "$steps" "$repeats" $threads | tee "$work/table.txt"
echo "load average at end: $(cut -d' ' -f1 /proc/loadavg)"
