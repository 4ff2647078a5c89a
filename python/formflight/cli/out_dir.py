"""The `--out` directory of `formflight run`: new or empty, or a previous run's with --force."""

from __future__ import annotations

import json
from pathlib import Path


def prepare_out_dir(out: Path, force: bool = False) -> None:
    """Check (and with `force`, clear) a results directory before a run.

    Parameters
    ----------
    out : Path
        The results directory; created later by the run if missing.
    force : bool
        Remove the files a previous run listed in ``out/manifest.json`` (and the manifest)
        instead of refusing a non-empty directory. Files no manifest lists are kept.

    Raises
    ------
    ValueError
        `out` is a file, or a non-empty directory without `force`.
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out = {str(out)!r}: is a file; allowed: a new or empty directory")
    if not out.is_dir():
        return
    present = sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    if not present:
        return
    if not force:
        shown = ", ".join(present[:3]) + (", ..." if len(present) > 3 else "")
        raise ValueError(f"--out = {str(out)!r}: holds {len(present)} entries ({shown}); allowed: a new or "
                         "empty directory, or --force to replace a previous run's files")
    manifest = out / "manifest.json"
    if not manifest.is_file():
        return
    try:
        listed = json.loads(manifest.read_text(encoding="utf-8")).get("files", [])
    except (OSError, ValueError):
        listed = []
    for name in listed:
        p = out / str(name)
        # Only plain files directly inside `out`: a manifest never sends a removal elsewhere.
        if p.parent == out and p.is_file() and not p.is_symlink():
            p.unlink()
    manifest.unlink()
