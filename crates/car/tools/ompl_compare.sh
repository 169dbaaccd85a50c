#!/usr/bin/env bash
# Optional: hitch-car against OMPL 1.5 on the same seeded queries, alternating
# three times. Needs Debian's libompl-dev and g++ (apt-get install
# libompl-dev g++); never run by CI.
set -euo pipefail
cd "$(dirname "$0")/.."
g++ -O2 -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 tools/ompl_bench.cpp -o /tmp/hitch_ompl_bench -lompl
cargo build --release -q -p hitch-probe
bin="${CARGO_TARGET_DIR:-../../target}/release/hitch-probe"
"$bin" car rate   # with the interleaved dubins_paths ratio
for i in 1 2 3; do
  "$bin" car rate --quick
  /tmp/hitch_ompl_bench
done
/tmp/hitch_ompl_bench tests/data/car_oracle.csv | tail -1
