#!/bin/sh
# ThreadSanitizer build of the OMPL adapter's concurrency tests (concurrent isValid/clearance,
# concurrent goal sampling) and of the anytime detour rounds' parallel searches in build-tsan/,
# then runs them. OMPL and FCL themselves are not
# instrumented (Debian binaries): races inside them are not seen. The compiler is clang++ (it
# compiles these files in about two thirds of GCC's CPU time, docs/performance.md "CI");
# TSAN_CXX=g++ for GCC's ThreadSanitizer.
set -eu
cd "$(dirname "$0")/.."
dir=${TSAN_BUILD_DIR:-build-tsan}
cxx=${TSAN_CXX:-clang++}
# The runtime must work here (some kernels' address-space layouts refuse TSan's mappings): a
# tiny program first; exit 77 (skipped) when it cannot run.
probe=$(mktemp -d)
trap 'rm -rf "$probe"' EXIT
printf '#include <thread>\nint main() { int x = 0; std::thread t([&] { x = 1; }); t.join(); return x - 1; }\n' > "$probe/p.cpp"
if ! "$cxx" -fsanitize=thread -pthread -o "$probe/p" "$probe/p.cpp" || ! "$probe/p"; then
  echo "tsan_ompl.sh: the ThreadSanitizer runtime does not work on this machine (above); skipped" >&2
  exit 77
fi
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_CXX_FLAGS=-fsanitize=thread -DCONTINUUM_SANITIZED_BUILD=ON \
  -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread -DCONTINUUM_BUILD_BENCHMARKS=OFF \
  -DCONTINUUM_BUILD_EXAMPLES=OFF -DCONTINUUM_TESTS_WAIT_FOR_CLI=OFF > /dev/null
cmake --build "$dir" -j2 --target test_ompl_validity test_ompl_goal test_trace_guarantee
TSAN_OPTIONS="halt_on_error=1 ${TSAN_OPTIONS:-}" "$dir/tests/test_ompl_validity"
TSAN_OPTIONS="halt_on_error=1 ${TSAN_OPTIONS:-}" "$dir/tests/test_ompl_goal"
# The anytime detour rounds: two searches at once on the shared collision checker.
TSAN_OPTIONS="halt_on_error=1 ${TSAN_OPTIONS:-}" "$dir/tests/test_trace_guarantee" \
  --gtest_filter=TraceGuarantee.ParallelAnytimeRoundsStopAtTheLimitAndKeepIt
