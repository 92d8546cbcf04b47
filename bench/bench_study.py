"""Benchmark of design studies (figures printed; nothing asserted).

Grasp evaluations (one design closed on one part to rest, then judged) per second:
1. in-process, serially (hand_grasp.design.score.evaluate_design in a loop);
2. on an embedded Dask LocalCluster of 1 and of 2 worker processes (after each worker has loaded the
   compiled kernels), and the ratio 2 workers / 1;
3. peak resident memory of each worker (ru_maxrss).

Designs: a Latin hypercube over config/study.yaml (96 by default: with grasps at ~3 ms, 24 designs took
0.7 s on two workers, and the cluster's start-up of each task round made the ratio a measure of
latency, 1.55x, rather than of throughput); parts: config/parts/machined.yaml. The issue's
targets: >= 100 grasp evaluations/s per worker and 2 workers >= 1.8x one. On a machine shared with other work the figures move with its load.

    ./run.sh bench bench_study [--designs N] [--parts FILE] [--spec FILE]
"""
from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def peak_kib() -> int:
    """KiB, this process's peak resident memory."""
    import resource
    return int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)


def cpu_s() -> float:
    """s of CPU this process has used."""
    return time.process_time()


def warm(ctx) -> int:
    """One grasp in a worker, so that imports and the kernels' compilation cache are loaded."""
    from hand_grasp.design.score import evaluate_design
    evaluate_design({}, type(ctx)(ctx.base, ctx.parts[:1], ctx.f10, ctx.sim, ctx.hand, ctx.closing))
    return os.getpid()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--designs', type=int, default=96)
    ap.add_argument('--parts', type=Path, default=ROOT / 'config' / 'parts' / 'machined.yaml')
    ap.add_argument('--spec', type=Path, default=ROOT / 'config' / 'study.yaml')
    a = ap.parse_args()

    from hand_grasp.design.parts import load_parts
    from hand_grasp.design.runner import DaskEvaluator, SerialEvaluator
    from hand_grasp.design.sampling import lhs_designs
    from hand_grasp.design.score import StudyContext
    from hand_grasp.design.spec import load_spec
    spec, fam = load_spec(a.spec), load_parts(a.parts)
    ctx = StudyContext(spec.base, fam.parts, spec.f10, spec.sim, spec.hand, spec.closing)
    designs = lhs_designs(spec.bounds, a.designs, 0)
    n = len(designs) * len(fam)
    print(f'{len(designs)} designs x {len(fam)} parts = {n} grasp evaluations; closing dt {spec.closing.dt:g} s, '
          f'at most {spec.closing.max_time:g} s; {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}')

    warm(ctx)
    ev = SerialEvaluator(ctx)
    t0, c0 = time.perf_counter(), time.process_time()
    serial = {r.design_id: r for r in ev.run(designs)}
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(f'serial (in-process): {n / wall:.2f} grasp evaluations/s ({n / cpu:.2f} per CPU second), '
          f'{wall / len(designs):.2f} s per design; peak memory {peak_kib() / 1024:.0f} MiB')

    rates = {}
    for workers in (1, 2):
        ev = DaskEvaluator(ctx, 'local', workers)
        try:
            pids = ev.client.run(warm, ctx)                      # every worker loaded
            c0 = ev.client.run(cpu_s)
            t0, m0 = time.perf_counter(), time.process_time()
            got = {r.design_id: r for r in ev.run(designs)}
            wall, main_cpu = time.perf_counter() - t0, time.process_time() - m0
            cpu = sum(v - c0[k] for k, v in ev.client.run(cpu_s).items())
            mem = ev.client.run(peak_kib)
        finally:
            ev.close()
        same = all(got[k].score == serial[k].score and (got[k].margin == serial[k].margin or
                                                        (got[k].margin != got[k].margin and
                                                         serial[k].margin != serial[k].margin))
                   and got[k].grasped == serial[k].grasped for k in serial) and len(got) == len(serial)
        rates[workers] = n / wall
        print(f'LocalCluster, {workers} worker(s): {n / wall:.2f} grasp evaluations/s '
              f'({n / wall / workers:.2f} per worker, {n / cpu:.2f} per worker CPU second); peak memory per worker '
              f'{", ".join(f"{v / 1024:.0f} MiB" for v in mem.values())}; same results as serial: '
              f'{"yes" if same else "NO"} ({len(pids)} workers); scheduler and client (this process) '
              f'{100 * main_cpu / wall:.0f} % of a core')
    print(f'2 workers / 1 worker: {rates[2] / rates[1]:.2f}x (target >= 1.8x; load average now '
          f'{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)')
    print(f'per worker: {rates[1]:.2f} grasp evaluations/s (target >= 100/s)')


if __name__ == '__main__':
    main()
