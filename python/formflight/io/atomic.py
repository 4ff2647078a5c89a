"""Atomic, durable result files: written under a temporary name in the same folder,
given the mode a new file gets (0666 less the umask, so colleagues on a shared disk can
read results), flushed to disk, then renamed into place (and the folder entry synced).
A failure never leaves a half-written result."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

_UMASK: int | None = None


def current_umask() -> int:
    """The process umask, read without changing it (Linux /proc), else by a set-and-restore.

    Returns
    -------
    int
        The umask, e.g. 0o022.
    """
    global _UMASK
    if _UMASK is None:
        try:
            with open("/proc/self/status", encoding="ascii") as f:
                for line in f:
                    if line.startswith("Umask:"):
                        _UMASK = int(line.split()[1], 8)
        except OSError:
            pass
        if _UMASK is None:  # pragma: no cover - not Linux
            _UMASK = os.umask(0o022)
            os.umask(_UMASK)
    return _UMASK


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - platforms without directory handles
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path to write `path` through, renamed onto it on success.

    For libraries that want a file name. On success the file gets the umask's mode, is
    synced and renamed onto `path`; on failure it is removed and `path` is untouched.

    Parameters
    ----------
    path : str or pathlib.Path
        The file to write.

    Yields
    ------
    pathlib.Path
        The temporary file, in the same directory.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        fd, tmp_name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:  # name the file asked for, not the temporary one
        raise OSError(exc.errno, exc.strerror, str(path)) from None
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~current_umask())
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
        _fsync_dir(path.parent)
    finally:
        if tmp.exists():
            tmp.unlink()


@contextlib.contextmanager
def atomic_open(path: str | Path, encoding: str = "utf-8") -> Iterator[IO[str]]:
    """A text file to stream into; it appears at `path` only when the block succeeds.

    Parameters
    ----------
    path : str or pathlib.Path
        The file to write.
    encoding : str
        Text encoding.

    Yields
    ------
    typing.IO[str]
        The open temporary file.
    """
    with atomic_path(path) as tmp, open(tmp, "w", encoding=encoding, newline="\n") as f:
        yield f


def atomic_write_text(path: str | Path, text: str, encoding: str = "utf-8") -> Path:
    """Write text to a file atomically and durably.

    Parameters
    ----------
    path : str or pathlib.Path
        The file to write.
    text : str
        Its content.
    encoding : str
        Text encoding.

    Returns
    -------
    pathlib.Path
        `path`.
    """
    with atomic_open(path, encoding=encoding) as f:
        f.write(text)
    return Path(path)


def durable_replace(tmp: str | Path, path: str | Path) -> None:
    """Rename a finished file onto its name durably.

    Its data reaches the disk before the rename, the directory entry after it (fsync of the
    file, then of the folder).

    Parameters
    ----------
    tmp : str or pathlib.Path
        The finished file.
    path : str or pathlib.Path
        Its final name.
    """
    fd = os.open(tmp, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
    os.replace(tmp, path)
    dfd = os.open(Path(path).parent, os.O_RDONLY)
    try:
        os.fsync(dfd)
    finally:
        os.close(dfd)
