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
source scripts/lib/campaign.sh
run_campaign neck_campaign out/neck_campaign tools/neck_campaign/plots.py -- "$@"
