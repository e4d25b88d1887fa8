#!/usr/bin/env bash
# Records a live host with plexus record and reads the file with the libraries Foxglove uses
# (scripts/check-recording.sh). Exit 77 (skipped) where Node.js or the npm registry is missing.
# DDS domain 88.
set -euo pipefail
plexus="$1"; example="$2"; check="$3"
work="$(mktemp -d)"
trap 'kill "$host" 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$work"' EXIT
"$plexus" run "$example" --domain 88 --duration 60 --output-dir "$work" >"$work/host.log" 2>&1 &
host=$!
"$plexus" record -a -o "$work/run.mcap" --duration 3 --domain 88 --timeout 30 \
  --expect 'topics>=5' --expect 'messages>=100'
"$check" "$work/run.mcap"
