#!/usr/bin/env bash
# Build the manylinux wheel (maturin's zig mode, no container), install it into a fresh
# venv whose PATH has no Rust toolchain, and fly a scenario with it.
# Usage: scripts/wheel_check.sh [SCENARIO] (default canx45); WHEEL_DIR to reuse built wheels.
set -euo pipefail
cd "$(dirname "$0")/.."
scenario="${1:-canx45}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
dist="${WHEEL_DIR:-$work/dist}"
if ! ls "$dist"/formflight-*manylinux*.whl >/dev/null 2>&1; then
    python3 -m pip install --quiet 'maturin>=1.9.4,<2' ziglang
    python3 -m maturin build --release --zig --compatibility manylinux2014 -o "$dist"
fi
wheel="$(ls "$dist"/formflight-*manylinux*.whl | head -n 1)"
echo "wheel: $(basename "$wheel")"
# The venv sees the system's site-packages for the dependencies (numpy, scipy, ...), never a
# formflight source tree; PATH keeps only the system directories.
python3 -m venv --system-site-packages "$work/venv"
clean_path="$work/venv/bin:/usr/local/bin:/usr/bin:/bin"
if PATH="$clean_path" command -v cargo >/dev/null 2>&1 || PATH="$clean_path" command -v rustc >/dev/null 2>&1; then
    echo "a Rust toolchain is on the clean PATH; the check would not prove anything" >&2
    exit 1
fi
env -i HOME="$work" PATH="$clean_path" PIP_DISABLE_PIP_VERSION_CHECK=1 "$work/venv/bin/python" -m pip install --quiet --no-deps "$wheel"
cd "$work"
env -i HOME="$work" PATH="$clean_path" "$work/venv/bin/python" -c \
    "import formflight, sys; assert formflight.__file__.startswith('$work/venv'), formflight.__file__; print('formflight', formflight.__version__, 'from', formflight.__file__)"
env -i HOME="$work" PATH="$clean_path" "$work/venv/bin/formflight" run "$scenario" --out "$work/out" > "$work/run.log"
tail -n 3 "$work/run.log"
test -s "$work/out/summary.json" && test -s "$work/out/manifest.json"
echo "wheel check ok: formflight run $scenario in a venv without Rust"
