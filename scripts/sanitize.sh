#!/bin/sh
# AddressSanitizer + UndefinedBehaviorSanitizer build of the test suite in build-asan/ (-O1 -g,
# assertions on, ccache), then runs ctest in it. UBSan halts on the first report
# (-fno-sanitize-recover=all); ASan's leak checker is on. The quick reproduce test runs one
# scenario here (CONTINUUM_REPRODUCE_TEST_ONLY; the whole quick run takes ~13 min under ASan);
# the install-consumer test builds its consumer with the same flags. OMPL, FCL and Boost are
# Debian's uninstrumented binaries: errors inside them are not seen.
#
#   scripts/sanitize.sh [ctest arguments...]      e.g. scripts/sanitize.sh -R 'Lookup|Cli'
#   ASAN_BUILD_DIR=build-asan JOBS=2 scripts/sanitize.sh
set -eu
cd "$(dirname "$0")/.."
dir=${ASAN_BUILD_DIR:-build-asan}
jobs=${JOBS:-2}
flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCONTINUUM_BUILD_BENCHMARKS=OFF -DCONTINUUM_BUILD_EXAMPLES=ON \
  -DCONTINUUM_REPRODUCE_TEST_ONLY=small-circle-2 > /dev/null
cmake --build "$dir" -j"$jobs"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
ctest --test-dir "$dir" --output-on-failure -j"$jobs" --timeout 900 "$@"
