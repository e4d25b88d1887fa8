#!/usr/bin/env bash
# The soft-neck paper's experiments in simulation, in one command (tools/neck_campaign/README.md):
# installs what is missing, builds the campaign, runs the motor step, section 6's open loop and
# Fig. 14's identification per payload, section 7.3's closed-loop steps per payload and
# orientation on two cores, draws the figures and prints the table. Every argument goes to
# neck_campaign:
#
#   scripts/neck-campaign.sh [--payloads 0,500,1000] [--output-dir out/neck_campaign] [--help] ...
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
build_dir="${PLEXUS_BUILD_DIR:-build}"
# Debian's interpreter, which has python3-matplotlib, whatever else (pyenv, a venv) is first on PATH.
python=/usr/bin/python3
cmake -S . -B "$build_dir" >/dev/null
cmake --build "$build_dir" -j"$(nproc)" --target neck_campaign >/dev/null
campaign="$build_dir/bin/neck_campaign"

# The plots and the table need to know where the campaign writes: --output-dir is taken out of
# the arguments and passed on once.
output_dir=out/neck_campaign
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
start=$(date +%s.%N)
"$campaign" --output-dir "$output_dir" "${passed[@]}"
echo "plots:"
"$python" tools/neck_campaign/plots.py "$output_dir" | sed 's/^/  /'
printf 'campaign and plots: %.1f s\n\n' "$(echo "$(date +%s.%N) - $start" | bc)"
cat "$output_dir/table.md"
