#!/usr/bin/env bash
# Fuzzes the case-file loader, the mesh reader and ember's own mesh checks with libFuzzer
# (docs/run-control.md, "Fuzzing"): builds tests/fuzz/ with clang and
# -fsanitize=fuzzer,address,undefined in build-fuzz/, seeds each target's corpus from the
# project's own cases and test meshes, and runs each for SECONDS (default 60). Any finding (a
# crash, a sanitizer report, an exception other than ember::InputError, a hang past 10 s, a leak,
# more than 2 GB of memory) fails the run. Gmsh runs in a child process of load_mesh, so a crash
# inside Gmsh's own reader is an InputError, not a finding. The input is kept as
# build-fuzz/findings/<target>-crash-* (or leak-, timeout-, oom-), to replay with
# build-fuzz/tests/fuzz/fuzz_<target> FILE.
#   bash tools/fuzz.sh            # 60 s each (CI: bash tools/fuzz.sh 30)
#   bash tools/fuzz.sh 3600       # by hand: an hour each; the corpus grows in build-fuzz/corpus/
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"

# clang and its runtime libraries (libFuzzer, the sanitizers), beside ember's own packages.
bash tools/install-deps.sh
missing=()
for p in clang-14 libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DEMBER_BUILD_TESTS=OFF -DEMBER_BUILD_BENCH=OFF -DEMBER_BUILD_FUZZ=ON
cmake --build build-fuzz -j 2 --target fuzz_case_loader fuzz_mesh_reader fuzz_mesh_builder

# Seeds. Case files: the cases and the loader's test files. Meshes: the test meshes, and .msh
# files Gmsh writes from the test .geo files in both of its text formats (2.2 and 4.1).
corpus=build-fuzz/corpus
mkdir -p "$corpus/case_loader" "$corpus/mesh_reader" "$corpus/mesh_builder" build-fuzz/findings \
  build-fuzz/seeds
cp cases/*/*.yaml tests/unit/config/data/*.yaml "$corpus/case_loader/"
cp tests/unit/mesh/data/*.msh "$corpus/mesh_reader/"
for geo in tests/unit/mesh/data/square.geo tests/unit/mesh/data/mixed.geo; do
  name=$(basename "$geo" .geo)
  for format in msh22 msh41; do
    gmsh -2 "$geo" -format "$format" -o "build-fuzz/seeds/${name}_${format}.msh" >/dev/null 2>&1 &&
      cp "build-fuzz/seeds/${name}_${format}.msh" "$corpus/mesh_reader/" ||
      echo "fuzz.sh: gmsh could not mesh $geo as $format (seed left out)"
  done
done

# A dictionary of the case file's key names, from the schema table, so that it never lags.
grep -o '\.path = "[^"]*"' src/config/case_schema.cpp | sed 's/.*[".]\([a-z_]*\)"$/"\1:"/' |
  sort -u >build-fuzz/case_loader.dict

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS="suppressions=$(pwd)/tools/lsan.supp"
status=0
# Findings of earlier runs move aside (build-fuzz/findings/earlier/): each run reports its own.
mkdir -p build-fuzz/findings/earlier
find build-fuzz/findings -maxdepth 1 -type f -exec mv {} build-fuzz/findings/earlier/ \;
for target in case_loader mesh_reader mesh_builder; do
  echo "== fuzz_$target: $seconds s"
  options=()
  [ -f "tests/fuzz/$target.dict" ] && options+=(-dict="tests/fuzz/$target.dict")
  [ -f "build-fuzz/$target.dict" ] && options+=(-dict="build-fuzz/$target.dict")
  ok=1
  "build-fuzz/tests/fuzz/fuzz_$target" "${options[@]}" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/findings/$target-" "$corpus/$target" \
    2>"build-fuzz/fuzz_$target.log" || ok=0
  if [ $ok = 0 ]; then
    status=1
    echo "fuzz_$target: a finding; the log is build-fuzz/fuzz_$target.log, the input:"
    ls build-fuzz/findings/"$target"-* 2>/dev/null || true
    tail -n 60 "build-fuzz/fuzz_$target.log"
  else
    # The fuzzing process's own final lines (a Gmsh child stopped for memory prints its own
    # statistics before them).
    { grep -E "^#[0-9]+.*DONE|stat::number_of_executed_units|stat::average_exec_per_sec" \
      "build-fuzz/fuzz_$target.log" || true; } | tail -n 3
  fi
done

# Gmsh runs in load_mesh's child process (src/mesh/gmsh_reader.cpp), with the fuzzer's malloc
# limit: where counts in a damaged file make Gmsh ask for more than 2 GB, the child stops with
# an oom- input and the fuzzer goes on (load_mesh reports an InputError). Counted, not failing.
ooms=$(find build-fuzz/findings -maxdepth 1 -name 'mesh_reader-oom-*' | wc -l)
if [ "$ooms" -gt 0 ]; then
  echo "fuzz_mesh_reader: $ooms inputs made Gmsh's process ask for more than 2 GB" \
    "(build-fuzz/findings/mesh_reader-oom-*; not failing the run)"
fi
exit $status
