#!/usr/bin/env bash
# Long runs with bounded memory: a 10^7-revolution wear run and 10 s of dynamics through the
# release CLI, each under /usr/bin/time -v; prints the peak resident memory and fails when a
# run errs or exceeds its bound (the stored output of 10 s at 20 kHz is about 25 MB).
#   scripts/soak.sh [BINARY]
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-target/release/gearwear}"
run() {  # name, bound in MB, command...
  local name=$1 bound=$2; shift 2
  local log; log=$(mktemp)
  /usr/bin/time -v "$@" >/dev/null 2>"$log" || { cat "$log"; echo "soak: $name failed"; exit 1; }
  local kb; kb=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$log")
  local wall; wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$log")
  rm -f "$log"
  echo "soak: $name: peak $((kb / 1024)) MB (bound $bound MB), $wall wall"
  [ $((kb / 1024)) -le "$bound" ] || { echo "soak: $name exceeds $bound MB"; exit 1; }
}
run "wear 0 → 1e7 revolutions" 32 "$bin" wear --revs 0,1e6,3e6,1e7 --json
run "dynamics 10 s" 96 "$bin" simulate --revs 0 --duration 10 --json
