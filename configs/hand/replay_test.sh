#!/bin/sh
# The replay test (ctest replay/configs/hand/replay.xml): records the IMU topics of a short
# simulated run (recording.xml, paced at real time, its estimators' joint angles to CSV), plays
# the recording into replay.xml on the wall clock, and compares the replay's joint angles with
# the original's, row by row by stamp. The filters time their updates by the samples' stamps,
# which play keeps byte for byte, so a replay gives the original's estimates exactly, unless a
# sample comes so late on the wall clock that its instant closes without it (the palm's next
# sample closes it; the gyroscope rule then stands in) and the filter's state drifts from there.
# Asserted: every original estimate back but for at most 2 % of the rows (the last instant: over
# DDS one whose samples come in different ticks closes with the palm's next sample, and the
# recording has none after it), and none more than 0.5 deg (0.0087 rad, the closed loop's own
# steady-state bound) off; how many are equal (1e-9 rad) is printed. Measured: 249 of 250, all
# 249 equal on a quiet machine; under a parallel ctest one instant re-paired at 2.83 s, and the
# 116 estimates after it drifted by at most 0.005 rad. The DDS domain is 196, used by no other
# test.
# Usage: replay_test.sh PLEXUS CONFIG_DIR WORK_DIR DOMAIN
set -eu
plexus=$1 dir=$2 work=$3 domain=$4
rm -rf "$work" && mkdir -p "$work"

# 2.5 s of samples (4 s, the first 1.5 silent) at 100 Hz from eleven sensors: 2750, every one.
# The recorder stops 10 s after the first sample, 7.5 s after the last one is written: no
# signal that could cut the last ones off; --expect fails the test if one is missing.
"$plexus" record 'hand/imu/*' -o "$work/hand.mcap" --domain "$domain" --duration 10 \
  --timeout 60 --expect 'messages==2750' &
recorder=$!
"$plexus" run "$dir/recording.xml" --sim --rate 1 --duration 4 --domain "$domain" \
  --output-dir "$work/original" --set hand.silent_sensor=all --set hand.silent_start=0 \
  --set hand.silent_duration=1.5 >"$work/original.log" 2>&1
wait "$recorder"

# 20 s on the wall clock: the play below (5 s at half speed) starts within a few seconds.
"$plexus" run "$dir/replay.xml" --domain "$domain" --duration 20 --output-dir "$work/replayed" \
  >"$work/replayed.log" 2>&1 &
replay=$!
# Played only once the replay graph steps (its host's first diagnostics sample): samples queued
# before would come to the filters in one burst, more than their pairing history holds.
"$plexus" topic echo plexus/diagnostics --once --timeout 20 --domain "$domain" >/dev/null
"$plexus" play "$work/hand.mcap" --topics 'hand/imu/*' --wait-readers 1 --timeout 20 \
  --rate 0.5 --domain "$domain" --quiet
wait "$replay"

awk -F, '
  FNR == 1 { next }
  NR == FNR { original[$2] = $0; rows++; next }
  ($2 in original) {
    matched++
    split(original[$2], o, ",")
    row = 0
    for (i = 4; i <= 15; i++) {
      if (o[i] == "nan" && $i == "nan") continue
      d = o[i] - $i; if (d < 0) d = -d
      if (d > row) row = d
    }
    if (row <= 1e-9) same++
    if (row > worst) worst = row
  }
  END {
    printf "original %d estimates, %d replayed with the same stamp, %d of them equal, " \
           "largest difference %.3g rad\n", rows, matched, same, worst
    exit !(rows > 0 && matched >= 0.98 * rows && worst <= 0.0087)
  }' "$work/original/recording/hand_joint_angles.csv" "$work/replayed/replay/hand_joint_angles.csv"
