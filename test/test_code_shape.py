"""The core stays readable: no function of the core packages over MAX_LINES lines (issue 23, item 8).

Counted by ast from ``def`` to the function's last line (docstring and comments included), nested
functions on their own. The core: the packages without ROS (layout.md).
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / 'hand_grasp'
CORE = ('model', 'sim', 'monitor', 'physics', 'description', 'design', 'bag')
MAX_LINES = 60


def long_functions(source: str, limit: int = MAX_LINES) -> list[tuple[str, int, int]]:
    """(name, first line, lines) of each function or method of ``source`` longer than ``limit`` lines."""
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            n = node.end_lineno - node.lineno + 1
            if n > limit:
                out.append((node.name, node.lineno, n))
    return out


def test_the_count_sees_a_long_method_and_not_a_short_one():
    body = '\n'.join(f'        x{i} = {i}' for i in range(MAX_LINES - 1))
    assert long_functions(f'class A:\n    def f(self):\n{body}\n') == []
    assert long_functions(f'class A:\n    def f(self):\n{body}\n        x = 0\n') == [('f', 2, MAX_LINES + 1)]


@pytest.mark.parametrize('package', CORE)
def test_no_core_function_is_over_60_lines(package):
    files = sorted((ROOT / package).glob('**/*.py'))
    if not files:
        pytest.skip(f'hand_grasp/{package} does not exist in this tree')
    long = [f'{f.relative_to(ROOT.parent)}:{line} {name} ({n} lines)' for f in files
            for name, line, n in long_functions(f.read_text())]
    assert not long, f'functions over {MAX_LINES} lines (split them): ' + '; '.join(long)
