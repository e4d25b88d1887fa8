#!/usr/bin/env bash
# Table III of the PneuNet study in simulation, in one command (tools/pneunet_campaign/README.md):
# installs what is missing, builds the campaign, tunes the PID (full range and each subrange),
# runs {ordinary, piecewise, fuzzy} x {manual, automatic} x 7 frequencies x 25 trials on two
# cores, draws Figs. 6-10 and prints the table. Every argument goes to pneunet_campaign:
#
#   scripts/pneunet-campaign.sh [--trials 25] [--output-dir out/pneunet_campaign] [--help] ...
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
build_dir="${PLEXUS_BUILD_DIR:-build}"
# Debian's interpreter, which has python3-matplotlib, whatever else (pyenv, a venv) is first on PATH.
python=/usr/bin/python3
cmake -S . -B "$build_dir" >/dev/null
cmake --build "$build_dir" -j"$(nproc)" --target pneunet_campaign >/dev/null
campaign="$build_dir/bin/pneunet_campaign"

# The plots and the table need to know where the campaign writes: --output-dir is taken out of
# the arguments and passed on once.
output_dir=out/pneunet_campaign
passed=()
while (($#)); do
  case "$1" in
    --help | -h) exec "$campaign" --help ;;
    --output-dir) output_dir="${2:?--output-dir needs a directory}"; shift ;;
    --output-dir=*) output_dir="${1#--output-dir=}" ;;
    *) passed+=("$1") ;;
  esac
  shift
done
"$campaign" --output-dir "$output_dir" "${passed[@]}"
echo "plots:"
"$python" tools/pneunet_campaign/plots.py campaign "$output_dir" | sed 's/^/  /'
echo
cat "$output_dir/table.md"
