#!/usr/bin/env bash
# Builds the Python package `thrust` into a virtual environment kept in cargo's target folder
# (maturin, pytest and NumPy from PyPI), runs its pytest suite, then installs it afresh with
# `pip install ./crates/python` into a new environment and runs the README's example there.
# Arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
python=${PYTHON:-python3}
target=$(cargo metadata --format-version 1 --no-deps \
  | "$python" -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
venv="$target/python-venv"
if [[ ! -x "$venv/bin/python" ]]; then
  "$python" -m venv "$venv"
fi
pip_install() { "$1/bin/pip" install -q --disable-pip-version-check "${@:2}"; }
pip_install "$venv" "maturin>=1.9,<2" "pytest>=7" "numpy>=1.21"
(cd crates/python && VIRTUAL_ENV="$venv" "$venv/bin/maturin" develop -q)
# pytest fails a run that collects no test (exit 5), as it should.
"$venv/bin/python" -m pytest -q crates/python/tests "$@"

echo "== pip install ./crates/python in a fresh environment"
fresh="$target/python-fresh-venv"
rm -rf "$fresh"
"$python" -m venv "$fresh"
CARGO_TARGET_DIR="$target" pip_install "$fresh" ./crates/python
"$fresh/bin/python" examples/python/readme_example.py
