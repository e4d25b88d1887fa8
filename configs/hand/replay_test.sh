#!/bin/sh
# The replay test (ctest replay/configs/hand/replay.xml): records the IMU topics of a short
# simulated run (recording.xml, paced at real time, its estimators' joint angles to CSV), plays
# the recording into replay.xml on the wall clock, and compares the replay's joint angles with
# the original's, row by row by stamp: every original estimate must come back, but for at most
# 2 % of the rows (the last instant: over DDS one whose samples come in different ticks closes
# with the palm's next sample, and the recording has none after it), and each DOF within 1e-9
# rad, as the filters time their updates by the samples' stamps, which play keeps byte for byte.
# Measured: 249 of 250, the largest difference 0 rad. The DDS domain is 196 (ctest), used by no
# other test.
# Usage: replay_test.sh PLEXUS CONFIG_DIR WORK_DIR DOMAIN
set -eu
plexus=$1 dir=$2 work=$3 domain=$4
rm -rf "$work" && mkdir -p "$work"

"$plexus" record 'hand/imu/*' -o "$work/hand.mcap" --domain "$domain" --timeout 30 &
recorder=$!
"$plexus" run "$dir/recording.xml" --sim --rate 1 --duration 4 --domain "$domain" \
  --output-dir "$work/original" --set hand.silent_sensor=all --set hand.silent_start=0 \
  --set hand.silent_duration=1.5 >"$work/original.log" 2>&1
sleep 1
kill -INT "$recorder"
wait "$recorder"

"$plexus" run "$dir/replay.xml" --domain "$domain" --duration 12 --output-dir "$work/replayed" \
  >"$work/replayed.log" 2>&1 &
replay=$!
"$plexus" play "$work/hand.mcap" --topics 'hand/imu/*' --wait-readers 1 --timeout 20 \
  --domain "$domain" --quiet
wait "$replay"

awk -F, '
  FNR == 1 { next }
  NR == FNR { original[$2] = $0; rows++; next }
  ($2 in original) {
    matched++
    split(original[$2], o, ",")
    for (i = 4; i <= 15; i++) {
      if (o[i] == "nan" && $i == "nan") continue
      d = o[i] - $i; if (d < 0) d = -d
      if (d > worst) worst = d
    }
  }
  END {
    printf "original %d estimates, %d replayed with the same stamp, largest difference %.3g rad\n",
           rows, matched, worst
    exit !(rows > 0 && matched >= 0.98 * rows && worst <= 1e-9)
  }' "$work/original/recording/hand_joint_angles.csv" "$work/replayed/replay/hand_joint_angles.csv"
