#!/usr/bin/env bash
# (g) Speed of the PneuNet campaign (tools/pneunet_campaign; docs/performance.md): the whole of
# Table III in simulation (4 tunings, then 6 controllers x 7 frequencies x 25 trials) with one
# and with two worker threads, interleaved. bench/run.sh runs it; run alone, it builds (lib.sh)
# and prints its section of the report.
#
#   bench/pneunet_campaign.sh
#   env: BENCH_REPS (3)       repetitions of each worker count
#        CAMPAIGN_TRIALS (25) trials per controller and frequency
#        BENCH_OUT            output directory (default: a new /tmp/plexus_bench.*); one line per
#                             run is appended to its results.txt
set -euo pipefail
source "$(dirname "$0")/lib.sh"

reps="${BENCH_REPS:-3}"
trials="${CAMPAIGN_TRIALS:-25}"
standalone=0
[[ -n "${BENCH_OUT:-}" ]] || standalone=1
out="${BENCH_OUT:-$(mktemp -d /tmp/plexus_bench.XXXXXX)}"
mkdir -p "$out"
results="$out/results.txt"
if ((standalone)); then
  bench_ensure_build
  bench_note_machine | tee "$out/machine.txt"
fi

run_campaign() {
  local jobs="$1" dir start end rc=0 summary
  dir="$(mktemp -d "$out/campaign.XXXXXX")"
  start=$(date +%s%N)
  "$bench_build/bin/pneunet_campaign" --trials "$trials" --jobs "$jobs" --output-dir "$dir" \
    >"$dir/run.log" 2>&1 || rc=$?
  end=$(date +%s%N)
  # "pneunet_campaign: 4 tunings in 1.97 s; 1050 trials in 8.68 s on 2 workers (121.0 trials/s,
  # 16.5 ms per trial)"
  summary="$(sed -n 's/^pneunet_campaign: [0-9]* tunings in \([0-9.]*\) s; \([0-9]*\) trials in \([0-9.]*\) s on .* workers ([0-9.]* trials\/s, \([0-9.]*\) ms per trial)$/tuning_s=\1 trials=\2 trials_s=\3 per_trial_ms=\4/p' "$dir/run.log")"
  echo "campaign.jobs$jobs wall_ns=$((end - start)) ${summary:-trials=0} exit=$rc" >>"$results"
  rm -rf "$dir"
}
echo "bench: (g) PneuNet campaign, $trials trials, 1 and 2 workers"
for ((rep = 1; rep <= reps; ++rep)); do
  run_campaign 1
  run_campaign 2
done
if ((standalone)); then
  python3 "$bench_root/bench/summarize.py" "$out" campaign | tee "$out/report.md"
fi
