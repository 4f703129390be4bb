#!/bin/sh
# AddressSanitizer + UndefinedBehaviorSanitizer build of the test suite in build-asan/ (-O1 -g1:
# line tables for the reports' stack traces, no variable info; assertions on, ccache), then runs
# ctest in it. The compiler is clang++ (it compiles the instrumented files in 0.5-0.9x GCC's CPU
# time, docs/performance.md "CI"); SANITIZE_CXX=g++ for GCC's sanitizers. UBSan halts on the first report
# (-fno-sanitize-recover=all); ASan's leak checker is on. The quick reproduce test runs one
# scenario here (CONTINUUM_REPRODUCE_TEST_ONLY; the whole quick run takes ~13 min under ASan);
# the install-consumer test builds its consumer with the same flags; CONTINUUM_SANITIZED_BUILD
# leaves out the tests' wall-clock bounds (instrumented code is several times slower). OMPL, FCL and Boost are
# Debian's uninstrumented binaries: errors inside them are not seen.
#
# By default (what .ci/run runs) the build holds the core and CLI tests, the core
# install-consumer test and the continuum-soak program (run with a small count at the end),
# built with CONTINUUM_WITH_OMPL=OFF (neither the OMPL adapter nor its tests nor the examples),
# and leaves out the four test programs that spend their time in long numeric runs, not in
# memory handling: test_reproduce (the quick reproduce run), test_validation and
# test_cli_validate (dynamic tracking simulations), test_trace_guarantee (hundreds of plans, each
# checked densely). Under ASan they took 2,728 of the 4,002 s of test time of a whole run
# (259 tests, all passed, no report; docs/hardening.md); the soak covers planTrace here.
# SANITIZE_ALL=1 builds and runs everything, OMPL adapter and examples included.
#
#   scripts/sanitize.sh [ctest arguments...]      e.g. scripts/sanitize.sh -R 'Lookup|Cli'
#   SANITIZE_ALL=1 SOAK_PROBLEMS=300 ASAN_BUILD_DIR=build-asan JOBS=2 scripts/sanitize.sh
#   SANITIZE_CXX=g++ ASAN_BUILD_DIR=build-asan-gcc scripts/sanitize.sh
set -eu
cd "$(dirname "$0")/.."
dir=${ASAN_BUILD_DIR:-build-asan}
cxx=${SANITIZE_CXX:-clang++}
jobs=${JOBS:-2}
soak_problems=${SOAK_PROBLEMS:-200}
flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
if [ "${SANITIZE_ALL:-0}" = 1 ]; then
  with_ompl=ON examples=ON exclude="" ctest_exclude=""
else
  with_ompl=OFF examples=OFF
  exclude='^test_(reproduce|validation|cli_validate|trace_guarantee)$'
  # Three long tests of other programs, for the same reason: the random-shape tube sweep (many
  # plans, about a minute under ASan), reproduce's pages (a reproduce run) and the viewer page in
  # Chromium (the browser is not instrumented; the page's writer is tested by the other view tests).
  ctest_exclude='^(TracingTube\.EveryPlannerTracesRandomShapesWithinTheTube|ViewCli\.ReproduceWritesOnePagePerScenario|ViewPage\.InChromium)$'
fi
# The runtime must work here (LeakSanitizer needs ptrace, some kernels refuse ASan's mappings):
# a tiny program first; exit 77 (skipped) when it cannot run, so that CI can tell "found
# something" from "cannot run here".
probe=$(mktemp -d)
trap 'rm -rf "$probe"' EXIT
printf 'int main() { int* p = new int[4]; p[0] = 1; const int r = p[0] - 1; delete[] p; return r; }\n' > "$probe/p.cpp"
if ! "$cxx" $flags -o "$probe/p" "$probe/p.cpp" ||
   ! ASAN_OPTIONS=detect_leaks=1 "$probe/p"; then
  echo "sanitize.sh: the ASan/UBSan/LSan runtime does not work on this machine (above); skipped" >&2
  exit 77
fi
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCONTINUUM_BUILD_BENCHMARKS=OFF -DCONTINUUM_BUILD_EXAMPLES="$examples" \
  -DCONTINUUM_WITH_OMPL="$with_ompl" -DCONTINUUM_TEST_EXCLUDE="$exclude" \
  -DCONTINUUM_REPRODUCE_TEST_ONLY=small-circle-2 -DCONTINUUM_TEST_TIMEOUT=1800 \
  -DCONTINUUM_SANITIZED_BUILD=ON > /dev/null
cmake --build "$dir" -j"$jobs"
cmake --build "$dir" -j"$jobs" --target continuum-soak
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
ctest --test-dir "$dir" --output-on-failure -j"$jobs" ${ctest_exclude:+-E "$ctest_exclude"} "$@"
# The soak program under the sanitizers: random problems, no report, no leak, no collision.
"$dir/continuum-soak" --problems "$soak_problems" --threads "$jobs" --report-every 100
