#!/usr/bin/env bash
# Side-by-side comparison of gearwear with the tools its users would otherwise run, measured in
# one run on this machine: (a) TVMS against ROSS (PyPI ross-rotordynamics, GearElementTVMS +
# Mesh), (b) the same 8-DOF equations integrated by SciPy solve_ivp (RK45, LSODA) at matched
# error against a fine-step reference, (c) TSA against a NumPy implementation of the same
# resampling and averaging. Python packages go into a virtual environment under
# target/peers/venv made by this script. Not part of CI (it downloads from PyPI and runs for
# several minutes). Writes target/peers/report.md and prints it; exits non-zero when SciPy does
# not converge to the reference (error ≥ 1e-3 at its tightest tolerance).
#
# Usage: benches/peers/run.sh [--quick] [--only-dynamics] [--broken]
set -euo pipefail
cd "$(dirname "$0")/../.."
out=target/peers
mkdir -p "$out"
if [ ! -x "$out/venv/bin/python" ]; then
  python3 -m venv "$out/venv"
fi
"$out/venv/bin/python" -m pip install --quiet --upgrade pip
# ROSS 2.3 still names plotly traces that plotly 6 removed (scattermapbox)
"$out/venv/bin/python" -m pip install --quiet numpy scipy ross-rotordynamics "plotly<6"
cargo build --locked --release --bin gearwear
"$out/venv/bin/python" benches/peers/peers.py --gearwear target/release/gearwear --out "$out" "$@"
