#!/usr/bin/env bash
# Builds Plexus with the sanitizers and runs its tests under them (docs/testing.md, "Sanitizers").
#
#   scripts/sanitize.sh [asan|tsan|all]     (default: all)
#
#   asan  build-asan: AddressSanitizer + UndefinedBehaviorSanitizer (+ LeakSanitizer), everything
#         (libraries, plugins, tools, tests); the whole suite.
#   tsan  build-tsan: ThreadSanitizer; the tests of the runtime, the CAN buses, the CLI and
#         `plexus test` (tests/core/runtime, tests/core/can, tests/cli, tests/testrun).
#
# Every process writes its reports to a file of its own (log_path, one per pid) under
# build-<mode>/sanitizer-logs, so the reports of the `plexus` processes the tests start are kept
# too; the summary at the end reads them all. Suppressions: tools/sanitizers/ (each one says why it
# is not ours). Exits non-zero on a test failure or on any report that no suppression covers.
#
# PLEXUS_SANITIZE_JOBS: parallel jobs for build and ctest (default: nproc).
# PLEXUS_SANITIZE_CTEST_ARGS: more ctest arguments, e.g. "-R Executor".
set -euo pipefail
cd "$(dirname "$0")/.."
source_dir="$(pwd)"
mode="${1:-all}"
case "$mode" in
  asan | tsan | all) ;;
  *) echo "usage: $0 [asan|tsan|all]" >&2; exit 2 ;;
esac
jobs="${PLEXUS_SANITIZE_JOBS:-$(nproc)}"
read -r -a extra_ctest_args <<<"${PLEXUS_SANITIZE_CTEST_ARGS:-}"
supp="$source_dir/tools/sanitizers"

./scripts/install-deps.sh
# g++ 12's sanitizer runtimes (Debian installs them with gcc-12; named in case they were removed).
packages=(libasan8 libubsan1 libtsan2)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "sanitize: installing ${missing[*]}"
  sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)

# sanitize_env <mode> <log dir>: the *SAN_OPTIONS for every process of that build, and the flags
# for the CMake projects the SDK tests configure from an installed build (CMake takes CXXFLAGS and
# LDFLAGS from the environment), whose programs load the sanitized libplexus.
sanitize_env() {
  local log_dir="$2"
  # Reports go to <log dir>/<kind>.<pid>; halt at the first one (suppressed ones do not halt).
  if [ "$1" = asan ]; then
    export ASAN_OPTIONS="log_path=$log_dir/asan:halt_on_error=1:detect_leaks=1:check_initialization_order=1:detect_stack_use_after_return=1:$(grep -v '^#' "$supp/asan.options" | paste -sd:)"
    export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=1"
    export UBSAN_OPTIONS="log_path=$log_dir/ubsan:halt_on_error=1:print_stacktrace=1"
    export CXXFLAGS="$asan_flags" CFLAGS="$asan_flags" LDFLAGS="$asan_flags"
  else
    export TSAN_OPTIONS="log_path=$log_dir/tsan:halt_on_error=1:second_deadlock_stack=1:print_suppressions=1:suppressions=$supp/tsan.supp"
    export CXXFLAGS="$tsan_flags" CFLAGS="$tsan_flags" LDFLAGS="$tsan_flags"
  fi
}

asan_flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
tsan_flags="-fsanitize=thread"
# The ThreadSanitizer subset: the test directories, and the targets they need (their add_dependencies
# bring the host, the std plugin, the test plugins and dds_peer). Not tests/interop: it asserts
# that a reliable 100 Hz stream between wall-clock processes arrives without a gap, which TSan's
# slowdown breaks on a loaded machine, and Cyclone's side of it is not instrumented anyway; the
# Plexus side is the one the CLI tests run (docs/testing.md, "Sanitizers").
tsan_test_dirs=(tests/core/runtime tests/core/can tests/cli tests/testrun plugins/hand/bno055
  plugins/hand/sensor_hub plugins/hand/valve_terminal)
tsan_targets=(executor_test plugin_loader_test host_test step_record_test periodic_schedule_test
  parameter_service_test param_command_test dds_bridge_test
  # the CAN buses: the shared-memory ring is read and written by several threads and processes
  can_virtual_bus_test can_candump_bus_test can_candump_format_test can_cannelloni_bus_test
  can_open_test can_socketcan_bus_test can_url_options_test cannelloni_peer
  plexus_cli_test topic_command_test node_command_test record_command_test play_command_test
  arguments_test component_docs_test interface_command_test json_writer_test
  fault_test dds_peers_test sim_time_test can_command_test canopen_udp_test
  canopen_check_test neck_udp_test partition_test discovery_test launch_command_test
  test_file_test assertions_test runner_test report_test test_command_test launch_test
  # the hand's drivers against their simulated devices (a link thread each, on a pty or UDP), and
  # the other tests of their folders, which ctest runs with them
  plexus_hand_bno055_driver_test plexus_hand_bno055_uart_component_test
  plexus_hand_bno055_uart_device_test plexus_hand_bno055_registers_test plexus_hand_bno055_uart_test
  plexus_hand_bno055_model_test plexus_hand_simulated_bno055_test plexus_hand_sensor_hub_test
  plexus_hand_hub_protocol_test plexus_hand_hub_clock_test plexus_hand_bno055_source_test
  plexus_hand_hub_firmware_test plexus_hand_valve_terminal_test plexus_hand_valve_protocol_test
  plexus_hand_pressure_sensor_test plexus_hand_terminal_model_test plexus_hand_host_session_test
  # plugin_readmes_match_plexus_plugins describes these plugins' types too
  plexus_pneunet plexus_orientation plexus_canopen_plugin plexus_ipos_sim plexus_neck plexus_hand)
# Left out of tests/cli under TSan (not built, not run): tests whose wall-clock bounds assume native
# speed of several plexus processes at once: the links test (a lost host noticed within three
# leases), the security test (secured discovery of four processes across namespaces) and the hand's
# hardware graph (a count of estimates in its last 5 s). Their threads are the host's and the DDS
# bridge's, which partition_test and dds_peers_test run under TSan.
tsan_excluded='^(Links|Security|HandHardwareTest)[.]|^(links|security|hand_hardware)_test_NOT_BUILT$'

status=0
for m in asan tsan; do
  [ "$mode" = all ] || [ "$mode" = "$m" ] || continue
  build_dir="build-$m"
  log_dir="$source_dir/$build_dir/sanitizer-logs"
  flags_var="${m}_flags"
  rm -rf "$log_dir"
  mkdir -p "$log_dir"
  # The build runs test programs too (gtest_discover_tests lists their tests), so it gets the options.
  sanitize_env "$m" "$log_dir"
  started=$(date +%s)
  # -O1: what the sanitizers' authors advise (fast enough, exact stacks), and half the compile time
  # of -O2; -g1: line tables, all that file:line in a report needs. Assertions stay on.
  cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Debug -DPLEXUS_BUILD_BENCHMARKS=OFF \
    "${launcher[@]}" -DCMAKE_CXX_FLAGS="${!flags_var}" -DCMAKE_C_FLAGS="${!flags_var}" \
    -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DCMAKE_C_FLAGS_DEBUG="-O1 -g1"
  if [ "$m" = asan ]; then
    cmake --build "$build_dir" -j"$jobs"
  else
    cmake --build "$build_dir" -j"$jobs" --target "${tsan_targets[@]}"
  fi
  built=$(date +%s)
  preload=()
  if [ "$m" = tsan ]; then
    # TSan does not see locks taken by pthread_mutex_clocklock without it (the file says why).
    gcc -shared -fPIC -O1 -o "$build_dir/libtsan_clocklock.so" "$supp/tsan_clocklock.c"
    preload=(env "LD_PRELOAD=$source_dir/$build_dir/libtsan_clocklock.so")
  fi
  test_dirs=("$build_dir")
  [ "$m" = tsan ] && test_dirs=("${tsan_test_dirs[@]/#/$build_dir/}")
  ctest_log="$build_dir/sanitizer-ctest.log"
  : >"$ctest_log"
  for dir in "${test_dirs[@]}"; do
    exclude=()
    [ "$m" = tsan ] && exclude=(-E "$tsan_excluded")
    "${preload[@]}" ctest --test-dir "$dir" --output-on-failure -j"$jobs" --timeout 600 "${exclude[@]}" "${extra_ctest_args[@]}" \
      2>&1 | tee -a "$ctest_log" || true
  done
  finished=$(date +%s)
  echo "sanitize: $m: build $((built - started)) s, tests $((finished - built)) s"
  python3 tools/sanitizers/summarize.py --mode "$m" --source-dir "$source_dir" \
    --ctest-log "$ctest_log" "$log_dir" || status=1
done
exit "$status"
