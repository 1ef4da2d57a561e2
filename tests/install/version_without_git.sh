#!/usr/bin/env bash
# A source tree without git (a release tarball) configures and gets a fixed version:
# from `git archive` (export-subst writes the commit into cmake/archive-version.txt)
# VERSION+<commit>, from any other copy VERSION alone. The copy sits inside the build
# tree, itself inside a git work tree, whose commit it must not take.
#   version_without_git.sh SOURCE_DIR WORK_DIR CMAKE GENERATOR VERSION
set -euo pipefail
src=$1 work=$2 cmake=$3 generator=$4 version=$5
rm -rf "$work"
mkdir -p "$work/tree"
git -C "$src" archive --format=tar HEAD | tar -x -C "$work/tree"
[ ! -e "$work/tree/.git" ]
"$cmake" -S "$work/tree" -B "$work/build" -G "$generator" -DGROOVE_BUILD_TESTS=OFF \
  -DGROOVE_BUILD_BENCHMARKS=OFF -DGROOVE_FUZZ=OFF >"$work/configure.log"
built() {
  "$cmake" --build "$work/build" --target groove_version >/dev/null
  sed -n 's/.*return "\(.*\)";.*/\1/p' "$work/build/groove_version.cpp"
}
want="$version+$(git -C "$src" log -1 --format=%h HEAD)"
got=$(built)
echo "git archive: $got"
[ "$got" = "$want" ] || { echo "expected $want"; exit 1; }
git -C "$src" show HEAD:cmake/archive-version.txt >"$work/tree/cmake/archive-version.txt"
got=$(built)
echo "plain copy: $got"
[ "$got" = "$version" ] || { echo "expected $version"; exit 1; }
