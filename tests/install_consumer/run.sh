#!/bin/sh
# Installs the project from build dir $1 into a temporary prefix, then configures, builds and
# runs the consumer project in $2 against it with find_package(continuum_planner).
# $3: the cmake executable; further arguments are passed to the consumer's configure step (the
# compiler and flags of the build under test, so that a sanitizer build links). Exit status: the
# first failing step's.
set -eu
build_dir=$1
consumer_dir=$2
cmake=${3:-cmake}
if [ $# -ge 3 ]; then shift 3; else shift $#; fi
work=$(mktemp -d "${TMPDIR:-/tmp}/continuum-install-XXXXXX")
trap 'rm -rf "$work"' EXIT
"$cmake" --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
"$cmake" -S "$consumer_dir" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" "$@" > "$work/configure.log"
"$cmake" --build "$work/build" -j2 > "$work/build.log"
"$work/build/consumer"
