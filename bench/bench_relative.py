"""Throughput of the relative-motion kernels through the Python API (batches in Rust).

Prints, for each kernel, the batch size and the time per element. Run:
    python bench/bench_relative.py
"""

from __future__ import annotations

import time

import numpy as np
from formflight import relative as rel

N_LEO = 1.0716e-3
MU = 3.986004415e14


def best_of(fn, repeats=5):
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    n = 100_000
    rng = np.random.default_rng(0)
    t = rng.uniform(0, 6000, n)
    x0 = rng.normal(size=(n, 6)) * [500, 500, 200, 0.3, 0.3, 0.1]
    xt = rng.normal(size=(n, 6)) * [500, 500, 200, 0.3, 0.3, 0.1]
    tf = rng.uniform(60, 2800, n)
    nu = rng.uniform(0, 2 * np.pi, n)
    cases = {
        "hcw_stm": lambda: rel.hcw_stm(N_LEO, t),
        "ya_stm (e = 0.1)": lambda: rel.ya_stm(0.1, 0.3, 7.5e6, MU, t),
        "hcw_two_impulse": lambda: rel.hcw_two_impulse(x0, xt, N_LEO, tf),
        "ya_two_impulse (e = 0.1)": lambda: rel.ya_two_impulse(x0, xt, 0.1, 0.3, 7.5e6, MU, tf),
        "elliptical_reference": lambda: rel.elliptical_reference("pco", 100.0, 0.1, nu, N_LEO),
        "solve_two_thrusts": lambda: rel.solve_two_thrusts(x0, xt, N_LEO, 4500.0, (200.0, 2200.0), (40.0, 30.0)),
    }
    print(f"{'kernel':28s} {'batch':>8s} {'per element':>14s}")
    for name, fn in cases.items():
        dt = best_of(fn)
        print(f"{name:28s} {n:8d} {dt / n * 1e9:11.0f} ns")


if __name__ == "__main__":
    main()
