#!/bin/sh
# ThreadSanitizer build of the OMPL adapter's concurrency tests (concurrent isValid/clearance,
# concurrent goal sampling) in build-tsan/, then runs them. OMPL and FCL themselves are not
# instrumented (Debian binaries): races inside them are not seen.
set -eu
cd "$(dirname "$0")/.."
dir=${TSAN_BUILD_DIR:-build-tsan}
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_CXX_FLAGS=-fsanitize=thread -DCONTINUUM_SANITIZED_BUILD=ON \
  -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread -DCONTINUUM_BUILD_BENCHMARKS=OFF \
  -DCONTINUUM_BUILD_EXAMPLES=OFF > /dev/null
cmake --build "$dir" -j2 --target test_ompl_validity test_ompl_goal
TSAN_OPTIONS="halt_on_error=1 ${TSAN_OPTIONS:-}" "$dir/tests/test_ompl_validity"
TSAN_OPTIONS="halt_on_error=1 ${TSAN_OPTIONS:-}" "$dir/tests/test_ompl_goal"
