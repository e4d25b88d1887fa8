#!/usr/bin/env bash
# Table III of the PneuNet study in simulation, in one command (tools/pneunet_campaign/README.md):
# installs what is missing, builds the campaign, tunes the PID (full range and each subrange),
# runs {ordinary, piecewise, fuzzy} x {manual, automatic} x 7 frequencies x 25 trials on two
# cores, draws Figs. 6-10 and prints the table. Every argument goes to pneunet_campaign:
#
#   scripts/pneunet-campaign.sh [--trials 25] [--output-dir out/pneunet_campaign] [--help] ...
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/campaign.sh
run_campaign pneunet_campaign out/pneunet_campaign tools/pneunet_campaign/plots.py campaign -- "$@"
