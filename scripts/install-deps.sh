#!/usr/bin/env bash
# Installs the Debian 12 packages Plexus builds and tests with; does nothing when all are present.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libtinyxml2-dev libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev  # YAML values of `plexus topic pub` and `topic echo`
  zlib1g-dev  # CRC-32 of MCAP recordings (`plexus record`)
  libmd-dev  # MD5 of DDS key hashes (libplexus_reflect)
  graphviz  # `plexus graph` renders SVG with dot when it is installed (tested where it is)
  cyclonedds-dev cyclonedds-tools  # the interoperability test peer (tests/interop)
  python3  # bench/summarize.py
  openssl  # `plexus security`: keys, certificates and S/MIME-signed DDS Security documents
  iproute2 nftables  # machines as network namespaces in the tests across hosts (tests/support/netns.h)
  clang-format  # scripts/check-format.sh, which CI runs
  python3-matplotlib  # the PneuNet plots (scripts/run-example.sh, scripts/pneunet-campaign.sh)
  arduino-core-avr arduino-mk gcc-avr avr-libc  # the sketches, for their boards (scripts/build-firmware.sh)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
