#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job: the PneuNet stack in simulation, the
# fuzzy PID on the simulated actuator (configs/pneunet/fuzzy_pid.xml) for 60 s of lockstep time.
# Prints its tracking error, metric (7) of the PneuNet study as the test runner's expect_error
# measures it, and where the recordings and the plot of reference against angle went. Arguments
# go to `plexus test` (e.g. --set reference.frequency=0.5).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
build_dir="${PLEXUS_BUILD_DIR:-build}"
# Debian's interpreter, which has python3-matplotlib, whatever else (pyenv, a venv) is first on PATH.
python=/usr/bin/python3
cmake -S . -B "$build_dir" >/dev/null  # a new tree is RelWithDebInfo (CMakeLists.txt)
cmake --build "$build_dir" -j"$(nproc)" --target plexus_cli plexus_std plexus_pneunet
output_dir="${PLEXUS_OUTPUT_DIR:-out/pneunet}"
mkdir -p "$output_dir"
# One lockstep run that both records (the graph's std/CsvRecorder) and measures, after a 5 s
# lead-in from rest; the bound is the actuator's whole range, so the test only reports.
cat >"$output_dir/main_job.test.xml" <<XML
<test name="pneunet_main_job" graph="$PWD/configs/pneunet/fuzzy_pid.xml" duration="60">
  <expect_error topic="angle" field="value" reference_topic="reference" metric="mean_abs"
                max="90" from="5"/>
</test>
XML
report="$("$build_dir/bin/plexus" test "$output_dir/main_job.test.xml" --output-dir "$output_dir" "$@")" || {
  echo "$report" >&2
  exit 1
}
error="$(sed -n 's/.*expect_error angle.value: .* is \([-0-9.e+]*\) (.*/\1/p' <<<"$report")"
"$python" tools/pneunet_campaign/plots.py response "$output_dir" "$output_dir/response.png" \
  --title "fuzzy PID (configs/pneunet/fuzzy_pid.xml): E = $(printf '%.2f' "$error") deg" >/dev/null
printf 'PneuNet stack, fuzzy PID, 60 s simulated: tracking error %.2f deg\n' "$error"
echo "  (metric (7) of the PneuNet study: mean |reference - angle| over 5-60 s, sensor angle)"
echo "recordings: $output_dir/{reference,angle,duty}.csv"
echo "plot: $output_dir/response.png"
