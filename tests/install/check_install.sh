#!/usr/bin/env bash
# Install sphcast from BUILD_DIR into a fresh prefix, build the consumer
# project against it with find_package(sphcast), run it, and run the
# installed sphcast command. Called by ctest (Install.FindPackageConsumer).
set -euo pipefail
build_dir=$1
source_dir=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
test -x "$work/prefix/bin/sphcast"
test -f "$work/prefix/lib/cmake/sphcast/sphcastConfig.cmake"
test -f "$work/prefix/include/sphcast/sph/simulation.h"
"$work/prefix/bin/sphcast" --version
cmake -S "$source_dir/tests/install/consumer" -B "$work/consumer" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/consumer" > "$work/build.log"
"$work/consumer/sphcast_consumer"
