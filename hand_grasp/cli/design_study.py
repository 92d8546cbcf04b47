"""design_study: score finger designs on a family of parts (the simulated closing to rest, then the
paper's criterion on the contacts closed), by a grid, a Latin hypercube or an optimiser, in-process
or on a Dask cluster.

Score of a design: the weighted fraction of the family's parts it grasps (a part is grasped when
at least two fingers hold it and every closed contact has f >= 0 at rest under the holding force
f10), ties broken by the margin, the smallest f over the closed contacts of the parts it grasps (N).
The first row is the base design (the spec's base, default config/hand.yaml: the paper's Table).

This is the tool for parts; design_sweep scores a design by the stable fraction of a configuration
window of the finger alone (no simulation, no parts).

Results stream to the CSV as they arrive (one row per design), and the file is rewritten in the
study's order at the end. --resume continues an interrupted study: the designs already in the file
are not computed again (the same --seed gives the same designs and design_ids).

Schedulers: serial (in this process, no Dask), local (default: an embedded Dask LocalCluster of
--workers processes), or the address of a running Dask scheduler (tcp://HOST:PORT; start one with
`dask scheduler` and workers with `dask worker tcp://HOST:PORT`, each with hand_grasp importable).
"""
from __future__ import annotations

import argparse
import shlex
import signal
import sys
from pathlib import Path

import yaml

from hand_grasp.design.parts import PartsError, load_parts
from hand_grasp.design.runner import (DaskEvaluator, ResultsError, ResultsFile, SerialEvaluator, Study, best_of,
                                      de_population, optimize)
from hand_grasp.design.sampling import grid_designs, lhs_designs
from hand_grasp.design.score import DesignResult, StudyContext, design_params, evaluate_design
from hand_grasp.design.spec import SpecError, StudySpec, load_spec

PROG = 'design_study'
INTERRUPTED = 130          # 128 + SIGINT (SIGTERM: 143)


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--spec', type=Path, required=True, help='study spec YAML: parameters and bounds (config/study.yaml)')
    ap.add_argument('--parts', type=Path, required=True, help='parts family YAML (config/parts/machined.yaml)')
    ap.add_argument('--out', type=Path, required=True, help='results CSV, one row per design')
    ap.add_argument('--method', choices=('grid', 'lhs', 'optimize'), default='lhs',
                    help='grid, Latin hypercube (default) or scipy differential_evolution')
    ap.add_argument('--budget', type=int, default=24, help='designs to score (grid: at most; default 24)')
    ap.add_argument('--seed', type=int, default=0, help='seed of the Latin hypercube and the optimiser (default 0)')
    ap.add_argument('--scheduler', default='local', help='serial | local (default) | tcp://HOST:PORT of a Dask scheduler')
    ap.add_argument('--workers', type=int, default=None, help='worker processes of --scheduler local (default: one per core; a remote scheduler has its own)')
    ap.add_argument('--resume', action='store_true', help='continue the study in --out: skip the designs already there')
    ap.add_argument('--overwrite', action='store_true', help='start again when --out exists')
    ap.add_argument('--save-best', type=Path, help='write the best design as a ROS parameter file (hand_sim, '
                    'stability_monitor --params-file)')
    ap.add_argument('--png', type=Path, help='score against the two most influential parameters, best grasps drawn')
    ap.add_argument('--quiet', action='store_true', help='no progress bar')
    ap.add_argument('--verbose', action='store_true', help='a line per design')
    a = ap.parse_args(argv)
    if a.budget < 1:
        ap.error(f'--budget must be >= 1 (got {a.budget})')
    if a.workers is not None and a.workers < 1:
        ap.error(f'--workers must be >= 1 (got {a.workers})')
    if a.scheduler not in ('serial', 'local') and '://' not in a.scheduler:
        ap.error(f'--scheduler: serial, local or a scheduler address such as tcp://127.0.0.1:8786 (got {a.scheduler!r})')
    if a.resume and a.overwrite:
        ap.error('--resume and --overwrite exclude each other')
    return a


def param_file_text(p, spec: StudySpec, best: DesignResult, command: str, parts_source: str) -> str:
    """The best design as a ROS 2 parameter file (config/hand.yaml's layout), its provenance in the header."""
    ros = {'finger': p.as_dict()}
    if spec.hand_given:
        ros['hand'] = {'palm_radius': spec.hand.palm_radius, 'finger_spacing': spec.hand.finger_spacing}
    if spec.sim_given:      # the same hand.* section: both nodes read the springs under these names
        ros.setdefault('hand', {}).update({'stiffness': list(spec.sim.stiffness), 'damping': list(spec.sim.damping),
                                           'rest_offset': list(spec.sim.rest_offset),
                                           'link_thickness': spec.sim.link_thickness})
    header = (f'# Found by: {command}\n'
              f'# design {best.design_id}: score {best.score:.4f} (weighted fraction of the parts of {parts_source} '
              f'grasped at f10 = {spec.f10:g} N), margin {best.margin:.4g} N (SI units)\n'
              f'# grasped ({best.parts_grasped}): {", ".join(best.grasped) or "none"}\n'
              f'# finger.f10 is the study\'s holding force (the monitor\'s nominal force)\n')
    return header + yaml.safe_dump({'/**': {'ros__parameters': ros}}, sort_keys=False)


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM during a study."""


def main(argv: list[str] | None = None) -> int:
    """SIGINT and SIGTERM stop the study cleanly (the rows written stay; exit status 128 + the signal),
    also when the shell started it with SIGINT ignored (a background job)."""
    a = parse_args(argv)
    command = f'{PROG} ' + shlex.join(sys.argv[1:] if argv is None else argv)
    received: list[int] = []

    def on_signal(signum, frame) -> None:
        received.append(signum)
        raise Interrupted()

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        rc = _study(a, command)
    finally:
        for s, h in old.items():
            signal.signal(s, h)
    return 128 + received[0] if rc == INTERRUPTED and received else rc


def _study(a: argparse.Namespace, command: str) -> int:
    def fail(msg: str, code: int = 2) -> int:
        print(f'{PROG}: error: {msg}', file=sys.stderr, flush=True)
        return code

    try:
        spec = load_spec(a.spec)
        fam = load_parts(a.parts)
    except (SpecError, PartsError) as exc:
        return fail(str(exc))
    ctx = StudyContext(spec.base, fam.parts, spec.f10, spec.sim, spec.hand, spec.closing)
    names = spec.names
    base_values = {n: float(getattr(spec.base, n)) for n in names}
    if a.method == 'grid':
        designs = grid_designs(spec.bounds, a.budget)
    elif a.method == 'lhs':
        designs = lhs_designs(spec.bounds, a.budget, a.seed)
    else:
        designs = []
        pop, maxiter = de_population(len(names), a.budget)
        if a.budget < pop:
            return fail(f'--budget {a.budget}: the optimiser needs at least {pop} designs (one population)')
    try:
        results = ResultsFile(a.out, names, ctx.fingerprint(), resume=a.resume, overwrite=a.overwrite)
    except ResultsError as exc:
        return fail(str(exc))
    except OSError as exc:
        return fail(f'{a.out}: {exc.strerror}')
    if a.resume:
        print(f'resume: {results.resumed} designs of this study already in {a.out}')

    try:
        evaluator = (SerialEvaluator(ctx) if a.scheduler == 'serial' else
                     DaskEvaluator(ctx, a.scheduler, a.workers))
    except Exception as exc:  # noqa: BLE001 - any connection / cluster start-up failure: one line
        results.close()
        return fail(f'--scheduler {a.scheduler}: {type(exc).__name__}: {exc}', 1)
    n_method = len(designs) if a.method != 'optimize' else pop * (maxiter + 1)
    base_in_pop = a.method == 'optimize' and all(b.lo <= base_values[b.name] <= b.hi for b in spec.bounds)
    expected = n_method + (0 if base_in_pop else 1)     # the base design first (the optimiser's x0 when in bounds)
    print(f'{len(names)} parameters ({", ".join(names)}), {len(fam)} parts of {a.parts}, f10 = {spec.f10:g} N; '
          f'{a.method}, {n_method} designs and the base design, {evaluator.name}', flush=True)

    from tqdm import tqdm
    bar = tqdm(total=expected, file=sys.stderr, disable=a.quiet, desc=PROG, unit='design', dynamic_ncols=True)

    def progress(r: DesignResult, computed: bool) -> None:
        if a.verbose:
            how = 'computed' if computed else f'in {a.out}'
            bar.write(f'design {r.design_id}: score {r.score:.4f}, margin {r.margin:.4g} N ({how})'
                      + (f'; {r.error}' if r.error else ''), file=sys.stderr)
        if study.best is not None:
            bar.set_postfix(best=f'{study.best.score:.3f}', refresh=False)
        bar.update(1)

    study = Study(ctx, names, evaluator, results, progress)
    generations = 0
    try:
        base_r = study.evaluate([base_values])[0]
        if a.method == 'optimize':
            generations = optimize(study, spec.bounds, a.budget, a.seed, x0=base_values)
        else:
            study.evaluate(designs)
    except KeyboardInterrupt:
        bar.close()
        results.close()
        n = len(results.known)
        print(f'{PROG}: interrupted: {n} designs in {a.out} ({study.computed} computed by this run); '
              f'--resume continues the study', file=sys.stderr, flush=True)
        try:
            evaluator.close()
        except BaseException:  # noqa: BLE001 - shutting down after an interruption
            pass
        return INTERRUPTED
    finally:
        bar.close()
    try:
        evaluator.close()
    except Exception:  # noqa: BLE001 - the results are complete; a cluster's shutdown noise is not an error
        pass
    study.finalize()
    results.close()

    rows = [results.known[i] for i in study.order]
    invalid = sum(1 for r in rows if r.error)
    print(f'designs: {len(rows)} ({invalid} invalid); computed {study.computed}, {study.reused} taken from {a.out}'
          + (f'; {generations} generations' if a.method == 'optimize' else ''))
    total = len(fam)
    print(f'base design: score {base_r.score:.4f} ({base_r.parts_grasped}/{total} parts), margin {base_r.margin:.4g} N'
          + (f'; {base_r.error}' if base_r.error else ''))
    best = best_of(rows)
    if best is not None:
        vals = ', '.join(f'{k}={v:.6g}' for k, v in best.values.items())
        print(f'best design {best.design_id}: {vals}: score {best.score:.4f} ({best.parts_grasped}/{total} parts), '
              f'margin {best.margin:.4g} N')
        print(f'  grasped: {", ".join(best.grasped) or "none"}')
    print(f'wrote {a.out}')
    status = 0
    if a.png:
        shown = best or base_r
        p = design_params(shown.values, spec.base) if not shown.error else spec.base
        full = evaluate_design(shown.values if not shown.error else base_values, ctx, keep_parts=True)
        from hand_grasp.design.plot import write_png
        write_png(a.png, rows, names, best, p, full.parts, fam.parts, spec.hand,
                  title=f'{a.method}: {len(rows)} designs on {total} parts, f10 = {spec.f10:g} N')
        print(f'wrote {a.png}')
    if a.save_best:
        if best is None or best.score <= 0.0:
            print(f'{PROG}: no design grasps any part: nothing saved to {a.save_best}', file=sys.stderr)
            status = 1
        else:
            p = design_params(best.values, spec.base).with_(f10=spec.f10)
            a.save_best.write_text(param_file_text(p, spec, best, command, str(a.parts)))
            print(f'wrote {a.save_best}')
    return status


if __name__ == '__main__':
    sys.exit(main())
