#!/usr/bin/env bash
# CI of the Python bindings: one release wheel built by `pip install
# ./crates/python` (maturin from PyPI through the PEP 517 backend) in a fresh
# virtual environment, the test tools from PyPI, then the pytest suite. The
# bit-for-bit tests compare with the `hitch` command line, built here if it
# is missing.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/venv"
py="$work/venv/bin/python"
"$py" -m pip install --quiet --disable-pip-version-check ./crates/python
"$py" -m pip install --quiet --disable-pip-version-check pytest numpy scipy mypy

cargo build --quiet --release --bin hitch
cd crates/python
HITCH_BIN="$root/target/release/hitch" "$py" -m pytest -q -p no:cacheprovider tests
