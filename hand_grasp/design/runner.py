"""Running a study: where designs are scored (in-process or on Dask), the results file, the optimiser.

* :class:`SerialEvaluator` scores designs one after the other in this process (no Dask).
* :class:`DaskEvaluator` submits them to a ``distributed.Client`` (an embedded ``LocalCluster`` or a
  scheduler's address) and yields each result as it completes; Dask reschedules the designs of a
  worker that dies, and each design's task has a key of its own, so none is lost or done twice.
* :class:`ResultsFile` streams one CSV row per design as it arrives, reads a file back for
  ``--resume`` (rows of another study are refused), and at the end rewrites the file in the study's
  design order, so that the same study gives the same file whichever evaluator ran it.
* :class:`Study` ties them together: :meth:`Study.evaluate` returns the results of a list of designs
  in order, computing only those not already known; :func:`optimize` maps
  ``scipy.optimize.differential_evolution``'s ``workers`` onto it.
"""
from __future__ import annotations

import csv
import os
from pathlib import Path
from typing import Callable, Iterable, Iterator, Mapping, Sequence

import numpy as np

from .score import DesignResult, StudyContext, design_id, evaluate_design, objective, rank_key
from .spec import Bound

FIXED_COLUMNS = ('score', 'margin', 'parts_grasped', 'grasped', 'error')


class ResultsError(ValueError):
    """A results file that cannot be resumed (another study's, or not a results file)."""


# -- evaluators ------------------------------------------------------------------------------------
class SerialEvaluator:
    """Scores designs in this process, in order."""

    name = 'serial'

    def __init__(self, ctx: StudyContext) -> None:
        self.ctx = ctx
        self.fingerprint = ctx.fingerprint()

    def run(self, designs: Sequence[Mapping[str, float]]) -> Iterator[DesignResult]:
        for values in designs:
            yield evaluate_design(values, self.ctx, fingerprint=self.fingerprint)

    def close(self) -> None:
        pass


#: the embedded LocalCluster's settings (DaskEvaluator): less of its own housekeeping on a small machine
LOCAL_CLUSTER_CONFIG = {'distributed.worker.profile.enabled': False, 'distributed.admin.tick.interval': '1s',
                        'distributed.admin.system-monitor.interval': '2s',
                        'distributed.worker.memory.monitor-interval': '500ms'}

#: designs per Dask task at most: the scheduler and client spend about 14 ms of CPU per task (bench_study),
#: a design takes about 0.1 s; a batch of a few keeps them under a tenth of a core on two workers
MAX_BATCH = 8


def batch_sizes(n_designs: int, n_workers: int) -> list[int]:
    """Designs per task, in submission order (guided self-scheduling): each task takes a quarter of
    a worker's share of what is left (at most MAX_BATCH, at least 1), so the first tasks are large
    (little overhead) and the last ones single designs: the workers finish together instead of one
    waiting for another's last batch. Sums to n_designs."""
    sizes, left, per = [], n_designs, 4 * max(1, n_workers)
    while left > 0:
        n = max(1, min(MAX_BATCH, left // per))
        sizes.append(n)
        left -= n
    return sizes


def evaluate_designs(designs: Sequence[Mapping[str, float]], ctx: StudyContext,
                     fingerprint: str | None = None) -> list[DesignResult]:
    """evaluate_design for each of a batch (one Dask task)."""
    return [evaluate_design(d, ctx, fingerprint=fingerprint) for d in designs]


class DaskEvaluator:
    """Scores designs on a Dask cluster: ``scheduler`` 'local' (an embedded LocalCluster of
    ``workers`` single-threaded processes) or the address of a running scheduler (tcp://HOST:PORT)."""

    def __init__(self, ctx: StudyContext, scheduler: str = 'local', workers: int | None = None,
                 timeout: float = 30.0) -> None:
        import logging

        from distributed import Client, LocalCluster
        self.ctx = ctx
        self.fingerprint = ctx.fingerprint()
        self.cluster = None
        if scheduler == 'local':
            import dask
            n = workers or os.cpu_count() or 1
            # the workers' statistical profiler samples every thread's stack each 10 ms, in Python: with
            # tasks of 0.1 s it took a fifth of each worker's CPU (bench_study). Without a dashboard
            # nobody reads it, nor the event-loop ticks (each 20 ms in every process) and system
            # monitors; the memory monitors (a worker's limit) stay, at 0.5 s. The nannies pass this
            # configuration on to the worker processes
            with dask.config.set(LOCAL_CLUSTER_CONFIG):
                self.cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                            dashboard_address=None, silence_logs=logging.ERROR)
            self.client = Client(self.cluster, timeout=timeout)
            self.name = f'local cluster, {n} worker processes'
        else:
            self.client = Client(scheduler, timeout=timeout)
            n = len(self.client.scheduler_info().get('workers', {}))
            self.name = f'scheduler {scheduler} ({n} workers now)'

    def run(self, designs: Sequence[Mapping[str, float]]) -> Iterator[DesignResult]:
        """The designs' results as they arrive, in batches of :func:`batch_sizes` designs per task."""
        from distributed import as_completed
        designs = [dict(d) for d in designs]
        ends = np.cumsum([0, *batch_sizes(len(designs), self.n_workers())])
        batches = [designs[a:b] for a, b in zip(ends[:-1], ends[1:])]
        keys = [f'designs-{design_id(b[0], self.ctx, self.fingerprint)}-{len(b)}' for b in batches]
        futures = self.client.map(evaluate_designs, batches, key=keys, ctx=self.ctx, fingerprint=self.fingerprint,
                                  pure=False)
        try:
            for fut in as_completed(futures):
                rs = fut.result()
                fut.release()
                yield from rs
        finally:
            for fut in futures:            # an interruption: nothing is left running for this client
                if not fut.done():
                    fut.cancel()

    def n_workers(self) -> int:
        return max(1, len(self.client.scheduler_info().get('workers', {})))

    def close(self) -> None:
        try:
            self.client.close()
        finally:
            if self.cluster is not None:
                self.cluster.close()


# -- results file ------------------------------------------------------------------------------------
def _fmt(v: float) -> str:
    return repr(float(v))


class ResultsFile:
    """The CSV of a study: ``design_id``, the varied parameters (SI), ``score``, ``margin`` (N),
    ``parts_grasped``, ``grasped`` (the parts' names, ';'-separated), ``error``; one row per design."""

    def __init__(self, path: Path, names: Sequence[str], fingerprint: str, *, resume: bool,
                 overwrite: bool = False) -> None:
        self.path = Path(path)
        self.names = list(names)
        self.columns = ['design_id', *self.names, *FIXED_COLUMNS]
        self.prefix = fingerprint[:6] + '-'
        self.known: dict[str, DesignResult] = {}
        self.order: list[str] = []             # ids in file order
        if self.path.exists() and resume:
            self._read()
        elif self.path.exists() and not overwrite:
            raise ResultsError(f'{self.path} exists: --resume continues that study, --overwrite starts again')
        self.resumed = len(self.known)
        self._rewrite(self.order)              # a torn last row of an interrupted run is dropped here
        self.fh = open(self.path, 'a', newline='')
        self.writer = csv.writer(self.fh)

    def _read(self) -> None:
        with open(self.path, newline='') as fh:
            text = fh.read()
        lines = text.splitlines(keepends=True)
        if lines and not lines[-1].endswith('\n'):
            lines = lines[:-1]                  # torn by an interruption: computed again
        rows = list(csv.reader(lines))
        if not rows:
            return
        if rows[0] != self.columns:
            raise ResultsError(f'{self.path}: columns {rows[0]} are not this study\'s {self.columns}')
        for n, row in enumerate(rows[1:], start=2):
            if len(row) != len(self.columns):
                raise ResultsError(f'{self.path}: line {n} has {len(row)} fields, not {len(self.columns)}')
            if not row[0].startswith(self.prefix):
                raise ResultsError(f'{self.path}: line {n}: design {row[0]} is of another study (parts, base '
                                   'design, f10, simulator or evaluator differ); write to another --out')
            try:
                r = self.parse(row)
            except ValueError as exc:
                raise ResultsError(f'{self.path}: line {n}: not a results row ({exc})') from None
            if r.design_id not in self.known:
                self.order.append(r.design_id)
            self.known[r.design_id] = r

    def parse(self, row: Sequence[str]) -> DesignResult:
        d = dict(zip(self.columns, row))
        values = {k: float(d[k]) for k in self.names}
        grasped = tuple(x for x in d['grasped'].split(';') if x)
        return DesignResult(d['design_id'], values, float(d['score']), float(d['margin']), int(d['parts_grasped']),
                            grasped, d['error'])

    def row(self, r: DesignResult) -> list[str]:
        return ([r.design_id, *(_fmt(r.values[k]) for k in self.names), _fmt(r.score), _fmt(r.margin),
                 str(r.parts_grasped), ';'.join(r.grasped), r.error])

    def write(self, r: DesignResult) -> None:
        """Append a design's row (flushed: a crash loses at most the row being written)."""
        self.writer.writerow(self.row(r))
        self.fh.flush()
        if r.design_id not in self.known:
            self.order.append(r.design_id)
        self.known[r.design_id] = r

    def _rewrite(self, ids: Iterable[str]) -> None:
        tmp = self.path.with_name(self.path.name + '.tmp')
        with open(tmp, 'w', newline='') as fh:
            w = csv.writer(fh)
            w.writerow(self.columns)
            for i in ids:
                w.writerow(self.row(self.known[i]))
        os.replace(tmp, self.path)

    def finalize(self, order: Sequence[str]) -> None:
        """Rewrite the file: the designs of ``order`` first (the study's order), then any other rows
        of the file in their order."""
        self.fh.close()
        seen: set[str] = set()
        ids = [i for i in [*order, *self.order] if i in self.known and not (i in seen or seen.add(i))]
        self._rewrite(ids)
        self.fh = open(self.path, 'a', newline='')
        self.writer = csv.writer(self.fh)

    def close(self) -> None:
        self.fh.close()


# -- the study ---------------------------------------------------------------------------------------
class Study:
    """Designs scored once each, rows streamed to the results file, best kept."""

    def __init__(self, ctx: StudyContext, names: Sequence[str], evaluator, results: ResultsFile,
                 progress: Callable[[DesignResult, bool], None] | None = None) -> None:
        self.ctx = ctx
        self.names = list(names)
        self.fingerprint = ctx.fingerprint()
        self.evaluator = evaluator
        self.results = results
        self.progress = progress
        self.order: list[str] = []            # ids in the order the study asked for them
        self.computed = 0                     # designs computed by this run
        self.reused = 0                       # designs taken from the results file
        self.best: DesignResult | None = None

    def _seen(self, r: DesignResult) -> None:
        if r.error:
            return
        if self.best is None or rank_key(r.score, r.margin) > rank_key(self.best.score, self.best.margin):
            self.best = r

    def evaluate(self, designs: Sequence[Mapping[str, float]]) -> list[DesignResult]:
        """The results of ``designs`` (in order); those not in the results file are computed."""
        designs = [{k: float(d[k]) for k in self.names} for d in designs]
        ids = [design_id(d, self.ctx, self.fingerprint) for d in designs]
        todo: dict[str, dict[str, float]] = {}
        for i, d in zip(ids, designs):
            if i not in self.order:
                self.order.append(i)
                if i in self.results.known:
                    self.reused += 1
                    self._seen(self.results.known[i])
                    if self.progress:
                        self.progress(self.results.known[i], False)
            if i not in self.results.known:
                todo.setdefault(i, d)
        if todo:
            for r in self.evaluator.run(list(todo.values())):
                self.results.write(r)
                self.computed += 1
                self._seen(r)
                if self.progress:
                    self.progress(r, True)
        return [self.results.known[i] for i in ids]

    def finalize(self) -> None:
        self.results.finalize(self.order)


def de_population(n_params: int, budget: int) -> tuple[int, int]:
    """(population size, generations after the first) of the optimiser for ``budget`` designs: 5 per
    parameter, 5 to 15, as many generations as the budget holds (at most budget designs in all)."""
    pop = max(5, min(15, 5 * n_params, budget))
    return pop, max(0, budget // pop - 1)


def optimize(study: Study, bounds: Sequence[Bound], budget: int, seed: int,
             x0: Mapping[str, float] | None = None) -> int:
    """scipy.optimize.differential_evolution over ``bounds`` with at most ``budget`` designs, its
    ``workers`` mapped onto ``study`` (each generation scored as one batch, in parallel on Dask),
    deterministic for a seed. The initial population is a Latin hypercube of ``seed`` with ``x0`` as
    its first member when it lies within the bounds. Returns the generations run."""
    from scipy.optimize import differential_evolution
    from scipy.stats import qmc

    d = len(bounds)
    pop, maxiter = de_population(d, budget)
    if budget < pop:
        raise ValueError(f'--budget {budget}: the optimiser needs at least {pop} designs (one population)')
    lo = np.array([b.lo for b in bounds])
    hi = np.array([b.hi for b in bounds])
    init = qmc.scale(qmc.LatinHypercube(d=d, rng=np.random.default_rng(seed)).random(pop), lo, hi)
    if x0 is not None:
        x = np.array([x0[b.name] for b in bounds], float)
        if np.all(x >= lo) and np.all(x <= hi):
            init[0] = x
    weights = study.ctx.weights
    generations = 0

    def as_values(x: np.ndarray) -> dict[str, float]:
        return {b.name: float(v) for b, v in zip(bounds, x)}

    def mapper(func, population: Iterable[np.ndarray]) -> list[float]:
        nonlocal generations
        rs = study.evaluate([as_values(np.asarray(x)) for x in population])
        generations += 1
        return [objective(r.score, r.margin, weights) for r in rs]

    def never_called(x: np.ndarray) -> float:         # the mapper computes the objective itself
        raise AssertionError('differential_evolution evaluated outside its workers map')

    differential_evolution(never_called, list(zip(lo, hi)), init=init, maxiter=maxiter, rng=seed,
                           workers=mapper, updating='deferred', polish=False, tol=0.0, atol=0.0)
    return generations


def best_of(results: Iterable[DesignResult]) -> DesignResult | None:
    """The best valid design: highest score, then margin; the first in order among equals."""
    best = None
    for r in results:
        if r.error:
            continue
        if best is None or rank_key(r.score, r.margin) > rank_key(best.score, best.margin):
            best = r
    return best


