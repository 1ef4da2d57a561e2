#!/usr/bin/env bash
# Every paper study in turn (each is cached: a second call reruns nothing).
#   studies/paper/all.sh        then see OUT/*.png (default out/studies)
set -euo pipefail
d="$(dirname "$0")"
"$d/traces.sh"
"$d/grid.sh"
"$d/grid_L2.sh"
"$d/nx.sh"
