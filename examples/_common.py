"""Shared helpers of the example scripts: an output folder and a non-interactive backend."""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")


def out_dir(argv=None) -> Path:
    """Output folder: the first command-line argument, or examples/out/."""
    argv = sys.argv[1:] if argv is None else argv
    d = Path(argv[0]) if argv else Path(__file__).resolve().parent / "out"
    d.mkdir(parents=True, exist_ok=True)
    return d
