#!/bin/sh
# Runs continuum-bench-ompl (OMPL Benchmark: cube planners vs RRT, RRTConnect, PRM on
# sphere-obstacle problems), turns its .log files into an SQLite database with Debian's
# ompl_benchmark_statistics, plots it to a PDF and prints a summary table.
#
#   scripts/benchmark_ompl.sh [continuum-bench-ompl options...]
#   BUILD_DIR=build OUT=results/ompl scripts/benchmark_ompl.sh --runs 10 --time-limit 5
#
# Output: $OUT/*.log, $OUT/benchmark.db, $OUT/benchmark.pdf (if matplotlib is present),
# $OUT/summary.txt.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${BUILD_DIR:-build}
out=${OUT:-results/ompl}
bench="$build/benchmarks/continuum-bench-ompl"
[ -x "$bench" ] || { echo "benchmark_ompl.sh: $bench not built (cmake --build $build)" >&2; exit 2; }
mkdir -p "$out"
rm -f "$out"/*.log
"$bench" --output-dir "$out" --quiet "$@" > "$out/logs.txt"
db="$out/benchmark.db"
rm -f "$db"
# Call Debian's script directly (shebang /usr/bin/python3); -p takes no argument and writes
# the PDF next to the database.
/usr/bin/ompl_benchmark_statistics -d "$db" "$out"/*.log > "$out/statistics.txt"
/usr/bin/ompl_benchmark_statistics -d "$db" -p > /dev/null 2>&1 || echo "benchmark_ompl.sh: no PDF (matplotlib missing?)" >&2
/usr/bin/python3 "$here/ompl_benchmark_summary.py" "$db" | tee "$out/summary.txt"
