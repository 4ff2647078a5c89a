"""What else the machine was doing while a benchmark ran, for the figures' context."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def load_average() -> str:
    """The 1-minute load average and the core count, e.g. '3.41 on 2 cores'."""
    try:
        one = Path("/proc/loadavg").read_text().split()[0]
    except OSError:
        one = "?"
    return f"{one} on {os.cpu_count()} cores"


def cargo_bin(name: str) -> Path:
    """Build the release benchmark binary `name` of bench/rust and return its path."""
    cargo = shutil.which("cargo")
    if cargo is None:
        raise RuntimeError("cargo not found: the yardstick loop is a Rust binary (bench/rust)")
    out = subprocess.run([cargo, "build", "--release", "-q", "-p", "formflight-bench", "--bin", name],
                         cwd=ROOT, capture_output=True, text=True, timeout=1800)
    if out.returncode != 0:
        raise RuntimeError(f"cargo build of {name} failed: {out.stderr.strip()[-400:]}")
    return ROOT / "target" / "release" / name


def machine_busy_s() -> float:
    """CPU-seconds all processes have spent busy since boot (Linux /proc/stat), or NaN."""
    try:
        fields = [int(x) for x in Path("/proc/stat").read_text().splitlines()[0].split()[1:]]
    except (OSError, ValueError):
        return float("nan")
    idle = fields[3] + (fields[4] if len(fields) > 4 else 0)
    return (sum(fields[:8]) - idle) / os.sysconf("SC_CLK_TCK")
