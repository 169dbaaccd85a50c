#!/usr/bin/env bash
# Fuzz every target of hitch for N minutes each (default 10), one at a time
# (-jobs=1), on the committed corpus (fuzz/corpus/<target>, grown in place).
# Installs what it needs: a nightly toolchain (rustup) and cargo-fuzz.
# Usage: fuzz/run.sh [minutes] [target...]
set -euo pipefail
cd "$(dirname "$0")"
minutes="${1:-10}"
shift || true
rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
cargo +nightly fuzz --version >/dev/null 2>&1 || cargo install cargo-fuzz --locked
targets=("$@")
if [ "${#targets[@]}" -eq 0 ]; then
    mapfile -t targets < <(cargo +nightly fuzz list)
fi
cargo +nightly fuzz build -O "${targets[@]/#/}" 2>/dev/null || cargo +nightly fuzz build -O
# -timeout: an input running longer is a finding (a hang); 1 s by default.
# On a machine loaded by other work the timer is wall-clock, so pass a larger
# FUZZ_TIMEOUT there (e.g. FUZZ_TIMEOUT=10) or every slow-to-schedule input
# is reported as a hang.
timeout="${FUZZ_TIMEOUT:-1}"
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t"
    echo "== $t: $minutes min"
    # One process (no -jobs: with -jobs libFuzzer writes its output, and the
    # final stats, to fuzz-N.log instead of this log).
    cargo +nightly fuzz run -O "$t" "corpus/$t" -- \
        -max_total_time=$((minutes * 60)) -timeout="$timeout" \
        -rss_limit_mb=2048 -print_final_stats=1 2>&1 | tee "logs-$t.txt" | grep -E '^(stat::|==|INFO: Running|SUMMARY|Done)' || true
done
