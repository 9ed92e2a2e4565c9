#!/usr/bin/env bash
# Builds gearwear and opens it: the browser build is served on http://127.0.0.1:8080 and the
# native window opens; closing the window stops the server.
#   scripts/run.sh native   only the native window
#   scripts/run.sh web      only the browser build (Ctrl-C to stop)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
source scripts/env.sh
mode="${1:-both}"
if [ "$mode" = web ]; then
  exec trunk serve --release --address 127.0.0.1 --port 8080
fi
cargo build --release --locked
server=""
if [ "$mode" = both ]; then
  trunk build --release --locked
  trunk serve --release --address 127.0.0.1 --port 8080 --no-autoreload >target/trunk-serve.log 2>&1 &
  server=$!
  trap 'kill "$server" 2>/dev/null || true' EXIT
  echo "browser build: http://127.0.0.1:8080  (log: target/trunk-serve.log)"
fi
target/release/gearwear
