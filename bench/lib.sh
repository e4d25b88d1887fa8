# Shared by bench/run.sh and bench/soak.sh (sourced, not run).
#
#   PLEXUS_BENCH_BUILD_DIR  build tree (default: build-bench at the repository root)
#   PLEXUS_BENCH_NO_BUILD=1 use the binaries as they are; otherwise the tree is configured in
#                           Release and brought up to date first (a no-op when it is)

bench_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bench_build="${PLEXUS_BENCH_BUILD_DIR:-$bench_root/build-bench}"
plexus_bin="$bench_build/bin/plexus"
bench_bin="$bench_build/bench"

# bench_ensure_build [soak]: builds, then checks that the binaries are there (only the host and
# the plugin for the soak test).
bench_ensure_build() {
  if [[ "${PLEXUS_BENCH_NO_BUILD:-0}" != 1 ]]; then
    local type=""
    if [[ -f "$bench_build/CMakeCache.txt" ]]; then
      type="$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$bench_build/CMakeCache.txt")"
    fi
    if [[ "$type" != Release ]]; then
      cmake -S "$bench_root" -B "$bench_build" -DCMAKE_BUILD_TYPE=Release \
        -DPLEXUS_BUILD_BENCHMARKS=ON >/dev/null
    fi
    cmake --build "$bench_build" -j"$(nproc)" --target plexus_cli plexus_std plexus_bench \
      plexus_micro_bench control_bench hand_cycle_bench raw_pingpong bare_loop wake_latency raw_soak pneunet_campaign \
      >"$bench_build/bench-build.log" 2>&1 || {
      tail -30 "$bench_build/bench-build.log" >&2
      echo "bench: build failed (log: $bench_build/bench-build.log)" >&2
      return 1
    }
  fi
  local missing=0 binaries=("$plexus_bin" "$bench_build/lib/plexus/plugins/libplexus_bench.so")
  if [[ "${1:-}" != soak ]]; then
    binaries+=("$bench_bin/plexus_micro_bench" "$bench_bin/control_bench" "$bench_bin/hand_cycle_bench" "$bench_bin/raw_pingpong" "$bench_bin/bare_loop"
               "$bench_bin/wake_latency" "$bench_build/bin/pneunet_campaign")
  fi
  for binary in "${binaries[@]}"; do
    [[ -x "$binary" || -f "$binary" ]] || { echo "bench: missing $binary" >&2; missing=1; }
  done
  return "$missing"
}

# One line naming the machine, its load, the time and the commit, for the report.
bench_note_machine() {
  echo "machine: $(nproc) CPUs, $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)," \
       "kernel $(uname -r), load $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%Y-%m-%dT%H:%M:%SZ)," \
       "commit $(git -C "$bench_root" rev-parse --short HEAD 2>/dev/null || echo unknown)" \
       "$(git -C "$bench_root" diff --quiet HEAD -- core 2>/dev/null || echo '(core/ has uncommitted changes)')"
}
