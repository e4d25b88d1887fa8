# Sourced by scripts/pneunet-campaign.sh and scripts/neck-campaign.sh: what a campaign in one
# command does, for either. From the repository's root:
#
#   run_campaign TARGET DEFAULT_OUTPUT_DIR PLOTS_SCRIPT [PLOTS_ARGUMENTS...] -- "$@"
#
# installs what is missing, builds TARGET, runs it with the caller's arguments, draws the plots
# (PLOTS_SCRIPT PLOTS_ARGUMENTS... OUTPUT_DIR), prints the time taken and the table.
run_campaign() {
  local target=$1 output_dir=$2 plots=$3
  shift 3
  local plot_arguments=()
  while (($#)) && [ "$1" != "--" ]; do
    plot_arguments+=("$1")
    shift
  done
  shift  # --
  ./scripts/install-deps.sh
  local build_dir="${PLEXUS_BUILD_DIR:-build}"
  # Debian's interpreter, which has python3-matplotlib, whatever else (pyenv, a venv) is first on
  # PATH.
  local python=/usr/bin/python3
  cmake -S . -B "$build_dir" >/dev/null
  cmake --build "$build_dir" -j"$(nproc)" --target "$target" >/dev/null
  local campaign="$build_dir/bin/$target"

  # The plots and the table need to know where the campaign writes: --output-dir is taken out of
  # the arguments and passed on once.
  local passed=()
  while (($#)); do
    case "$1" in
      --help | -h) exec "$campaign" --help ;;
      --output-dir) output_dir="${2:?--output-dir needs a directory}"; shift ;;
      --output-dir=*) output_dir="${1#--output-dir=}" ;;
      *) passed+=("$1") ;;
    esac
    shift
  done
  local start
  start=$(date +%s.%N)
  "$campaign" --output-dir "$output_dir" "${passed[@]}"
  echo "plots:"
  "$python" "$plots" "${plot_arguments[@]}" "$output_dir" | sed 's/^/  /'
  printf 'campaign and plots: %.1f s\n\n' "$(echo "$(date +%s.%N) - $start" | bc)"
  cat "$output_dir/table.md"
}
