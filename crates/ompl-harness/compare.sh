#!/usr/bin/env bash
# Optional: hitch against OMPL 1.5 on the car problems of scenarios/families,
# with the same worlds and the same collision certificate (the C ABI of
# hitch-ompl-harness). Never run by CI.
#
#   crates/ompl-harness/compare.sh [OUT_DIR]
#
# Per car problem, one after the other in one program (ompl_families, so
# that hitch and OMPL are timed by the same clocks under the same load):
# hitch's methods through the harness library, OMPL RRTConnect +
# simplifySolution() and OMPL RRT*. Then `hitch-probe families report` on
# the same problems (hitch's own report, wall clock, its car limit HITCH_WALL
# so that it cuts no run the table above lets finish), unless PROBE=0.
#
# Environment: METHODS (hitch methods, default `laumond,hybrid-a*`: the car
# default of `hitch plan` and Hybrid A*), SEED (default 0), CAR_LIMIT (the
# success limit in CPU seconds for every planner and RRTConnect's search
# budget, default 2, the family report's), RRTSTAR_SECONDS (RRT*'s CPU
# seconds, default 1), HITCH_WALL (hitch's own wall-clock time limit in
# ompl_families, default 8 s, so that a loaded machine does not cut hitch's
# work short of 2 CPU seconds either), JOBS (streams of problems run at
# once, default 2: times are CPU seconds, so streams do not change them
# beyond cache effects), FAMILY (one family only), LIMIT (the first N car problems
# of each family), RERUN_WALL (default 60 s: a hitch run that its wall limit
# cut before CAR_LIMIT CPU seconds, which happens on a loaded machine, is
# run again with this wall limit and its row replaced), PROBE (1: also run
# the probe).
#
# Writes OUT_DIR (default target/ompl-compare)/runs.csv (one row per run),
# hitch.json (the probe's --json), table.md (the per-family comparison,
# also printed).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
cd "$repo"
out="${1:-$repo/target/ompl-compare}"
methods="${METHODS:-laumond,hybrid-a*}"
seed="${SEED:-0}"
car_limit="${CAR_LIMIT:-2}"
rrtstar_seconds="${RRTSTAR_SECONDS:-1}"
hitch_wall="${HITCH_WALL:-8}"
jobs="${JOBS:-2}"
rerun_wall="${RERUN_WALL:-60}"
probe="${PROBE:-1}"
limit="${LIMIT:-1000000}"
mkdir -p "$out"

if [ ! -d /usr/include/ompl-1.5 ] || ! command -v g++ >/dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libompl-dev g++
fi

cargo build --release -q -p hitch-ompl-harness -p hitch-probe
target="${CARGO_TARGET_DIR:-$repo/target}/release"
g++ -O2 -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 \
  "$here/cpp/ompl_families.cpp" -o "$out/ompl_families" \
  -L"$target" -lhitch_ompl_harness -lompl -Wl,-rpath,"$target"

# The car problems only, as a family root for the probe: links to the
# committed files (and to the maps they name, relative to their directory).
root="$out/families-car"
rm -rf "$root"
families=$(ls scenarios/families)
[ -n "${FAMILY:-}" ] && families="$FAMILY"
for fam in $families; do
  mkdir -p "$root/$fam"
  for f in "scenarios/families/$fam"/*; do
    case "$f" in
      *-trailer-*.toml) ;;
      *) ln -s "$repo/$f" "$root/$fam/" ;;
    esac
  done
done

echo "uptime at start: $(uptime)"
header="problem,planner,seed,solved,length,cpu_seconds,wall_seconds,cusps,ompl_length,certified,states"
for fam in $families; do ls "$root/$fam"/*.toml | head -n "$limit"; done > "$out/problems.txt"
run_stream() { # every JOBS-th problem from the k-th
  local k=$1 i=0
  while read -r f; do
    if [ $((i % jobs)) -eq "$k" ]; then
      for m in ${methods//,/ }; do
        "$out/ompl_families" "hitch:$m" "$car_limit" "$seed" "$f" "$hitch_wall"
      done
      "$out/ompl_families" rrtconnect "$car_limit" "$seed" "$f"
      "$out/ompl_families" rrtstar "$rrtstar_seconds" "$seed" "$f"
    fi
    i=$((i + 1))
  done < "$out/problems.txt" > "$out/runs.$k.csv"
}
pids=()
for k in $(seq 0 $((jobs - 1))); do
  run_stream "$k" &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
{ echo "$header"; cat "$out"/runs.*.csv; } > "$out/runs.csv"
rm -f "$out"/runs.*.csv
echo "OMPL and hitch runs done: $(uptime)"

# hitch runs cut by their wall limit before CAR_LIMIT CPU seconds: again.
python3 - "$out/runs.csv" "$hitch_wall" "$car_limit" > "$out/cut.txt" <<'PY'
import csv, sys
for r in csv.DictReader(open(sys.argv[1])):
    if (r["planner"].startswith("hitch:") and r["solved"] != "1"
            and float(r["wall_seconds"]) >= 0.95 * float(sys.argv[2])
            and float(r["cpu_seconds"]) < float(sys.argv[3])):
        print(r["problem"], r["planner"])
PY
echo "hitch runs cut by the wall limit: $(wc -l < "$out/cut.txt"), again with $rerun_wall s"
: > "$out/reruns.csv"
while read -r problem planner; do
  f=$(grep "/$problem.toml\$" "$out/problems.txt")
  "$out/ompl_families" "$planner" "$car_limit" "$seed" "$f" "$rerun_wall" >> "$out/reruns.csv"
done < "$out/cut.txt"
python3 - "$out/runs.csv" "$out/reruns.csv" <<'PY'
import sys
again = {tuple(l.split(",")[:2]): l for l in open(sys.argv[2])}
lines = [again.get(tuple(l.split(",")[:2]), l) for l in open(sys.argv[1])]
open(sys.argv[1], "w").writelines(lines)
PY
json_arg=()
if [ "$probe" = 1 ]; then
  "$target/hitch-probe" families report --root "$root" ${FAMILY:+--family "$FAMILY"} \
    --methods "$methods" --seed "$seed" --car-limit "$hitch_wall" --limit "$limit" \
    --json "$out/hitch.json" > "$out/hitch.txt"
  json_arg=(--probe "$out/hitch.json")
fi
echo "uptime at end: $(uptime)"

wall_used="$hitch_wall"
[ -s "$out/cut.txt" ] && wall_used="$rerun_wall"
python3 "$here/compare.py" "$out/runs.csv" --limit "$car_limit" --hitch-wall "$wall_used" "${json_arg[@]}" | tee "$out/table.md"
