#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job: the example closed loop in simulated
# time, printing what ran and where its recordings went.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
build_dir="${PLEXUS_BUILD_DIR:-build}"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build_dir" -j"$(nproc)" --target plexus_cli plexus_std
output_dir="${PLEXUS_OUTPUT_DIR:-out/closed_loop}"
mkdir -p "$output_dir"
"$build_dir/bin/plexus" run configs/examples/closed_loop.xml --sim --duration 10 \
  --output-dir "$output_dir" "$@"
echo "recordings: $output_dir/"
