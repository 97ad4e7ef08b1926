#!/usr/bin/env bash
# Installs what the browser tests need and the machine lacks: Debian's chromium (headless).
# Run as root (CI is); without root it says what to run and leaves the tests to skip.
set -euo pipefail
if command -v chromium > /dev/null 2>&1; then
  echo "chromium: $(chromium --version 2> /dev/null || echo present)"
  exit 0
fi
if [[ $(id -u) -ne 0 ]]; then
  echo "chromium is missing: run 'sudo apt-get install -y chromium' (browser tests will skip)" >&2
  exit 0
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q > /dev/null || true
apt-get install -y -q --no-install-recommends chromium > /dev/null
echo "chromium: $(chromium --version 2> /dev/null || echo installed)"
