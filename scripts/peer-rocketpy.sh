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
# The speed side by side, in this one run: thrust's Calisto to apogee (criterion, the file's
# rtol 1e-4) against the RocketPy flight just timed (examples/calisto/rocketpy.json).
bench="$(cargo bench --quiet -p thrust-design --bench flight_models -- "calisto to apogee" 2>/dev/null \
  | grep -A1 "calisto to apogee" | grep -o 'time: *\[[^]]*\]' | head -1)"
median_us="$(echo "$bench" | awk '{print $4}')"
unit="$(echo "$bench" | awk '{print $5}')"
rocketpy_s="$(grep -o '"run_time_s": [0-9.e-]*' examples/calisto/rocketpy.json | awk '{print $2}')"
echo "Calisto to apogee: thrust $median_us $unit (criterion $bench), RocketPy $rocketpy_s s"
if [[ "$unit" == "µs" ]]; then
  echo "RocketPy / thrust: $(echo "$rocketpy_s * 1000000 / $median_us" | bc) times"
fi
