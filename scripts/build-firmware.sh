#!/usr/bin/env bash
# Compiles every Arduino sketch of the repository (plugins/**/firmware/*/*.ino) for the boards its
# "// build-firmware: TAG[/SUB] ..." line names (arduino-mk's BOARD_TAG and BOARD_SUB: mega/atmega2560,
# uno), with Debian's AVR toolchain and Arduino core, in a temporary folder; prints each sketch's
# flash and RAM use and exits 1 when one does not compile. Nothing is downloaded: a sketch may
# use the core's libraries (Wire, SPI, SoftwareSerial, EEPROM) and nothing else.
#   scripts/build-firmware.sh [SKETCH.ino...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
arduino_dir=/usr/share/arduino
if [ ! -f "$arduino_dir/Arduino.mk" ]; then
  echo "build-firmware: $arduino_dir/Arduino.mk is missing; run scripts/install-deps.sh" >&2
  exit 1
fi
sketches=("$@")
if [ ${#sketches[@]} -eq 0 ]; then
  mapfile -t sketches < <(cd "$root" && find plugins -path '*/firmware/*/*.ino' | sort)
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
status=0
for sketch in "${sketches[@]}"; do
  path="$root/${sketch#"$root/"}"
  name="$(basename "$path" .ino)"
  boards="$(sed -n 's|^// build-firmware: *||p' "$path" | head -1)"
  if [ -z "$boards" ]; then
    echo "build-firmware: $sketch has no \"// build-firmware: BOARD ...\" line" >&2
    status=1
    continue
  fi
  for board in $boards; do
    tag="${board%%/*}"
    sub=""
    [ "$board" != "$tag" ] && sub="${board#*/}"
    dir="$work/$name-$tag/$name"
    mkdir -p "$dir"
    cp "$path" "$dir/"
    {
      echo "BOARD_TAG = $tag"
      [ -n "$sub" ] && echo "BOARD_SUB = $sub"
      echo "ARDUINO_DIR = $arduino_dir"
      echo "ARDUINO_LIBS = Wire"
      # Debian's core: WString.cpp uses DECIMAL_DIG, which avr-gcc 5.4's float.h leaves undefined
      # in C++.
      echo "CXXFLAGS += -DDECIMAL_DIG=9"
      echo "include $arduino_dir/Arduino.mk"
    } >"$dir/Makefile"
    if ! make -C "$dir" >"$dir/build.log" 2>&1; then
      echo "build-firmware: $sketch does not compile for $board:" >&2
      grep -E "error|Error" "$dir/build.log" | head -20 >&2
      status=1
      continue
    fi
    # avr-size's summary: "Program: N bytes (P% Full)", "Data: N bytes (P% Full)".
    program="$(grep -E '^Program:' "$dir/build.log" | tail -1 | sed 's/^Program: *//')"
    data="$(grep -E '^Data:' "$dir/build.log" | tail -1 | sed 's/^Data: *//')"
    printf '%-64s %-16s flash %s, RAM %s\n' "${sketch#"$root/"}" "$board" "$program" "$data"
  done
done
exit $status
