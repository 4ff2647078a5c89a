"""The campaign directory as shared state: one campaign at a time (an exclusive lock held
while it runs), temporaries of killed campaigns removed on the next start, and the status a
reader can trust (docs/montecarlo.md, "Robustness")."""

from __future__ import annotations

import contextlib
import os
import shutil
import socket
from pathlib import Path

LOCK_FILE = ".campaign.lock"
SCRATCH_PREFIX = "formflight-"


class CampaignMismatch(ValueError):
    """The directory holds another campaign (scenario or root seed)."""


class CampaignLocked(CampaignMismatch):
    """Another campaign is running in the directory."""


class CampaignIncomplete(RuntimeError):
    """The executor failed (e.g. the Dask scheduler was lost): some runs were not run; they
    stay missing on disk, so a plain resume computes them."""


def _holder(path: Path) -> str:
    try:
        text = path.read_text(encoding="utf-8").strip()
    except OSError:
        text = ""
    return text or "another process"


@contextlib.contextmanager
def campaign_lock(out_dir: Path):
    """Hold an exclusive lock on the campaign directory for the block.

    flock: released by the kernel when the holder dies, even by SIGKILL, so a killed
    campaign never leaves the directory locked (local file systems; NFS needs lockd).

    Parameters
    ----------
    out_dir : pathlib.Path
        The campaign directory.

    Yields
    ------
    None
        While the lock is held.

    Raises
    ------
    CampaignLocked
        Another process holds it (naming the holder).
    """
    import fcntl

    path = Path(out_dir) / LOCK_FILE
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        raise CampaignLocked(
            f"--out = {str(out_dir)!r}: a campaign is running in this directory ({_holder(path)}); "
            "allowed: a directory no running campaign uses (wait for it to end or stop it)") from None
    try:
        os.ftruncate(fd, 0)
        os.write(fd, f"pid {os.getpid()} on {socket.gethostname()}\n".encode())
        yield
    finally:
        fcntl.flock(fd, fcntl.LOCK_UN)
        os.close(fd)


def is_locked(out_dir: Path) -> bool:
    """Whether a campaign holds the lock of a directory now.

    Parameters
    ----------
    out_dir : pathlib.Path
        The campaign directory.

    Returns
    -------
    bool
        True while a campaign holds it.
    """
    import fcntl

    path = Path(out_dir) / LOCK_FILE
    if not path.exists():
        return False
    fd = os.open(path, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    finally:
        os.close(fd)
    return False


def campaign_status(out_dir: Path) -> str | None:
    """The campaign's status from its manifest.

    Parameters
    ----------
    out_dir : pathlib.Path
        The campaign directory.

    Returns
    -------
    str or None
        The manifest's status, "interrupted" for "running" with no live holder of the lock
        (the campaign was killed); None without a manifest.
    """
    from formflight.io.results import read_json

    path = Path(out_dir) / "manifest.json"
    if not path.exists():
        return None
    status = read_json(path).get("status")
    if status == "running" and not is_locked(out_dir):
        return "interrupted"
    return status


def remove_temporaries(out_dir: Path) -> list[Path]:
    """Delete the temporary files an atomic write left when its process was killed.

    In the campaign directory and its runs/ and plots/; call only while holding the lock.

    Parameters
    ----------
    out_dir : pathlib.Path
        The campaign directory.

    Returns
    -------
    list of pathlib.Path
        The files removed.
    """
    gone = []
    for sub in (Path(out_dir), Path(out_dir) / "runs", Path(out_dir) / "plots"):
        if sub.is_dir():
            for p in sub.glob(".*.tmp"):
                with contextlib.suppress(FileNotFoundError):
                    p.unlink()
                    gone.append(p)
    return gone


def scratch_prefix(index: int) -> str:
    """Name prefix of a run's scratch directory; it carries the pid.

    Parameters
    ----------
    index : int
        Run index.

    Returns
    -------
    str
        The prefix, so the scratch of a killed process can be told from a live one's.
    """
    return f"{SCRATCH_PREFIX}{os.getpid()}-run{index}-"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_dead_scratch(scratch: str | None) -> None:
    """Remove run scratch directories of processes that no longer exist (this machine).

    Parameters
    ----------
    scratch : str or None
        Directory the scratch directories live in (default: the system's temporary directory).
    """
    import tempfile

    base = Path(scratch or tempfile.gettempdir())
    if not base.is_dir():
        return
    for p in base.glob(f"{SCRATCH_PREFIX}*-run*"):
        pid = p.name[len(SCRATCH_PREFIX):].split("-", 1)[0]
        if pid.isdigit() and not _alive(int(pid)):
            shutil.rmtree(p, ignore_errors=True)


def one_line(text: str, limit: int = 400) -> str:
    """Text on one line (whitespace runs become one space), cut to a length.

    Parameters
    ----------
    text : str
        The text.
    limit : int
        Largest length [characters].

    Returns
    -------
    str
        The line.
    """
    flat = " ".join(str(text).split())
    return flat if len(flat) <= limit else f"{flat[:limit - 30]}... ({len(flat)} characters)"


class _OneLineLogs:
    """A logging filter: each record becomes one trimmed line, its traceback dropped."""

    def filter(self, record) -> bool:
        text = record.getMessage()
        if record.exc_info and record.exc_info[1] is not None:
            text = f"{text} ({type(record.exc_info[1]).__name__}: {record.exc_info[1]})"
        record.msg, record.args = one_line(text, 300), ()
        record.exc_info = record.exc_text = record.stack_info = None
        return True


_ONE_LINE = _OneLineLogs()


def one_line_dask_logs() -> None:
    """From the first Dask campaign on, Dask's log records (reconnect attempts, lost
    connections) are one line each on stderr instead of multi-line tracebacks. Installed for
    the rest of the process: the client's event loop still logs after the campaign returns."""
    import logging

    for h in [*logging.getLogger("distributed").handlers, logging.lastResort]:
        if h is not None and _ONE_LINE not in h.filters:
            h.addFilter(_ONE_LINE)
