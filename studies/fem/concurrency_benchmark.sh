#!/usr/bin/env bash
# Independent FEM runs side by side against one at a time, on this machine: for
# each job, 1 thread against 2, in alternating rounds (medians of ROUNDS, default 3),
# nothing else running:
#   main      the main job (scripts/main-job.sh's optimize command, a fresh cache each run)
#   estimate  groove simulate --phi 0 --error-estimate (the default mesh and its partner)
#   sweep     8 default-mesh cases (phi 0, 0.25, 0.5, 0.75 x P_ext 0.003, 0.006; n_x 1,
#             d 0.5): --jobs 1 --threads 1, --jobs 1 --threads 2, --jobs 2 --threads 2
# Writes OUT/times.csv (one row per run) and OUT/summary.json (medians, ratios, and
# whether the 1- and 2-thread runs gave the same digits).
#   studies/fem/concurrency_benchmark.sh [OUT]     (default studies/fem/measured/concurrency-VERSION)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
GROOVE="${GROOVE:-$ROOT/build/app/groove}"
ROUNDS="${ROUNDS:-3}"
version="$("$GROOVE" --version | awk '{print $2}')"
OUT="${1:-$ROOT/studies/fem/measured/concurrency-$version}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$OUT"
csv="$OUT/times.csv"
echo "job,config,round,wall_s,result" > "$csv"

cat > "$work/sweep.toml" <<'TOML'
[sweep]
mode = "grid"
[base]
nx = 1
depth = 0.5
[grid]
phi = [0.0, 0.25, 0.5, 0.75]
pext = [0.003, 0.006]
TOML

# time_run JOB CONFIG ROUND RESULT_CMD -- COMMAND...: one timed run, a row in times.csv.
time_run() {
  local job="$1" config="$2" round="$3" result="$4"
  shift 5
  local t0 t1
  t0=$(date +%s.%N)
  "$@" > "$work/out.json" 2> "$work/err.log" || { cat "$work/err.log" >&2; exit 1; }
  t1=$(date +%s.%N)
  local wall value
  wall=$(python3 -c "print(round($t1 - $t0, 3))")
  value=$(eval "$result")
  echo "$job,$config,$round,$wall,$value" >> "$csv"
  echo "$job $config round $round: $wall s ($value)" >&2
}

design='python3 -c "import json; j=json.load(open(\"$work/out.json\")); d=j[\"design\"]; print(\"nx %d lg %.17g d %.17g mu %.17g err %.17g evals %d rounds %d\" % (d[\"nx\"], d[\"groove_width\"], d[\"depth\"], j[\"mu_M_fem\"], j[\"mu_M_fem_error\"], j[\"evaluations\"], j[\"rounds\"]))"'
estimate='python3 -c "import json; j=json.load(open(\"$work/out.json\")); print(\"mu %.17g err %.17g second %.17g\" % (j[\"mu_M\"], j[\"mu_M_error\"], j[\"error_estimate\"][\"mu_M_second\"]))"'
index='python3 -c "import csv; r=list(csv.DictReader(open(\"$work/sw/index.csv\"))); print(\" \".join(x[\"mu_M\"] for x in r))"'

for round in $(seq 1 "$ROUNDS"); do
  for t in 1 2; do
    rm -rf "$work/cache"
    time_run main "threads$t" "$round" "$design" -- \
      "$GROOVE" optimize --verify --threads "$t" --out "$work/design.json" --cache-dir "$work/cache" --json
  done
  for t in 1 2; do
    time_run estimate "threads$t" "$round" "$estimate" -- \
      "$GROOVE" simulate --phi 0 --error-estimate --threads "$t" --json
  done
  for c in "1 1" "1 2" "2 2"; do
    set -- $c
    rm -rf "$work/sw"
    time_run sweep "jobs$1_threads$2" "$round" "$index" -- \
      "$GROOVE" sweep --config "$work/sweep.toml" --out "$work/sw" --jobs "$1" --threads "$2"
  done
done

python3 - "$csv" "$OUT/summary.json" "$version" <<'PY'
import csv, json, statistics, sys, platform, os
rows = list(csv.DictReader(open(sys.argv[1])))
def runs(job, config): return [r for r in rows if r["job"] == job and r["config"] == config]
def med(job, config): return statistics.median(float(r["wall_s"]) for r in runs(job, config))
def same(job, a, b): return len({r["result"] for r in runs(job, a) + runs(job, b)}) == 1
s = {"version": sys.argv[3], "cores": os.cpu_count(), "rounds": len(runs("main", "threads1")),
     "main": {"threads1_s": med("main", "threads1"), "threads2_s": med("main", "threads2"),
              "same_design": same("main", "threads1", "threads2"), "result": runs("main", "threads1")[0]["result"]},
     "estimate": {"threads1_s": med("estimate", "threads1"), "threads2_s": med("estimate", "threads2"),
                  "same_digits": same("estimate", "threads1", "threads2")},
     "sweep": {"jobs1_threads1_s": med("sweep", "jobs1_threads1"), "jobs1_threads2_s": med("sweep", "jobs1_threads2"),
               "jobs2_threads2_s": med("sweep", "jobs2_threads2"),
               "same_digits": same("sweep", "jobs1_threads1", "jobs2_threads2") and same("sweep", "jobs1_threads1", "jobs1_threads2")}}
s["main"]["speedup"] = s["main"]["threads1_s"] / s["main"]["threads2_s"]
s["estimate"]["speedup"] = s["estimate"]["threads1_s"] / s["estimate"]["threads2_s"]
s["sweep"]["speedup_vs_jobs1_threads1"] = s["sweep"]["jobs1_threads1_s"] / s["sweep"]["jobs2_threads2_s"]
s["sweep"]["speedup_vs_jobs1_threads2"] = s["sweep"]["jobs1_threads2_s"] / s["sweep"]["jobs2_threads2_s"]
json.dump(s, open(sys.argv[2], "w"), indent=2)
print(json.dumps(s, indent=2))
PY
