"""Benchmark of the vectorized finger model (figures printed; nothing asserted).

Prints: configurations/s of evaluate() on 10^6 configurations (best of three runs, and the first), of a plain Python loop over the same
function on 10^4 single configurations, their ratio, the peak memory of the vectorized run
(tracemalloc, numpy allocations, in an untimed second run), and the time of a 200 x 200 stability map with its PNG.
Targets (issues 3, 10): >= 1e6 configurations/s (on numba's threads: all cores), ratio >= 100, map + PNG < 2 s.
The vectorized figure is evaluate()'s whole call: the compiled pass and the allocation of its results.
"""
from __future__ import annotations

import argparse
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

from hand_grasp.cli.stability_map import write_png
from hand_grasp.model import FingerParams, evaluate, home
from hand_grasp.model.kernel import PARALLEL_MIN
from hand_grasp.model.maps import stability_map


def configurations(p: FingerParams, n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return home(p).q + rng.uniform([-0.2, -0.4, 0.0, 0.0], [0.6, 0.4, 1.2, 1.2], size=(n, 4))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument('--n', type=int, default=1_000_000)
    ap.add_argument('--n-loop', type=int, default=10_000)
    a = ap.parse_args()
    p = FingerParams()
    # warm-up: layout cache and compiled code, serial (the loop's single configurations) and threaded
    evaluate(p, configurations(p, 1)[0])
    evaluate(p, configurations(p, 2 * PARALLEL_MIN))

    q = configurations(p, a.n)
    times = []
    for _ in range(3):   # the first run also pays the first touch of ~0.2 GB of output pages
        t0 = time.perf_counter()
        c = evaluate(p, q)
        times.append(time.perf_counter() - t0)
    dt_vec = min(times)
    rate_vec = a.n / dt_vec
    # memory in a second run: tracemalloc slows every allocation, so it must not be in the timed one
    tracemalloc.start()
    evaluate(p, q)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()

    ql = configurations(p, a.n_loop, seed=1)
    t0 = time.perf_counter()
    for qi in ql:
        evaluate(p, qi)
    dt_loop = time.perf_counter() - t0
    rate_loop = a.n_loop / dt_loop

    t2 = np.linspace(home(p).theta2 - 0.5, home(p).theta2 + 0.5, 200)
    t6 = np.linspace(home(p).theta6 - 0.3, home(p).theta6 + 1.5, 200)
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        m = stability_map(p, t2, t6)
        write_png(m, Path(d) / 'map.png')
        dt_map = time.perf_counter() - t0

    print(f'vectorized: {a.n} configurations in {dt_vec:.3f} s = {rate_vec:,.0f} configurations/s, best of 3 '
          f'(first run {times[0]:.3f} s = {a.n / times[0]:,.0f}/s; valid {c.valid.mean():.3f})')
    print(f'python loop: {a.n_loop} configurations in {dt_loop:.3f} s = {rate_loop:,.0f} configurations/s')
    print(f'ratio vectorized / loop: {rate_vec / rate_loop:,.0f}')
    print(f'peak traced memory of the vectorized run: {peak / 2**20:.1f} MiB')
    print(f'200 x 200 stability map + PNG: {dt_map:.3f} s')


if __name__ == '__main__':
    main()
