#!/usr/bin/env bash
# Installs the build to a fresh prefix and uses it from outside the source tree: the
# installed files, a CMake project (find_package(groove), groove::groove) and the same
# program built with pkg-config, each run on a short simulation.
#   external_project.sh BUILD_DIR WORK_DIR CMAKE GENERATOR CXX
set -euo pipefail
build=$1 work=$2 cmake=$3 generator=$4 cxx=$5
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
prefix=$work/prefix

"$cmake" --install "$build" --prefix "$prefix" >"$work/install.log"
for f in bin/groove include/groove/groove.hpp include/groove/version.hpp \
         include/groove/solver/run.hpp share/groove/plot_trace.py share/groove/plot_collapse.py \
         share/doc/groove/LICENSE; do
  [ -e "$prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done
for f in libgroove_core libgroove_geometry libgroove_runfile libgroove_solver libgroove_reduced \
         libgroove_calibrate libgroove_optimize \
         cmake/groove/grooveConfig.cmake cmake/groove/grooveConfigVersion.cmake pkgconfig/groove.pc; do
  compgen -G "$prefix/lib*/$f*" >/dev/null || { echo "not installed: lib/$f"; exit 1; }
done
"$prefix/bin/groove" --version

echo "== CMake: find_package(groove)"
"$cmake" -S "$here/consumer" -B "$work/cmake" -G "$generator" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
  | tee "$work/cmake.log"
grep -q "^-- groove [0-9.]* from $prefix/" "$work/cmake.log" || { echo "groove not found in $prefix"; exit 1; }
"$cmake" --build "$work/cmake"
"$work/cmake/consumer" "$work/run_cmake.h5"
[ -s "$work/run_cmake.h5" ] || { echo "no run file"; exit 1; }

echo "== pkg-config groove"
pc_dir=$(dirname "$(compgen -G "$prefix/lib*/pkgconfig/groove.pc" | head -1)")
flags=$(PKG_CONFIG_PATH=$pc_dir pkg-config --cflags --libs groove)
echo "$flags"
# shellcheck disable=SC2086  # the flags are words
"$cxx" -std=c++20 -O1 "$here/consumer/consumer.cpp" -o "$work/consumer_pc" $flags
"$work/consumer_pc" "$work/run_pc.h5"
