#!/usr/bin/env bash
# Soak test (docs/performance.md): two `plexus` processes exchanging SOAK_TOPICS topics (default
# 20) at SOAK_RATE Hz (default 1000) each over DDS, on loopback, for DURATION seconds (default
# 300). The writer graph has one bench/SeqSource per topic; the reader graph one bench/SeqChecker
# per topic, which counts samples, sequence gaps and stalls (no sample on a topic for more than
# 1 s between two samples). Not a test and not part of bench/run.sh.
#
#   bench/soak.sh [DURATION]
#   env: SOAK_IMPL (plexus; raw: the same traffic between two raw Fast DDS processes,
#        bench/raw/raw_soak.cpp, to tell Plexus' share of any loss), SOAK_DOMAIN (201), SOAK_TOPICS (20), SOAK_RATE (1000), SOAK_DEPTH (1, the graph default:
#        the topics' KEEP_LAST depth), SOAK_OUT (a new temp dir),
#        and PLEXUS_BENCH_BUILD_DIR / PLEXUS_BENCH_NO_BUILD as in bench/lib.sh.
#
# Verdict: PASS when both processes exit 0, every topic got samples and none stalled. Loss (samples
# the writer wrote after the reader's first one that never arrived) is counted, not judged: with
# KEEP_LAST depth 1 a reliable writer may replace a sample before it was acknowledged.
set -euo pipefail
source "$(dirname "$0")/lib.sh"

duration="${1:-300}"
domain="${SOAK_DOMAIN:-201}"
topics="${SOAK_TOPICS:-20}"
rate="${SOAK_RATE:-1000}"
depth="${SOAK_DEPTH:-1}"
impl="${SOAK_IMPL:-plexus}"
out="${SOAK_OUT:-$(mktemp -d /tmp/plexus_soak.XXXXXX)}"
mkdir -p "$out"

bench_ensure_build soak
bench_note_machine | tee "$out/machine.txt"

# The two graphs, generated so that the topic count is a parameter.
{
  echo "<graph name=\"bench_soak_writer\">"
  for ((i = 0; i < topics; ++i)); do
    printf '  <topic name="bench/soak/t%02d" reliability="reliable" depth="%d"/>\n' "$i" "$depth"
  done
  for ((i = 0; i < topics; ++i)); do
    printf '  <component name="src_%02d" type="bench/SeqSource" rate="%s">\n' "$i" "$rate"
    printf '    <output port="out" topic="bench/soak/t%02d"/>\n  </component>\n' "$i"
  done
  echo "</graph>"
} >"$out/writer.xml"
{
  echo "<graph name=\"bench_soak_reader\">"
  for ((i = 0; i < topics; ++i)); do
    printf '  <topic name="bench/soak/t%02d" reliability="reliable" depth="%d"/>\n' "$i" "$depth"
  done
  for ((i = 0; i < topics; ++i)); do
    printf '  <component name="check_%02d" type="bench/SeqChecker">\n' "$i"
    printf '    <param name="output" value="soak_summary.txt"/>\n'
    printf '    <input port="in" topic="bench/soak/t%02d"/>\n  </component>\n' "$i"
  done
  echo "</graph>"
} >"$out/reader.xml"

echo "soak: $impl, $topics topics at $rate Hz, depth $depth, for $duration s on DDS domain $domain;" \
  "files in $out"
rm -f "$out/soak_summary.txt"
# UDP datagrams the kernel dropped because a socket's receive buffer was full (machine-wide).
udp_rcvbuf_errors() { awk '/^Udp:/ { if (++n == 2) print $6 }' /proc/net/snmp; }
rcvbuf_before=$(udp_rcvbuf_errors)
# CPU time (user + system, seconds) a process has used so far.
cpu_seconds() {
  awk -v hz="$(getconf CLK_TCK)" '{ printf "%.1f", ($14 + $15) / hz }' "/proc/$1/stat" 2>/dev/null || echo "?"
}
if [[ "$impl" == raw ]]; then
  reader_cmd=("$bench_bin/raw_soak" --role reader --domain "$domain" --topics "$topics"
              --depth "$depth" --duration "$((duration + 60))" --output "$out/soak_summary.txt")
  writer_cmd=("$bench_bin/raw_soak" --role writer --domain "$domain" --topics "$topics"
              --depth "$depth" --rate "$rate" --duration "$duration" --output "$out/soak_summary.txt")
else
  reader_cmd=("$plexus_bin" run "$out/reader.xml" --domain "$domain" --duration "$((duration + 60))"
              --output-dir "$out")
  writer_cmd=("$plexus_bin" run "$out/writer.xml" --domain "$domain" --duration "$duration"
              --output-dir "$out")
fi
# The reader runs until told to stop (SIGINT), with a bound in case this script dies.
"${reader_cmd[@]}" >"$out/reader.log" 2>&1 &
reader_pid=$!
sleep 2
"${writer_cmd[@]}" >"$out/writer.log" 2>&1 &
writer_pid=$!
writer_cpu="?"
while kill -0 "$writer_pid" 2>/dev/null; do
  cpu="$(cpu_seconds "$writer_pid")"
  [[ "$cpu" != "?" ]] && writer_cpu="$cpu"
  sleep 1
done
writer_rc=0
wait "$writer_pid" || writer_rc=$?
sleep 3  # let the last samples arrive
reader_cpu="$(cpu_seconds "$reader_pid")"
kill -INT "$reader_pid" 2>/dev/null || true
reader_rc=0
wait "$reader_pid" || reader_rc=$?
echo "CPU time: writer ${writer_cpu} s (to its last second), reader ${reader_cpu} s, over" \
  "$duration s" | tee "$out/cpu.txt"
echo "UDP receive-buffer drops on this machine during the soak (all sockets):" \
  "$(($(udp_rcvbuf_errors) - rcvbuf_before))" | tee "$out/udp_drops.txt"

if [[ "$impl" == raw ]]; then
  cat "$out/soak_summary.txt" 2>/dev/null || echo "no summary (crashed?)"
  echo "writer exit code $writer_rc, reader exit code $reader_rc"
  exit $((writer_rc != 0 || reader_rc != 0))
fi

python3 - "$out" "$writer_rc" "$reader_rc" "$duration" <<'EOF'
import re, sys
out, writer_rc, reader_rc, duration = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
written = {}
for line in open(f"{out}/writer.log"):
    m = re.match(r"\s+src_(\d+)\s+bench/SeqSource\s+(\d+)\s+\S+\s+\S+\s+\S+\s+\S+\s+(\d+)", line)
    if m:
        written[f"bench/soak/t{m.group(1)}"] = (int(m.group(2)), int(m.group(3)))
topics = {}
try:
    for line in open(f"{out}/soak_summary.txt"):
        fields = dict(kv.split("=", 1) for kv in line.split()[1:])
        if line.startswith("soak.topic"):
            topics[fields["name"]] = fields
except FileNotFoundError:
    pass
print(f"writer exit code {writer_rc}, reader exit code {reader_rc}")
if not topics:
    print("no summary from the reader (crashed?): FAIL")
    sys.exit(1)
print(f"{'topic':<16} {'written':>9} {'received':>9} {'first':>6} {'gaps':>6} {'tail':>5} "
      f"{'ring':>5} {'stalls':>6} {'max gap ms':>10}")
sum_written = sum_received = sum_gaps = sum_tail = sum_ring = sum_stalls = sum_before = 0
max_gap = 0.0
for name in sorted(set(written) | set(topics)):
    w, overruns = written.get(name, (0, 0))
    t = topics.get(name, {})
    received = int(t.get("received", 0))
    first = int(t.get("first_seq", 0))
    last = int(t.get("last_seq", 0))
    gaps = int(t.get("gaps", 0))
    tail = max(0, w - last) if received else w
    ring = int(t.get("ring_lost", 0))
    stalls = int(t.get("stalls", 0))
    gap_ms = float(t.get("max_interarrival_ms", 0))
    print(f"{name:<16} {w:>9} {received:>9} {first:>6} {gaps:>6} {tail:>5} {ring:>5} {stalls:>6} {gap_ms:>10.1f}")
    sum_written += w; sum_received += received; sum_gaps += gaps; sum_tail += tail
    sum_ring += ring; sum_stalls += stalls; sum_before += max(0, first - 1)
    max_gap = max(max_gap, gap_ms)
after_first = sum_written - sum_before
lost = sum_gaps + sum_tail
print(f"total: written {sum_written}, before the reader matched {sum_before}, "
      f"received {sum_received}, lost after matching {lost} "
      f"({100.0 * lost / max(1, after_first):.4f} %: {sum_gaps} gaps, {sum_tail} at the tail; "
      f"{sum_ring} of the gaps in the reader's in-process ring), stalls {sum_stalls}, "
      f"largest inter-arrival {max_gap:.1f} ms")
silent = [n for n in written if int(topics.get(n, {}).get("received", 0)) == 0]
ok = writer_rc == 0 and reader_rc == 0 and not silent and sum_stalls == 0
print(("PASS" if ok else "FAIL") + (f" (silent topics: {silent})" if silent else ""))
sys.exit(0 if ok else 1)
EOF
