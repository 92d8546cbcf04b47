"""Dependencies point one way (docs: the layout's rules): benchmarks and tools do not lean on the tests."""
from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TEST_MODULES = {p.stem for p in (ROOT / 'test').glob('*.py')}


def imports(path: Path) -> set[str]:
    """Every module name ``path`` imports (absolute, dotted; in functions too)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            out.add(node.module)
    return out


def offenders(files, bad) -> dict[str, list[str]]:
    found = {str(f.relative_to(ROOT)): sorted(m for m in imports(f) if bad(m)) for f in files}
    return {f: m for f, m in found.items() if m}


def test_benchmarks_import_neither_the_tests_nor_the_test_helpers():
    bench = sorted((ROOT / 'bench').glob('*.py'))
    assert bench
    assert not offenders(bench, lambda m: m.split('.')[0] in TEST_MODULES or m.startswith('hand_grasp.testing'))
    for f in bench:                                   # nor put test/ on their import path
        assert not [ln for ln in f.read_text().splitlines() if 'sys.path' in ln and 'test' in ln], f


def test_the_package_outside_testing_does_not_import_testing():
    files = [f for f in (ROOT / 'hand_grasp').rglob('*.py') if 'testing' not in f.relative_to(ROOT).parts]
    assert not offenders(files, lambda m: m.startswith('hand_grasp.testing'))


def test_the_bag_format_code_has_no_rclpy():
    assert not offenders(sorted((ROOT / 'hand_grasp' / 'bag').glob('*.py')), lambda m: m.split('.')[0] == 'rclpy')
