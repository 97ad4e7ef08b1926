#!/usr/bin/env bash
# Side-by-side timings of the sweeps (release build). Monte Carlo flights per second, each
# beside the same run flown as `thrust sim` flies (--full-integration: the file's rtol 1e-8,
# the descent stepped), on 1 and 2 threads:
#   - the A8-3 dispersion example (3-DOF for its rail-angle spread), and without that spread
#     (1-DOF);
#   - a two-stage rocket (two_stage_c6.toml);
#   - a rocket described by its parts, flown 6-DOF (alpha_parts_c6.toml with a dispersion
#     table: thrust misalignment, CG play, wind);
# then the motor guide over the whole corpus as a library.
# Each rate is the median of REPEATS runs (5), each Monte Carlo run beside a full one.
# Usage: bash scripts/bench-sweeps.sh [SAMPLES [REPEATS]]   (the others fly a tenth of SAMPLES)
set -euo pipefail
cd "$(dirname "$0")/.."
samples="${1:-100000}"
repeats="${2:-5}"
cargo build --release -q -p thrust-cli
thrust=target/release/thrust
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
grep -v '^rail_angle_deg' examples/alpha_a8_dispersion.toml > "$work/a8_vertical.toml"
sed -i "s|name = \"Estes A8-3\"|file = \"$PWD/motors/Estes_A8.eng\"\ndelay_s = 3|" "$work/a8_vertical.toml"
sed "s|^file = \"|file = \"$PWD/examples/|" examples/alpha_parts_c6.toml > "$work/parts_6dof.toml"
cat >> "$work/parts_6dof.toml" <<'TOML'

[dispersion]
thrust_misalignment_deg = { normal = 0.5 }
cg_offset_m = { normal = 0.003 }
wind_mps = { normal = 1.0 }
total_impulse_percent = { normal = 3.0 }
TOML
rate() { # rocket samples threads [flags]
  "$thrust" mc "$1" --samples "$2" --threads "$3" "${@:4}" --format json 2>&1 >/dev/null | grep flights
}
# The median of the runs' flights/s, with the slowest and the fastest: the machine's speed
# swings by a third from one run to the next.
summary() { # file of `rate` lines
  grep -o '([0-9]* flights/s' "$1" | tr -d '(' | awk '{print $1}' | sort -n | awk '
    { v[NR] = $1 }
    END { printf "median %d flights/s (%d runs: %d to %d)", v[int((NR + 1) / 2)], NR, v[1], v[NR] }'
}
run() { # label rocket samples
  for threads in 1 2; do
    : > "$work/full"
    : > "$work/fast"
    # Interleaved, so both see the same moments of the machine.
    for _ in $(seq "$repeats"); do
      rate "$2" "$3" "$threads" --full-integration >> "$work/full"
      rate "$2" "$3" "$threads" >> "$work/fast"
    done
    echo "mc $1, $threads thread(s):"
    echo "  as sim flies it: $(summary "$work/full"); $(tail -n 1 "$work/full" | grep -o '[0-9]* evaluations a flight')"
    echo "  Monte Carlo:     $(summary "$work/fast"); $(tail -n 1 "$work/fast" | grep -o '[0-9]* evaluations a flight')"
  done
}
run "alpha_a8_dispersion.toml (3-DOF)" examples/alpha_a8_dispersion.toml "$samples"
run "A8-3 without the rail spread (1-DOF)" "$work/a8_vertical.toml" "$samples"
run "two_stage_c6.toml (staged, 3-DOF)" examples/two_stage_c6.toml "$((samples / 10))"
run "alpha_parts_c6.toml + dispersion (by parts, 6-DOF)" "$work/parts_6dof.toml" "$((samples / 10))"
corpus=../shared/corpus
if [ -d "$corpus" ]; then
  for rocket in examples/alpha_a8.toml examples/l850_dual_deploy.toml; do
    start=$(date +%s.%N)
    "$thrust" guide "$rocket" --library "$corpus" --format json > "$work/guide.json" 2>/dev/null
    end=$(date +%s.%N)
    motors=$(grep -c '"motor"' "$work/guide.json")
    echo "guide $(basename "$rocket") over $corpus: $motors motors in $(echo "$end - $start" | bc) s"
  done
else
  echo "guide: $corpus not found, skipped"
fi
