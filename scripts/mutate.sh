#!/usr/bin/env bash
# The mutation check (docs/testing.md, "Mutation check"): applies each mutation of a list (small,
# plausible bugs in the core logic) to a scratch copy of the source tree, rebuilds that copy
# incrementally, runs the test suite against it, and prints which mutations the suite killed and
# which survived. A survivor is a gap in the tests: it gets a test, or an explanation of why it
# is an equivalent mutant.
#
#   scripts/mutate.sh                       # every mutation of tests/mutation/mutations.txt
#   scripts/mutate.sh -m 'pid-|executor-'   # those whose id matches an extended regex
#   scripts/mutate.sh --quick               # only each mutation's own tests (a first look)
#   scripts/mutate.sh --check               # only says which entries are stale; builds nothing
#
# The working tree is never written: the copy lives in <build-dir>/src (default build-mutate/,
# ignored by git) and is built in <build-dir>/src/build, so that ccache (base_dir) serves the
# objects of a normal build/ and only what a mutation touches compiles. A mutated file is put back
# after its run, and on any exit (trap); at the end the script checks that the working tree's
# `git status` and `git diff` are what they were at the start.
#
# Status of a mutation:
#   killed by TEST   a test failed (the first one ctest reports; "timeout" when the mutant's time
#                    limit ran out, which a hang causes)
#   survived         the whole suite passed (with --quick: the mutation's own tests passed)
#   invalid          the mutant does not build (it is no bug the tests could see)
#   stale            the entry's original text is not in the file exactly once: the code moved
#                    on and the entry needs updating
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
list="$root/tests/mutation/mutations.txt"
build_dir="$root/build-mutate"
only=""
quick=false
check_only=false
baseline=true
mutant_timeout=1500
jobs=2

usage() {
  cat <<'EOF'
usage: scripts/mutate.sh [options]
  -l, --list FILE        the mutation list (default tests/mutation/mutations.txt)
  -m, --match REGEX      only mutations whose id matches REGEX (extended regex, grep -E)
      --quick            run only each mutation's own tests (its "tests:" regex), not the suite
      --check            report stale entries and exit; builds and runs nothing
      --no-baseline      skip the unmutated run of the suite (it must pass, or nothing is killed)
      --timeout SECONDS  time limit of one mutant, build and tests (default 1500)
      --build-dir DIR    scratch copy and its build (default build-mutate)
  -j, --jobs N           build and ctest parallelism (default 2)
EOF
}

while (($#)); do
  case "$1" in
    -l | --list) list="$(realpath "$2")"; shift 2 ;;
    -m | --match) only="$2"; shift 2 ;;
    --quick) quick=true; shift ;;
    --check) check_only=true; shift ;;
    --no-baseline) baseline=false; shift ;;
    --timeout) mutant_timeout="$2"; shift 2 ;;
    --build-dir) build_dir="$(realpath -m "$2")"; shift 2 ;;
    -j | --jobs) jobs="$2"; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    *) echo "mutate.sh: unknown option $1" >&2; usage >&2; exit 3 ;;
  esac
done

[[ -f "$list" ]] || { echo "mutate.sh: no mutation list $list" >&2; exit 3; }
scratch="$build_dir/src"
build="$scratch/build"
work="$build_dir/work"
mkdir -p "$work"

# ---- The list: blocks of "key: value" lines separated by blank lines, "#" comments. ----
# parse_list writes one record per mutation into $work/mutations/N/{id,file,find,replace,why,tests}
# with \n, \t and \\ in find and replace already turned into the characters they stand for.
parse_list() {
  rm -rf "$work/mutations"
  mkdir -p "$work/mutations"
  python3 - "$list" "$work/mutations" <<'PY'
import os, re, sys
path, out = sys.argv[1], sys.argv[2]
keys = ("id", "file", "find", "replace", "why", "tests")
required = ("id", "file", "find", "replace", "why")
def unescape(text):
    return re.sub(r"\\(n|t|\\)", lambda m: {"n": "\n", "t": "\t", "\\": "\\"}[m.group(1)], text)
blocks, block, start = [], {}, None
with open(path, encoding="utf-8") as f:
    lines = f.read().split("\n")
for number, line in enumerate(lines + [""], 1):
    if line.startswith("#"):
        continue
    if not line.strip():
        if block:
            blocks.append((start, block))
        block, start = {}, None
        continue
    key, sep, value = line.partition(":")
    if not sep or key not in keys:
        sys.exit(f"{path}:{number}: expected one of {', '.join(keys)} followed by ':', got {line!r}")
    if key in block:
        sys.exit(f"{path}:{number}: {key} given twice in one mutation")
    block[key] = value[1:] if value.startswith(" ") else value
    start = start or number
seen = set()
for index, (number, block) in enumerate(blocks):
    missing = [key for key in required if key not in block]
    if missing:
        sys.exit(f"{path}:{number}: mutation without {', '.join(missing)}")
    if not re.fullmatch(r"[A-Za-z0-9_-]+", block["id"]):
        sys.exit(f"{path}:{number}: id {block['id']!r}: use letters, digits, - and _")
    if block["id"] in seen:
        sys.exit(f"{path}:{number}: id {block['id']} is used twice")
    seen.add(block["id"])
    directory = os.path.join(out, f"{index:03d}")
    os.makedirs(directory)
    for key in keys:
        value = block.get(key, "")
        if key in ("find", "replace"):
            value = unescape(value)
        with open(os.path.join(directory, key), "w", encoding="utf-8") as f:
            f.write(value)
PY
}

# How often the text of $2 (a file) occurs in $1 (a file).
occurrences() {
  python3 -c 'import sys; print(open(sys.argv[1], encoding="utf-8").read().count(open(sys.argv[2], encoding="utf-8").read()))' "$1" "$2"
}

# Replaces the one occurrence of the text of $2 in $1 by the text of $3.
apply_mutation() {
  python3 - "$1" "$2" "$3" <<'PY'
import sys
target, find, replace = sys.argv[1:]
text = open(target, encoding="utf-8").read()
original = open(find, encoding="utf-8").read()
mutated = text.replace(original, open(replace, encoding="utf-8").read(), 1)
with open(target, "w", encoding="utf-8") as f:
    f.write(mutated)
PY
}

field() { cat "$1/$2"; }

# The build targets of the tests that ctest -R $1 selects: the executables their commands run,
# where a target of that name exists ("plexus" is plexus_cli), plus the executable and the plugins
# that tests load at run time. With --quick only these are rebuilt for a mutant.
targets_for_tests() {
  ctest --test-dir "$build" -N -R "$1" --show-only=json-v1 2>/dev/null |
    python3 -c '
import json, os, sys
tests = json.load(sys.stdin).get("tests", [])
names = {"plexus_cli", "plexus_std", "plexus_pneunet"}
for test in tests:
    command = test.get("command") or []
    if command:
        name = os.path.basename(command[0])
        names.add("plexus_cli" if name == "plexus" else name)
print("\n".join(sorted(names)))' |
    grep -Fx -f <(cmake --build "$build" --target help | sed -n 's/^\.\.\. \([^ ]*\).*/\1/p')
}

parse_list
mapfile -t records < <(find "$work/mutations" -mindepth 1 -maxdepth 1 -type d | sort)
selected=()
for record in "${records[@]}"; do
  if [[ -z "$only" ]] || grep -Eq -- "$only" <<<"$(field "$record" id)"; then selected+=("$record"); fi
done
((${#selected[@]})) || { echo "mutate.sh: no mutation matches '$only'" >&2; exit 3; }

if $check_only; then
  stale=0
  for record in "${selected[@]}"; do
    file="$root/$(field "$record" file)"
    count=0
    [[ -f "$file" ]] && count="$(occurrences "$file" "$record/find")"
    if [[ "$count" != 1 ]]; then
      printf 'stale  %-40s %s: original text found %s times\n' "$(field "$record" id)" \
        "$(field "$record" file)" "$count"
      stale=$((stale + 1))
    fi
  done
  echo "${#selected[@]} mutations, $stale stale"
  exit $((stale > 0))
fi

# ---- The scratch copy. ----
tree_state() { (cd "$root" && git status --porcelain=v1 --untracked-files=all && git diff HEAD); }
tree_before="$(tree_state | sha256sum)"

mkdir -p "$scratch"
# Everything git would see (tracked, and untracked but not ignored), so that uncommitted work is
# checked too. A file is copied only when it differs from the copy's, and then gets the time of
# the copying (an older time, the tree's, would leave a newer object of a mutant in place), so
# that an unchanged file does not rebuild; files gone from the tree go from the copy too, but for
# the copy's own build tree.
(cd "$root" && git ls-files --cached --others --exclude-standard -z) >"$work/files"
python3 - "$root" "$scratch" "$work/files" <<'PY'
import filecmp, os, shutil, sys
root, scratch, listing = sys.argv[1:]
files = {f for f in open(listing, "rb").read().decode().split("\0") if f}
for name in files:
    source, target = os.path.join(root, name), os.path.join(scratch, name)
    if not os.path.isfile(source):
        continue  # deleted in the tree but not yet in the index
    if os.path.isfile(target) and filecmp.cmp(source, target, shallow=False):
        continue
    os.makedirs(os.path.dirname(target), exist_ok=True)
    shutil.copy(source, target)
for directory, subdirectories, names in os.walk(scratch):
    relative = os.path.relpath(directory, scratch)
    if relative == ".":
        subdirectories[:] = [d for d in subdirectories if d != "build"]
    for name in names:
        path = os.path.normpath(os.path.join(relative, name))
        if path not in files:
            os.remove(os.path.join(directory, name))
PY

# Every file the list mutates is rebuilt once from its original: a run that was killed may have
# left a mutant's object behind.
for record in "${selected[@]}"; do
  [[ -f "$scratch/$(field "$record" file)" ]] && touch "$scratch/$(field "$record" file)"
done

pristine=""   # the scratch file under mutation, and its saved original
# Puts the original back with the time of now, not its own: make must rebuild what the mutant
# built, or the mutant would live on in the objects of the next runs.
restore() {
  if [[ -n "$pristine" ]]; then
    cp "$pristine.orig" "$pristine"
    rm -f "$pristine.orig"
    pristine=""
  fi
}
trap restore EXIT
trap 'restore; exit 130' INT TERM

log="$work/log"
mkdir -p "$log"
echo "mutate.sh: configuring $build" >&2
cmake -S "$scratch" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache >"$log/configure.txt" 2>&1 ||
  { echo "mutate.sh: cmake failed, see $log/configure.txt" >&2; exit 1; }
echo "mutate.sh: building the unmutated copy" >&2
cmake --build "$build" -j"$jobs" >"$log/build.txt" 2>&1 ||
  { echo "mutate.sh: the unmutated copy does not build, see $log/build.txt" >&2; exit 1; }

# Runs ctest with the given selection until the first failure. Returns 0 when all passed; else
# prints the first failing test's name ("timeout" when the time ran out) and returns 1, or
# returns 2 when the selection holds no test. $1: seconds left.
run_tests() {
  local seconds="$1"
  shift
  local output="$log/ctest.txt"
  local failed="$build/Testing/Temporary/LastTestsFailed.log"
  rm -f "$failed"
  local rc=0
  # timeout signals the whole process group: a hung test goes with ctest.
  timeout -k 10 "$seconds" ctest --test-dir "$build" -j"$jobs" --timeout 300 --no-tests=error \
    --stop-on-failure --output-on-failure "$@" >"$output" 2>&1 || rc=$?
  ((rc == 0)) && return 0
  if grep -q "No tests were found" "$output"; then
    return 2
  elif ((rc == 124 || rc == 137)); then
    echo "timeout"
  elif [[ -s "$failed" ]]; then
    head -n 1 "$failed" | cut -d: -f2-
  else
    echo "ctest exit $rc"
  fi
  return 1
}

if $baseline; then
  echo "mutate.sh: running the suite on the unmutated copy (baseline)" >&2
  if ! failed="$(run_tests 3600)"; then
    cp "$log/ctest.txt" "$log/baseline.txt"
    echo "mutate.sh: the suite fails without any mutation ($failed); see $log/baseline.txt" >&2
    exit 1
  fi
fi

results="$work/results.txt"
: >"$results"
killed=0 survived=0 invalid=0 stale=0
for record in "${selected[@]}"; do
  id="$(field "$record" id)"
  relative="$(field "$record" file)"
  target="$scratch/$relative"
  tests="$(field "$record" tests)"
  started=$SECONDS
  count=0
  [[ -f "$target" ]] && count="$(occurrences "$target" "$record/find")"
  if [[ "$count" != 1 ]]; then
    status="stale (found $count times)"
    stale=$((stale + 1))
  else
    echo "mutate.sh: $id: $(field "$record" why)" >&2
    cp -p "$target" "$target.orig"
    pristine="$target"
    apply_mutation "$target" "$record/find" "$record/replace"
    build_targets=()
    if $quick && [[ -n "$tests" ]]; then
      mapfile -t names < <(targets_for_tests "$tests")
      for name in "${names[@]}"; do build_targets+=(--target "$name"); done
    fi
    if ! timeout -k 10 "$mutant_timeout" cmake --build "$build" -j"$jobs" "${build_targets[@]}" \
      >"$log/$id.build.txt" 2>&1; then
      if (( SECONDS - started >= mutant_timeout )); then
        status="killed by timeout (build)"
        killed=$((killed + 1))
      else
        status="invalid (does not build)"
        invalid=$((invalid + 1))
      fi
    else
      status=""
      # First the mutation's own tests (a quick kill), then, unless --quick, the rest.
      selections=()
      [[ -n "$tests" ]] && selections+=("-R")
      if ! $quick || [[ -z "$tests" ]]; then selections+=("-E"); fi
      for selection in "${selections[@]}"; do
        left=$((mutant_timeout - (SECONDS - started)))
        arguments=()
        [[ -n "$tests" ]] && arguments=("$selection" "$tests")
        rc=0
        failed="$(run_tests "$left" "${arguments[@]}")" || rc=$?
        if ((rc == 1)); then
          status="killed by $failed"
          break
        elif ((rc == 2)) && [[ "$selection" == "-R" ]]; then
          status="stale (tests: matches no test)"
          break
        fi
      done
      cp "$log/ctest.txt" "$log/$id.ctest.txt" 2>/dev/null || true
      if [[ -z "$status" ]]; then
        status="survived"
        $quick && status="survived (quick: its own tests)"
        survived=$((survived + 1))
      elif [[ "$status" == stale* ]]; then
        stale=$((stale + 1))
      else
        killed=$((killed + 1))
      fi
    fi
    restore
  fi
  elapsed=$((SECONDS - started))
  printf '%s\t%s\t%ss\t%s\n' "$id" "$status" "$elapsed" "$(field "$record" why)" >>"$results"
  printf 'mutate.sh: %s: %s (%ss)\n' "$id" "$status" "$elapsed" >&2
done

# Leave the copy's build as the source is, for the next incremental run.
cmake --build "$build" -j"$jobs" >"$log/rebuild.txt" 2>&1 || true

echo
echo "| mutation | status | time | what it breaks |"
echo "|---|---|---|---|"
while IFS=$'\t' read -r id status elapsed why; do
  echo "| $id | $status | $elapsed | $why |"
done <"$results"
echo
echo "${#selected[@]} mutations: $killed killed, $survived survived, $invalid invalid, $stale stale"

if [[ "$(tree_state | sha256sum)" != "$tree_before" ]]; then
  echo "mutate.sh: the working tree changed during the run (git status or git diff differ);" \
    "mutate.sh never writes it, so something else did: check before committing" >&2
  exit 2
fi
((survived == 0 && stale == 0))
