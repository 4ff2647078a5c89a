#!/usr/bin/env bash
# The whole test suite, Rust and Python, from a fresh machine with Python 3.11 and Rust.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m pip install --quiet --upgrade pip >/dev/null 2>&1 || true
# The report test loads report.html in Debian's chromium.
if ! command -v chromium >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
    else
        echo "chromium is needed for the report test: install Debian's chromium package" >&2
    fi
fi
python3 -m pip install --quiet -e '.[test,docs]'
# Hygiene: formatting and lints (the ruff version comes with the test extra).
cargo fmt --all --check
cargo clippy --release -p formflight-core --all-targets -- -D warnings
cargo clippy --release -p formflight-py --all-targets -- -D warnings
# The MSRV (Cargo.toml's rust-version) builds the locked dependencies, where that toolchain is
# installed (`rustup toolchain install <msrv> --profile minimal`); skipped, and said so, elsewhere.
msrv=$(sed -n 's/^rust-version = "\(.*\)"$/\1/p' Cargo.toml)
if command -v rustup >/dev/null 2>&1 && rustup toolchain list | grep -q "^$msrv-"; then
    cargo "+$msrv" check --workspace --all-targets --locked
else
    echo "MSRV check skipped: the Rust $msrv toolchain is not installed" >&2
fi
python3 -m ruff check python tests bench examples scripts
# Types: the package (pydantic plugin) and the native module's stub against the module.
python3 -m mypy
python3 -m mypy.stubtest formflight._core
cargo test --release -p formflight-core
python3 -m pytest -q
# The documentation site, warnings as errors (broken links, docstrings that do not parse).
# Not --quiet: it silences the warnings before --strict counts them, and the build passes.
NO_MKDOCS_2_WARNING=1 python3 -m mkdocs build --strict --site-dir "$(mktemp -d)"
# The manylinux wheel installs and flies the CanX-4&5 mission where no Rust toolchain is.
bash scripts/wheel_check.sh canx45
