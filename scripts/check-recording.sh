#!/usr/bin/env bash
# Reads an MCAP recording with the libraries Foxglove uses (tools/recording_check/README.md).
# Exit codes: 0 read and decoded, 1 it could not be, 77 Node.js or the npm packages unavailable.
set -euo pipefail
if [ $# -ne 1 ]; then echo "usage: $0 FILE.mcap" >&2; exit 3; fi
root="$(cd "$(dirname "$0")/.." && pwd)"
work="${PLEXUS_RECORDING_CHECK_DIR:-$root/build/recording_check}"
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "check-recording: Node.js and npm are not installed; skipped" >&2
  exit 77
fi
mkdir -p "$work"
cp "$root/tools/recording_check/package.json" "$root/tools/recording_check/check.mjs" "$work/"
if [ ! -d "$work/node_modules/@mcap/core" ]; then
  if ! (cd "$work" && npm install --no-audit --no-fund --silent >"$work/npm.log" 2>&1); then
    echo "check-recording: npm could not install the packages (offline?); skipped; see $work/npm.log" >&2
    exit 77
  fi
fi
exec node "$work/check.mjs" "$1"
