#!/usr/bin/env bash
# The browser check of hitch's figures: installs Chromium (Debian's
# package) when it is missing, then renders every docs/figures/*.svg and a
# fresh figure of every drawing subcommand headless and compares each with
# resvg's rendering (tests/cli_browser.rs). Not part of .ci/run: the
# install alone takes minutes. Run from anywhere: bash tests/browser/check.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
chromium=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chromium" ]; then
  echo "browser check: installing chromium"
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y chromium
  chromium=$(command -v chromium)
fi
"$chromium" --version
HITCH_CHROMIUM="$chromium" cargo test --release --test cli_browser -- --nocapture
