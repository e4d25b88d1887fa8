#!/usr/bin/env bash
# The bash completion script (core/src/cli/plexus-completion.bash) as bash runs it: sourced, then
# asked to complete command lines, with the build's plexus answering. The topic names come from a
# real host on DDS domain 220.
#   completion_test.sh PLEXUS SCRIPT GRAPH
set -euo pipefail
plexus=$1
source "$2"
graph=$3
failures=0

# Completes the words (the last one is the word under the cursor) and compares COMPREPLY.
expect() {
  local expected=$1
  shift
  COMP_WORDS=("$plexus" "$@")
  COMP_CWORD=$#
  COMPREPLY=()
  _plexus
  local got="${COMPREPLY[*]:-}"
  if [ "$got" != "$expected" ]; then
    echo "FAILED: plexus $* <TAB>: got \"$got\", expected \"$expected\"" >&2
    failures=$((failures + 1))
  fi
}

expect "plugins" plu                                  # a verb
expect "--format" plugins --fo                        # an option from the verb's own table
expect "text markdown json" plugins --format ""       # the values an option names
expect "markdown" plugins --format = m                # --format=m, as bash splits it
expect "std/Pid" plugins std/Pi                       # a component type
expect "" plugins std/Pid ""                          # one TYPE only: file names
expect "echo" topic ec                                # a subverb
expect "--sim --set --seed --statistics" run --s      # options of run
expect "--domain" topic echo --dom                    # options of a tool verb
expect "plexus::msg::Scalar" interface show plexus::msg::Scal  # a message type
expect "--version" --vers
expect "--machine" launch system.xml --mach          # options of launch
# The machines of the system file on the command line.
system_dir="$(mktemp -d)"
printf '<system><machine name="laptop" address="10.0.0.1"/><machine name="robot" address="10.0.0.2"/></system>\n' >"$system_dir/robot.xml"
expect "laptop robot" launch "$system_dir/robot.xml" --machine ""
expect "robot" launch "$system_dir/robot.xml" --machine r
rm -rf "$system_dir"

# Topic names, from discovery on the domain of --domain: a host runs there until it is found.
output="$(mktemp -d)"
"$plexus" run "$graph" --domain 220 --duration 30 --no-supervisor --output-dir "$output" \
  >/dev/null 2>&1 &
host=$!
trap 'kill $host 2>/dev/null || true; wait $host 2>/dev/null || true; rm -rf "$output"' EXIT
deadline=$((SECONDS + 20))
topics=""
while [ $SECONDS -lt $deadline ]; do
  COMP_WORDS=("$plexus" topic echo --domain 220 plant_)
  COMP_CWORD=5
  COMPREPLY=()
  _plexus
  topics="${COMPREPLY[*]:-}"
  [ -n "$topics" ] && break
done
if [ "$topics" != "plant_output" ]; then
  echo "FAILED: plexus topic echo --domain 220 plant_ <TAB>: got \"$topics\", expected" \
    "\"plant_output\" within 20 s of starting a host" >&2
  failures=$((failures + 1))
fi

[ $failures -eq 0 ] && echo "all completions as expected"
exit $failures
