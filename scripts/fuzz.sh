#!/bin/sh
# Builds the libFuzzer harnesses (clang, ASan + UBSan, build-fuzz/) and runs each for a bounded
# number of inputs and time: waypoints, obstacles and trajectory CSV, the arm JSON, the BF table
# and the reachability-map cache files. Seeds: tests/fuzz/corpus/<harness>/ (read only); new
# inputs go to build-fuzz/corpus/<harness>/, findings to build-fuzz/artifacts/<harness>/.
# Exit status 1 when a harness finds a crash, leak, timeout or out-of-memory.
#
#   scripts/fuzz.sh                          # every harness, RUNS=1000000 inputs, MAX_TIME=900 s each
#   RUNS=20000 scripts/fuzz.sh arm_json      # one harness, fewer inputs
#
# Installs clang with apt when it is missing (root or sudo; not needed by the rest of the build).
set -eu
cd "$(dirname "$0")/.."
runs=${RUNS:-1000000}
max_time=${MAX_TIME:-900}
dir=${FUZZ_BUILD_DIR:-build-fuzz}
all="waypoints_csv obstacles_csv trajectory_csv arm_json lookup_table reachability_map"
harnesses=${*:-$all}

if ! command -v clang++ > /dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a > /dev/null 2>&1; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends clang libclang-rt-dev \
    || DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends clang
fi

CC=clang CXX=clang++ cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DCONTINUUM_BUILD_FUZZERS=ON \
  -DCONTINUUM_BUILD_TESTS=OFF -DCONTINUUM_BUILD_BENCHMARKS=OFF -DCONTINUUM_BUILD_EXAMPLES=OFF > /dev/null
targets=""
for h in $harnesses; do targets="$targets fuzz_$h"; done
# shellcheck disable=SC2086
cmake --build "$dir" -j"${JOBS:-2}" --target $targets

status=0
export ASAN_OPTIONS="detect_leaks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
for h in $harnesses; do
  mkdir -p "$dir/corpus/$h" "$dir/artifacts/$h"
  log="$dir/fuzz_$h.log"
  echo "fuzz.sh: $h: up to $runs inputs or $max_time s (log $log)"
  start=$(date +%s)
  if "$dir/tests/fuzz/fuzz_$h" -runs="$runs" -max_total_time="$max_time" -timeout=10 \
      -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
      -artifact_prefix="$dir/artifacts/$h/" "$dir/corpus/$h" "tests/fuzz/corpus/$h" > "$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
  fi
  done_runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  peak=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
  echo "fuzz.sh: $h: $result, ${done_runs:-?} inputs in $(( $(date +%s) - start )) s, peak RSS ${peak:-?} MB"
  [ "$result" = ok ] || tail -40 "$log"
done
exit $status
