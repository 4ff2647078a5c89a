#!/usr/bin/env bash
# The whole test suite, Rust and Python, from a fresh machine with Python 3.11 and Rust.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install --quiet --upgrade pip >/dev/null 2>&1 || true
python3 -m pip install --quiet -e '.[test]'
cargo test --release -p formflight-core
python3 -m pytest -q
