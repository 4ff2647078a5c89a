"""A Dask scheduler and workers as separate processes on 127.0.0.1, started and stopped by
the tests that need them."""

from __future__ import annotations

import socket
import subprocess
import sys
from pathlib import Path

PY = sys.executable


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_scheduler(port: int, log: Path) -> subprocess.Popen:
    return subprocess.Popen([PY, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", str(port),
                             "--no-dashboard"], stdout=log.open("w"), stderr=subprocess.STDOUT)


def start_worker(address: str, name: str, log: Path) -> subprocess.Popen:
    # No nanny: killing this process really takes the worker away.
    return subprocess.Popen([PY, "-m", "distributed.cli.dask_worker", address, "--nthreads", "1", "--no-nanny",
                             "--host", "127.0.0.1", "--no-dashboard", "--memory-limit", "0", "--name", name],
                            stdout=log.open("w"), stderr=subprocess.STDOUT)


def wait_workers(address: str, n: int, timeout: float = 60.0) -> None:
    from distributed import Client

    with Client(address, timeout=timeout) as c:
        c.wait_for_workers(n, timeout=timeout)


def stop(proc: subprocess.Popen) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)
