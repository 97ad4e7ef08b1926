#!/usr/bin/env bash
# Side-by-side timings of the sweeps (release build): Monte Carlo flights per second on the
# A8-3 dispersion example (as given, 3-DOF for its rail-angle spread; and without that spread,
# 1-DOF) on 1 and 2 threads, and the motor guide over the whole corpus as a library.
# Usage: bash scripts/bench-sweeps.sh [SAMPLES]
set -euo pipefail
cd "$(dirname "$0")/.."
samples="${1:-100000}"
cargo build --release -q -p thrust-cli
thrust=target/release/thrust
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
grep -v '^rail_angle_deg' examples/alpha_a8_dispersion.toml > "$work/a8_vertical.toml"
sed -i "s|name = \"Estes A8-3\"|file = \"$PWD/motors/Estes_A8.eng\"\ndelay_s = 3|" "$work/a8_vertical.toml"
for rocket in examples/alpha_a8_dispersion.toml "$work/a8_vertical.toml"; do
  for threads in 1 2; do
    echo -n "mc $(basename "$rocket"), $threads thread(s): "
    "$thrust" mc "$rocket" --samples "$samples" --threads "$threads" --format json 2>&1 >/dev/null | grep flights
  done
done
corpus=../shared/corpus
if [ -d "$corpus" ]; then
  for rocket in examples/alpha_a8.toml examples/l850_dual_deploy.toml; do
    start=$(date +%s.%N)
    "$thrust" guide "$rocket" --library "$corpus" --format json > "$work/guide.json" 2>/dev/null
    end=$(date +%s.%N)
    motors=$(grep -c '"motor"' "$work/guide.json")
    echo "guide $(basename "$rocket") over $corpus: $motors motors in $(echo "$end - $start" | bc) s"
  done
fi
