#!/usr/bin/env bash
# Flies the examples/ rockets in RocketPy (point-mass "3 DOF" mode, same inputs: constant C_D,
# standard atmosphere, no wind, vertical rail, gravity 9.80665 m/s² passed explicitly) and in
# `thrust sim`, and prints both side by side as a Markdown table. Not part of CI.
# Usage: bash scripts/peer-rocketpy.sh            (builds target/peer-venv on first use)
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/peer-venv
if [[ ! -x "$venv/bin/python" ]]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --upgrade pip
  "$venv/bin/pip" install --quiet "rocketpy==1.13.0"
fi
cargo build --release --quiet -p thrust-cli
"$venv/bin/python" scripts/peer_rocketpy.py target/release/thrust
