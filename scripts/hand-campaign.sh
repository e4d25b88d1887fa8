#!/usr/bin/env bash
# The hand paper's experiments in simulation, in one command (tools/hand_campaign/README.md):
# installs what is missing, builds the campaign, runs Test Rows 1 and 2 (the MEKF and the BNO055's
# fusion per placement and seed, with and without plausibility checks) and the tracking cases
# with and without anti-windup on two cores, draws the figures and prints the table. Every
# argument goes to hand_campaign:
#
#   scripts/hand-campaign.sh [--quick] [--placements palm_down] [--output-dir DIR] [--help] ...
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/lib/campaign.sh
run_campaign hand_campaign out/hand_campaign tools/hand_campaign/plots.py -- "$@"
