#!/usr/bin/env bash
# Rewrites the user guide's screenshots of the native app from this build, at the window sizes
# people use (1024×640 and 1280×800 laptops, 1920×1080), alone and side by side:
#   scripts/docs-screenshots.sh [BINARY]     (default target/release/gearwear; Xvfb, ~5 min)
# Each picture is taken in a fresh window on a private data dir (scripts/screenshot-native.sh),
# so the first-steps hint shows as a new user sees it. Look at every one before committing.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-target/release/gearwear}"
out=assets/screenshots
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
shot() { # SIZE WAIT FILE ARGS...
  local size="$1" wait="$2" file="$3"; shift 3
  SIZE="$size" WAIT="$wait" scripts/screenshot-native.sh "$out/$file" "$bin" --preset default "$@"
}
# a reference with twice the wear coefficient, and a pair with a cracked pinion tooth
"$bin" scenario --preset default --set wear.coefficient=1e-16 --set "name=k doubled" >"$tmp/k2.toml"
{ "$bin" scenario --preset default --set "name=cracked tooth 0"
  printf '\n[[faults]]\ngear = "pinion"\ntooth = 0\nkind = "crack"\nsize = 0.5\nangle_deg = 45.0\n'
} >"$tmp/crack.toml"

shot 1280x800 10 native.png --view stiffness
shot 1280x800 16 native-wear.png --view wear
shot 1280x800 16 native-1280x800-dynamics.png --view dynamics
shot 1280x800 30 native-map.png --view map
shot 1024x640 16 native-1024x640-wear.png --view wear
shot 1024x640 16 native-1024x640-dynamics.png --view dynamics
shot 1024x640 16 native-1024x640-side-by-side.png --view wear --beside dynamics
shot 1024x640 20 native-1024x640-compare-wear.png --view wear --compare "$tmp/k2.toml"
shot 1920x1080 16 native-1920x1080-wear.png --view wear
shot 1920x1080 30 native-side-by-side.png --open "$tmp/crack.toml" --view wear --beside tsa
