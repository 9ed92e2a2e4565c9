#!/usr/bin/env bash
# The whole test suite, from a fresh machine: installs the tools (scripts/setup.sh), then runs
# format check, clippy (native and wasm, warnings denied), all cargo tests in release (core, CLI,
# egui_kittest UI tests), the soak runs with bounded peak memory, the Python package's pytest suite (installed
# with pip into target/pyvenv), the chapter's reproduction report
# (assets/reproduction, files rewritten only when they change), the release web build and the
# headless-Chromium test of that build. The tests on the real recordings of ../shared/real-gear-data
# are required here (GEARWEAR_REQUIRE_REAL_DATA=1): missing data fail the run.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
source scripts/env.sh

step() { echo; echo "=== $* ==="; }
step "cargo fmt --check";  cargo fmt --all -- --check
step "clippy (native)";    cargo clippy --locked --workspace --all-targets -- -D warnings
step "clippy (wasm32)";    cargo clippy --locked --target wasm32-unknown-unknown --bin gearwear --bin gearwear-worker -- -D warnings
# the real recordings live beside the clone (../shared/real-gear-data, never in the repository):
# their tests must run here, not skip
step "real recordings";    test -f ../shared/real-gear-data/gfd/h30hz0_a1.csv \
  || { echo "../shared/real-gear-data/gfd is missing: the tests on real recordings cannot run"; exit 1; }
export GEARWEAR_REQUIRE_REAL_DATA=1
# in release: the tests share their dependencies' build with the release CLI below (one build
# of egui and the rest instead of a debug and a release one), and the numerical tests (wear
# runs, dynamics, the 100-seed coverage of the wear fit) run 10–30× faster than in debug
step "cargo test (release)"; cargo test --locked --workspace --release
step "soak (release CLI)";  cargo build --locked --release && scripts/soak.sh target/release/gearwear
step "Python package (pip install, pytest)"
# a virtual environment of its own; pip fetches maturin as the build backend, which builds the
# extension in release into target/ beside the CLI just built (shared dependencies)
[ -x target/pyvenv/bin/python ] || python3 -m venv target/pyvenv
# pandas and dask for the tests of the dataset's table, of Series input and of the dask example
# (required here: GEARWEAR_REQUIRE_EXTRAS=1)
target/pyvenv/bin/pip install --quiet --disable-pip-version-check ./crates/gearwear-py pytest pandas "dask[distributed]"
GEARWEAR_REQUIRE_EXTRAS=1 GEARWEAR_BIN="$PWD/target/release/gearwear" target/pyvenv/bin/python -m pytest -q crates/gearwear-py/tests
step "the chapter reproduced (release CLI)"; target/release/gearwear reproduce --out assets/reproduction
step "trunk build --release"; trunk build --release --locked
ls -l dist/gearwear_bg.wasm dist/gearwear-worker_bg.wasm
step "browser test (headless Chromium)"; node tests/e2e/smoke.mjs dist target/screenshots target/release/gearwear
