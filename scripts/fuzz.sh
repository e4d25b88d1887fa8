#!/usr/bin/env bash
# Fuzzes the parsers with libFuzzer (docs/testing.md, "Fuzzing"):
#   scripts/fuzz.sh [--time SECONDS] [--jobs N] [--out DIR] [--save-corpus] [TARGET...]
# Installs clang-14 and its fuzzer runtime if missing, builds build-fuzz (clang, libFuzzer,
# AddressSanitizer, UndefinedBehaviorSanitizer), then runs each target (all by default) for
# SECONDS (default 60) on a copy of its seeds: its committed corpus and regression inputs, the
# repository's files of its format and what fuzz_seeds writes. N targets run at once (default 1;
# each uses one core). A run goes on after a crash, hang or out-of-memory input (libFuzzer's fork
# mode) and keeps each one in DIR/artifacts/<target>/ (DIR defaults to build-fuzz/run). At the
# end each corpus is minimised (-merge=1) into DIR/corpus/<target>, and --save-corpus copies that
# over tests/fuzz/corpus/<target>. Exits 1 when any target found a failing input.
set -euo pipefail
cd "$(dirname "$0")/.."

all_targets=(graph_loader test_file mcap_reader cdr_decoder idl_parser value_text rig_protocol
             candump_line cannelloni canopen_describe sdo_server sdo_client ipos_sim imu_protocol
             valve_protocol hub_protocol bno055_uart)
seconds=60
parallel=1
out=build-fuzz/run
save_corpus=0
targets=()
while (($#)); do
  case "$1" in
    --time) seconds="$2"; shift 2 ;;
    --jobs) parallel="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --save-corpus) save_corpus=1; shift ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *)
      if [[ " ${all_targets[*]} " != *" $1 "* ]]; then
        echo "fuzz.sh: no target $1; targets: ${all_targets[*]}" >&2
        exit 2
      fi
      targets+=("$1"); shift ;;
  esac
done
((${#targets[@]})) || targets=("${all_targets[@]}")

# Inputs longer than this are not generated: each format's largest useful input, with room.
declare -A max_len=([graph_loader]=16384 [test_file]=16384 [mcap_reader]=65536
                    [cdr_decoder]=8192 [idl_parser]=16384 [value_text]=8192 [rig_protocol]=4096
                    [candump_line]=8192 [cannelloni]=2048 [canopen_describe]=4096 [sdo_server]=4096
                    [sdo_client]=4096 [ipos_sim]=2048 [imu_protocol]=4096 [valve_protocol]=512
                    [hub_protocol]=4096 [bno055_uart]=1024)

./scripts/install-deps.sh
missing=()
for p in clang-14 libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "fuzz.sh: installing ${missing[*]}"
  sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# -O1 without NDEBUG: fast enough, and the code's assert()s stay on.
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-fuzz -DPLEXUS_FUZZ=ON -DPLEXUS_BUILD_TESTS=OFF -DPLEXUS_BUILD_BENCHMARKS=OFF \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" "${launcher[@]}" >/dev/null
cmake --build build-fuzz --target plexus_fuzz_all -j"$(nproc)"
bin=build-fuzz/tests/fuzz

# The repository's files of a target's format.
repository_seeds() {
  case "$1" in
    graph_loader) find configs tests bench examples -name '*.xml' ! -name '*.test.xml' ;;
    test_file) find configs tests -name '*.test.xml' ;;
    idl_parser) find idl tests bench examples plugins -name '*.idl' ;;
    candump_line) find plugins tests configs -name '*.log' ;;
  esac
}

rm -rf "$out"
mkdir -p "$out"/{seeds,work,corpus,artifacts,logs}
"$bin/fuzz_seeds" "$out/seeds"
for target in "${targets[@]}"; do
  seeds="$out/seeds/$target"
  mkdir -p "$seeds" "$out/artifacts/$target" "$out/corpus/$target"
  for dir in tests/fuzz/corpus/"$target" tests/fuzz/regressions/"$target"; do
    [ -d "$dir" ] && cp "$dir"/* "$seeds"/ 2>/dev/null || true
  done
  while read -r file; do cp "$file" "$seeds/repo_${file//\//_}"; done < <(repository_seeds "$target")
  cp -r "$seeds" "$out/work/$target"
done

flags() {
  echo -rss_limit_mb=2048 -timeout=10 -max_len="${max_len[$1]}" -print_funcs=0 \
    -artifact_prefix="$out/artifacts/$1/"
}

# One target: fuzzing in fork mode (a crash is kept and the run goes on), its CPU time (user +
# system, children included) to $out/logs/<target>.cpu, then the minimisation.
run_target() {
  local target="$1" TIMEFORMAT='%U %S'
  echo "fuzz.sh: $target for ${seconds}s"
  { time "$bin/${target}_fuzz" $(flags "$target") -fork=1 -ignore_crashes=1 -ignore_timeouts=1 \
      -ignore_ooms=1 -max_total_time="$seconds" "$out/work/$target" \
      >"$out/logs/$target.log" 2>&1; } 2>"$out/logs/$target.cpu" || true
  "$bin/${target}_fuzz" $(flags "$target") -merge=1 "$out/corpus/$target" "$out/work/$target" \
    >"$out/logs/$target.merge.log" 2>&1 || echo "fuzz.sh: merging $target failed; see $out/logs"
}

for target in "${targets[@]}"; do
  while (($(jobs -rp | wc -l) >= parallel)); do wait -n; done
  run_target "$target" &
done
wait

artifacts() { find "$out/artifacts/$target" -name "$1-*" | wc -l; }
failed=0
printf '\n%-16s %8s %12s %8s %7s %6s %8s %5s %13s\n' target cpu_s executions exec/s crashes \
  leaks timeouts ooms corpus
for target in "${targets[@]}"; do
  log="$out/logs/$target.log"
  read -r user system <"$out/logs/$target.cpu" || { user=0; system=0; }
  # Fork mode's status lines: "#123456: cov: ... exec/s 2000 oom/timeout/crash: 0/0/0 time: ..."
  status=$(grep -E '^#[0-9]+: cov:' "$log" | tail -1 || true)
  executions=$(sed -E 's/^#([0-9]+):.*/\1/' <<<"${status:-#0:}")
  rate=$(sed -nE 's/.* exec\/s ([0-9]+) .*/\1/p' <<<"$status")
  crashes=$(artifacts crash) leaks=$(artifacts leak) timeouts=$(artifacts timeout)
  ooms=$(artifacts oom)
  ((crashes + leaks + timeouts + ooms == 0)) || failed=1
  files=$(find "$out/corpus/$target" -type f | wc -l)
  kib=$(find "$out/corpus/$target" -type f -printf '%s\n' | awk '{ s += $1 } END { print int(s / 1024) }')
  printf '%-16s %8.0f %12s %8s %7s %6s %8s %5s %13s\n' "$target" \
    "$(awk "BEGIN { print $user + $system }")" "$executions" "${rate:-0}" "$crashes" "$leaks" "$timeouts" \
    "$ooms" "$files (${kib} KiB)"
  if ((save_corpus)) && ((files)); then
    rm -rf "tests/fuzz/corpus/$target"
    cp -r "$out/corpus/$target" "tests/fuzz/corpus/$target"
  fi
done
echo
echo "fuzz.sh: failing inputs in $out/artifacts/<target>/, logs in $out/logs/"
((save_corpus)) && echo "fuzz.sh: minimised corpora copied to tests/fuzz/corpus/"
exit "$failed"
