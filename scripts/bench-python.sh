#!/usr/bin/env bash
# 10,000 Monte Carlo flights of the dispersion example from Python (`thrust.monte_carlo`,
# results as NumPy arrays) beside the same run of the release binary (`thrust mc`), one
# after the other in this run, three times each. Needs the package built: run
# scripts/python-tests.sh first (it keeps its environment in cargo's target folder).
set -euo pipefail
cd "$(dirname "$0")/.."
target=$(cargo metadata --format-version 1 --no-deps \
  | python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
venv="$target/python-venv"
[[ -x "$venv/bin/python" ]] || { echo "no $venv: run scripts/python-tests.sh first" >&2; exit 1; }
(cd crates/python && VIRTUAL_ENV="$venv" "$venv/bin/maturin" develop -q)
cargo build -q --release -p thrust-cli
rocket=examples/alpha_a8_dispersion.toml
"$venv/bin/python" - "$rocket" "$target/release/thrust" <<'PY'
import subprocess, sys, time
import thrust
rocket, binary = sys.argv[1], sys.argv[2]
for round in range(3):
    started = time.perf_counter()
    run = thrust.monte_carlo(rocket, 10_000, seed=1)
    elapsed = time.perf_counter() - started
    apogees = run["per_sample"]["apogee_m"]
    print(f"python  thrust.monte_carlo, 10,000 flights: {elapsed:.3f} s ({10_000 / elapsed:,.0f} flights/s), "
          f"arrays {apogees.shape}, mean apogee {apogees.mean():.3f} m")
    started = time.perf_counter()
    done = subprocess.run([binary, "mc", rocket, "--samples", "10000", "--seed", "1", "--format", "json"],
                          capture_output=True, text=True, check=True)
    elapsed = time.perf_counter() - started
    print(f"binary  thrust mc, 10,000 flights (whole process): {elapsed:.3f} s; it says: {done.stderr.strip()}")
PY
