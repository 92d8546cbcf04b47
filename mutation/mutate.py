"""Mutation testing of hand_grasp's core packages with cosmic-ray (`./run.sh mutate`).

    ./run.sh mutate [PKG|PATH ...] [--sample N] [--seed S] [--timeout T] [--also TEST ...] [--fresh] [-v]

PKG is one of model, monitor, sim, bag (all four when none is given); a PATH (a file or folder of a
package, e.g. hand_grasp/model/criterion.py) mutates only that part, with its package's tests.

cosmic-ray mutates a file in place, one mutant at a time, and runs a test command. So that a cut-off
run never leaves a mutant in the work tree, everything runs in a copy of the repository's files
(.mutation/work-<packages>, refreshed each run); the tests import hand_grasp from that copy (`python -m pytest`
puts the working directory first on sys.path). Per package the test command is the package's fast,
ROS-free unit tests (PACKAGES below), run with --noconftest (no ROS domains, no kernel warm-up) and
-x. The numba kernels (model/kernel.py, model/dualmath.py, sim/engine.py, sim/workpiece.py) are
mutated like any code: a mutant there is compiled by numba for its run (every kernel the tests call:
the cache is keyed by the digest of all compiled modules, dualmath.COMPILED_SOURCES), which costs
tens of seconds. So the tests' time is measured twice before the mutants: with the numba cache warm
(the timeout of a mutant elsewhere) and with an empty cache (the timeout of a mutant of a compiled
module); a mutant is "killed by timeout" only past 3 x its baseline + 30 s (at least 60 s), or --timeout.

--also TEST (repeatable) adds chosen tests to every package's command, e.g. integration tests that
start the nodes (test/test_sim_monitor_integration.py): the command then runs with the suite's
conftest (ROS domains, the kernel warm-up) and PYTHONPATH naming the work copy first, so that the
node processes import the mutant too.

Not counted: removing a numba decorator (@njit...) - it changes compilation, not behaviour; and any
mutant inside an annotation of a module with `from __future__ import annotations` - never evaluated.

Each mutant ends as killed (a test failed), timeout (the tests ran past --timeout: counted as
detected), survived, or equivalent (a survivor listed in mutation/equivalent.yaml with a reason).
score = (killed + timeout) / (total - equivalent). Sessions (.mutation/<pkg>.sqlite) are resumed when
the mutated sources, sample and seed are unchanged; if only the tests changed since, the survivors run
again and the other results are kept (tests added cannot let a killed mutant live; a changed test
could: --fresh begins anew).
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import random
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
STATE = ROOT / '.mutation'
WORK = STATE / 'work'          # one per set of packages run (see main): runs of other packages may overlap
EQUIVALENT = ROOT / 'mutation' / 'equivalent.yaml'


@dataclass(frozen=True)
class Package:
    name: str
    paths: tuple[str, ...]        # files mutated (relative to the repository)
    tests: tuple[str, ...]        # pytest arguments: the package's fast unit tests


PACKAGES = {
    'model': Package('model', tuple(f'hand_grasp/model/{m}.py' for m in (
        'criterion', 'dual', 'dualmath', 'geometry', 'kernel', 'limits', 'links', 'maps', 'paper', 'params',
        'reasons')),
        ('test/test_model_invariants.py', 'test/test_paper_forms.py', 'test/test_model_properties.py',
         'test/test_model_mutants.py')),
    'monitor': Package('monitor', tuple(f'hand_grasp/monitor/{m}.py' for m in ('core', 'step', 'cdr')),
                       ('test/test_monitor_core.py', 'test/test_monitor_mutants.py', 'test/test_monitor_fast.py',
                        'test/test_contacts_cdr.py', 'test/test_monitor_cdr.py')),
    'sim': Package('sim', tuple(f'hand_grasp/sim/{m}.py' for m in (
        'engine', 'grasp', 'pacing', 'quasistatic', 'workpiece')),
        ('test/test_sim.py', 'test/test_pacing.py', 'test/test_sim_mutants.py')),
    'bag': Package('bag', tuple(f'hand_grasp/bag/{m}.py' for m in (
        'registry', 'qos', 'metadata', 'writer', 'reader', 'repair')),
        ('test/test_bag_format.py', 'test/test_bag_mutants.py')),
}

NUMBA_DECORATORS = ('@njit', '@numba.', '@jit', '@nb.')


def log(msg: str) -> None:
    print(f'[mutate] {msg}', flush=True)


def copy_sources() -> None:
    """The repository's tracked and untracked-not-ignored files, copied into WORK (times kept)."""
    files = subprocess.run(['git', 'ls-files', '-co', '--exclude-standard', '-z'], cwd=ROOT, check=True,
                           capture_output=True).stdout.decode().split('\0')
    if WORK.exists():
        shutil.rmtree(WORK)
    for f in filter(None, files):
        src = ROOT / f
        if not src.is_file() or f.startswith('.mutation/'):
            continue
        dst = WORK / f
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dst)


def test_command(pkg: Package, also: list[str] = ()) -> str:
    """The package's test command; with ``also`` (more test files) the suite's conftest is used."""
    tests = [t for t in (*pkg.tests, *also) if (WORK / t).exists()]
    conftest = [] if also else ['--noconftest']
    return ' '.join([sys.executable, '-m', 'pytest', *conftest, '-p', 'no:cacheprovider', '-x', '-q',
                     '--no-header', '-o', 'addopts=', *tests])


def compiled_sources() -> set[str]:
    """The modules numba compiles (hand_grasp/model/dualmath.py's COMPILED_SOURCES), repository paths."""
    import ast
    tree = ast.parse((ROOT / 'hand_grasp' / 'model' / 'dualmath.py').read_text())
    for n in tree.body:
        if isinstance(n, ast.Assign) and any(getattr(t, 'id', '') == 'COMPILED_SOURCES' for t in n.targets):
            return {f'hand_grasp/{m}' for m in ast.literal_eval(n.value)}
    raise SystemExit('hand_grasp/model/dualmath.py: no COMPILED_SOURCES')


def baselines(pkg: Package, cmd: str, compiled: bool) -> tuple[float, float]:
    """(warm, cold) s of the unmutated tests: with the session's numba cache, and (when the package
    has compiled modules) with an empty one, as a mutant of a compiled module runs; cold = warm else."""
    def timed(env: dict) -> float:
        t0 = time.monotonic()
        r = subprocess.run(cmd.split(), cwd=WORK, capture_output=True, text=True, env=env)
        if r.returncode != 0:
            raise SystemExit(f'{pkg.name}: the tests fail without a mutant:\n{r.stdout[-3000:]}{r.stderr[-2000:]}')
        return time.monotonic() - t0
    warm = timed(test_env())
    if not compiled:
        return warm, warm
    cold_dir = STATE / f'numba-cold-{os.getpid()}'
    shutil.rmtree(cold_dir, ignore_errors=True)
    try:
        cold = timed({**test_env(), 'NUMBA_CACHE_DIR': str(cold_dir)})
    finally:
        shutil.rmtree(cold_dir, ignore_errors=True)
    return warm, max(warm, cold)


def mutant_timeout(path: str, warm: float, cold: float, compiled: set[str], fixed: float = 0.0) -> float:
    """s a mutant of ``path`` may run: ``fixed`` when given, else 3 x the baseline of its kind (cold for
    a compiled module: its mutant recompiles the kernels) + 30, at least 60."""
    if fixed:
        return fixed
    return max(60.0, 3 * (cold if path in compiled else warm) + 30)


def digest(files, extra: str = '') -> str:
    h = hashlib.sha256(extra.encode())
    for f in sorted(set(files)):
        p = ROOT / f
        h.update(f.encode() + (p.read_bytes() if p.exists() else b'absent'))
    return h.hexdigest()


def load_equivalents() -> list[dict]:
    if not EQUIVALENT.exists():
        return []
    data = yaml.safe_load(EQUIVALENT.read_text()) or []
    for e in data:
        missing = {'file', 'line', 'operator', 'code', 'reason'} - set(e)
        if missing:
            raise SystemExit(f'{EQUIVALENT}: entry {e} lacks {sorted(missing)}')
    return data


def annotation_spans(path: Path) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """(start, end) (line, col) of every annotation in a module that never evaluates them
    (`from __future__ import annotations`); [] for other modules."""
    import ast
    tree = ast.parse(path.read_text())
    if not any(isinstance(n, ast.ImportFrom) and n.module == '__future__' and any(a.name == 'annotations' for a in n.names)
               for n in tree.body):
        return []
    out = []
    for n in ast.walk(tree):
        anns = []
        if isinstance(n, ast.arg) and n.annotation is not None:
            anns.append(n.annotation)
        elif isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.returns is not None:
            anns.append(n.returns)
        elif isinstance(n, ast.AnnAssign):
            anns.append(n.annotation)
        out += [((a.lineno, a.col_offset), (a.end_lineno, a.end_col_offset)) for a in anns]
    return out


def excluded(spec, lines: dict[str, list[str]], spans: dict[str, list]) -> str:
    """Why a mutant is not counted ('' when it is)."""
    f, pos = str(spec.module_path), tuple(spec.start_pos)
    text = lines[f][pos[0] - 1].strip()
    if spec.operator_name == 'core/RemoveDecorator' and text.startswith(NUMBA_DECORATORS):
        return 'numba decorator'
    if any(a <= pos < b for a, b in spans[f]):
        return 'annotation'
    return ''


def is_equivalent(spec, equivalents: list[dict], lines: dict[str, list[str]]) -> dict | None:
    f, (line, col) = str(spec.module_path), spec.start_pos
    for e in equivalents:
        ops = e['operator'] if isinstance(e['operator'], list) else [e['operator']]
        if e['file'] == f and e['line'] == line and spec.operator_name in ops \
                and e.get('col', col) == col and e.get('occurrence', spec.occurrence) == spec.occurrence:
            src = lines[f][line - 1].strip() if line <= len(lines[f]) else ''
            if src != e['code'].strip():
                log(f'stale entry in equivalent.yaml ({f}:{line} reads {src!r}, entry says {e["code"]!r})')
                return None
            return e
    return None


def run_package(pkg: Package, paths: list[str], args) -> dict:
    from cosmic_ray.commands.init import init as cr_init
    from cosmic_ray.mutating import mutate_and_test
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import TestOutcome, WorkerOutcome, WorkResult

    cmd = test_command(pkg, args.also)
    session = STATE / f'{pkg.name}.sqlite'
    sidecar = STATE / f'{pkg.name}.json'
    src_key = digest(paths, json.dumps([paths, args.sample, args.seed]))
    test_key = digest(list(pkg.tests) + list(args.also) + ['test/monitor_cases.py', 'test/data/hand_monitor_cases.yaml'])
    old = json.loads(sidecar.read_text()) if sidecar.exists() else {}
    resume = not args.fresh and session.exists() and old.get('src') == src_key
    rerun_survivors = resume and old.get('tests') != test_key

    t0 = time.monotonic()
    compiled = compiled_sources()
    warm, cold = baselines(pkg, cmd, any(p in compiled for p in paths))
    base = warm
    log(f'{pkg.name}: baseline {warm:.1f} s (numba cache warm), {cold:.1f} s (cold); timeout '
        f'{mutant_timeout("", warm, cold, compiled, args.timeout):.0f} s, a compiled module\'s mutant '
        f'{mutant_timeout(next(iter(compiled)), warm, cold, compiled, args.timeout):.0f} s: {cmd}')

    if not resume:
        session.unlink(missing_ok=True)
        with use_db(str(session), WorkDB.Mode.create) as db:
            cr_init([Path(p) for p in paths], db, {})
            items = sorted(db.work_items, key=lambda w: (str(w.mutations[0].module_path), w.mutations[0].start_pos,
                                                        w.mutations[0].operator_name, w.mutations[0].occurrence))
            lines = {p: (WORK / p).read_text().splitlines() for p in paths}
            spans = {p: annotation_spans(WORK / p) for p in paths}
            skip = []
            runnable = []
            for w in items:
                if excluded(w.mutations[0], lines, spans):
                    skip.append(w.job_id)
                else:
                    runnable.append(w)
            if args.sample and args.sample < len(runnable):
                chosen = {w.job_id for w in random.Random(args.seed).sample(runnable, args.sample)}
                skip += [w.job_id for w in runnable if w.job_id not in chosen]
            if skip:
                db.set_multiple_results(skip, WorkResult(worker_outcome=WorkerOutcome.SKIPPED))
    elif rerun_survivors:
        # only tests were added or changed since: mutants killed stay killed; survivors run again
        from cosmic_ray.work_db import WorkResultStorage
        with use_db(str(session), WorkDB.Mode.open) as db:
            again = [w.job_id for w, res in db.completed_work_items if res.test_outcome == TestOutcome.SURVIVED]
            with db._session_maker.begin() as s:
                s.query(WorkResultStorage).filter(WorkResultStorage.job_id.in_(again)).delete()
        log(f'{pkg.name}: tests changed: {len(again)} survivors run again, the other results kept')
    sidecar.write_text(json.dumps({'src': src_key, 'tests': test_key}))

    os.chdir(WORK)
    env_backup = dict(os.environ)
    os.environ.update(test_env())
    try:
        with use_db(str(session), WorkDB.Mode.open) as db:
            pending = sorted(db.pending_work_items, key=lambda w: (str(w.mutations[0].module_path),
                                                                    w.mutations[0].start_pos))
            total_pending = len(pending)
            for i, w in enumerate(pending, 1):
                t1 = time.monotonic()
                timeout = mutant_timeout(str(w.mutations[0].module_path), warm, cold, compiled, args.timeout)
                res = mutate_and_test(w.mutations, cmd, timeout)
                db.set_result(w.job_id, res)
                m = w.mutations[0]
                outcome = 'timeout' if res.output == 'timeout' else (res.test_outcome or res.worker_outcome)
                outcome = getattr(outcome, 'value', outcome)
                if args.verbose or outcome == 'survived':
                    log(f'{pkg.name} {i}/{total_pending} {m.module_path}:{m.start_pos[0]} {m.operator_name} '
                        f'-> {outcome} ({time.monotonic() - t1:.1f} s)')
            results = list(db.completed_work_items)
    finally:
        os.chdir(ROOT)
        os.environ.clear()
        os.environ.update(env_backup)

    equivalents = load_equivalents()
    lines = {p: (WORK / p).read_text().splitlines() for p in paths}
    spans = {p: annotation_spans(WORK / p) for p in paths}
    counts = {'killed': 0, 'timeout': 0, 'survived': 0, 'equivalent': 0, 'error': 0}
    survivors, errors = [], []
    for w, res in results:
        if res.worker_outcome == WorkerOutcome.SKIPPED:
            continue
        m = w.mutations[0]
        if excluded(m, lines, spans):          # sampled by a session begun before the rule
            continue
        if res.worker_outcome != WorkerOutcome.NORMAL or res.test_outcome == TestOutcome.INCOMPETENT:
            counts['error'] += 1
            errors.append((m, res))
        elif res.test_outcome == TestOutcome.SURVIVED:
            if is_equivalent(m, equivalents, lines):
                counts['equivalent'] += 1
            else:
                counts['survived'] += 1
                survivors.append((m, res))
        elif res.output == 'timeout':
            counts['timeout'] += 1
        else:
            counts['killed'] += 1
    total = sum(counts.values()) - counts['error']
    denom = total - counts['equivalent']
    score = (counts['killed'] + counts['timeout']) / denom if denom else 1.0
    report = STATE / f'{pkg.name}-survivors.txt'
    with report.open('w') as fh:
        for m, res in survivors:
            fh.write(f'=== {m.module_path}:{m.start_pos[0]}:{m.start_pos[1]} {m.operator_name} '
                     f'occurrence {m.occurrence}\n{res.diff}\n')
        for m, res in errors:
            fh.write(f'=== ERROR {m.module_path}:{m.start_pos[0]} {m.operator_name}\n{res.output}\n')
    return {'package': pkg.name, **counts, 'total': total, 'score': score, 'baseline_s': base, 'cold_s': cold,
            'run_s': time.monotonic() - t0, 'report': str(report.relative_to(ROOT)), 'resumed': resume}


def test_env() -> dict[str, str]:
    """The tests' environment: the mutation session's numba cache; the work copy first on PYTHONPATH
    (the node processes that tests added by --also start import the mutant, not the repository)."""
    env = dict(os.environ)
    env['NUMBA_CACHE_DIR'] = str(STATE / 'numba')
    env['HYPOTHESIS_STORAGE_DIRECTORY'] = str(STATE / 'hypothesis')
    env['PYTHONPATH'] = os.pathsep.join(filter(None, (str(WORK), env.get('PYTHONPATH'))))
    return env


def select(targets: list[str]) -> list[tuple[Package, list[str]]]:
    if not targets:
        return [(p, list(p.paths)) for p in PACKAGES.values()]
    chosen: dict[str, list[str]] = {}
    for t in targets:
        if t in PACKAGES:
            chosen.setdefault(t, []).extend(PACKAGES[t].paths)
            continue
        rel = os.path.relpath(Path(t).resolve(), ROOT)
        hits = [(p, f) for p in PACKAGES.values() for f in p.paths if f == rel or f.startswith(rel.rstrip('/') + '/')]
        if not hits:
            raise SystemExit(f'{t}: not a package ({", ".join(PACKAGES)}) nor a file of one')
        for p, f in hits:
            chosen.setdefault(p.name, []).append(f)
    return [(PACKAGES[n], sorted(set(fs))) for n, fs in chosen.items()]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('targets', nargs='*', help='packages (model, monitor, sim, bag) or paths of their files')
    ap.add_argument('--sample', type=int, default=0, help='test a random subset of N mutants per package')
    ap.add_argument('--seed', type=int, default=14, help='seed of --sample (default 14)')
    ap.add_argument('--timeout', type=float, default=0.0,
                    help='seconds per mutant (default: 3 x the baseline + 30, at least 60; the baseline with an '
                         'empty numba cache for a mutant of a compiled module)')
    ap.add_argument('--also', action='append', default=[], metavar='TEST',
                    help='a test file run besides the package\'s unit tests (repeatable), e.g. an integration test')
    ap.add_argument('--fresh', action='store_true', help='begin the sessions anew')
    ap.add_argument('-v', '--verbose', action='store_true', help='print every mutant\'s outcome')
    args = ap.parse_args(argv)
    plan = select(args.targets)
    global WORK
    WORK = STATE / ('work-' + '-'.join(p.name for p, _ in plan))
    STATE.mkdir(exist_ok=True)
    copy_sources()
    rows = []
    for pkg, paths in plan:
        rows.append(run_package(pkg, paths, args))
    print()
    print(f'{"package":8} {"killed":>6} {"timeout":>7} {"survived":>8} {"equiv":>5} {"error":>5} {"total":>5} '
          f'{"score":>6} {"time":>7}')
    for r in rows:
        print(f'{r["package"]:8} {r["killed"]:6d} {r["timeout"]:7d} {r["survived"]:8d} {r["equivalent"]:5d} '
              f'{r["error"]:5d} {r["total"]:5d} {100 * r["score"]:5.1f}% {r["run_s"]:6.0f}s')
    sample = f'a sample of {args.sample} per package (seed {args.seed})' if args.sample else 'every mutant'
    print(f'\n{sample}; score = (killed + timeout) / (total - equivalent); survivors\' diffs: '
          + ', '.join(r['report'] for r in rows))
    return 0


if __name__ == '__main__':
    sys.exit(main())
