"""The README's parameter tables name every parameter each node declares (the docs cannot drift)."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

README = (Path(__file__).resolve().parents[1] / 'README.md').read_text()


def documented() -> set[str]:
    """Every backticked name in the first cell of a README table row; in a row such as
    `finger.l1`, `l2`, `l3` the short names take the prefix of the first."""
    names: set[str] = set()
    for row in re.findall(r'^\| ([^|]+) \|', README, re.M):
        prefix = ''
        for name in re.findall(r'`([^`]+)`', row):
            if '.' in name:
                prefix = name.rsplit('.', 1)[0] + '.'
            elif prefix:
                name = prefix + name
            names.add(name)
    return names


@pytest.mark.parametrize('node', ['hand_sim', 'stability_monitor'])
def test_every_declared_parameter_is_in_a_readme_table(node):
    import importlib
    specs = importlib.import_module(f'hand_grasp.nodes.{node}').SPECS
    missing = [s.name for s in specs if s.name not in documented()]
    assert not missing, f'{node} declares parameters the README does not document: {missing}'


def test_every_finger_parameter_in_the_readme_exists():
    """The other way round for the design parameters: no README row of a finger.* that is gone."""
    from hand_grasp.nodes.hand_sim import SPECS
    declared = {s.name for s in SPECS}
    stale = sorted(n for n in documented() if n.startswith('finger.') and n not in declared)
    assert not stale, f'the README documents finger parameters no node declares: {stale}'


def default_tables() -> list[list[tuple[list[str], str]]]:
    """The README's '| parameter | default | meaning |' tables in order: per row (names, default cell)."""
    tables, rows = [], None
    for line in README.splitlines():
        if line.startswith('| parameter | default |'):
            rows = []
            tables.append(rows)
        elif rows is not None and line.startswith('|') and not line.startswith('|---'):
            cells = [c.strip() for c in re.split(r'(?<!\\)\|', line)[1:-1]]
            names, prefix = [], ''
            for name in re.findall(r'`([^`]+)`', cells[0]):
                prefix = name.rsplit('.', 1)[0] + '.' if '.' in name else prefix
                names.append(name if '.' in name or not prefix else prefix + name)
            rows.append((names, cells[1]))
        elif rows is not None and not line.startswith('|'):
            rows = None
    return tables


def parsed_defaults(cell: str, n: int) -> list:
    """A default cell as values: '`[0.01, 0.01]`', '0.035, 0.05' (two names), '`hand_sim` (in a namespace
    ...)' (the remark dropped), '`<joint_prefix>hand`' (the default without a prefix), "`''`"."""
    import yaml
    cell = re.sub(r'\s*\(.*\)\s*$', '', cell).replace('<joint_prefix>', '')
    parts = re.split(r',\s*(?![^\[]*\])', cell) if n > 1 else [cell]
    assert len(parts) == n, (cell, n)
    out = []
    for p in parts:
        p = p.strip().strip('`')
        out.append('' if p == "''" else yaml.safe_load(p))
    return out


def same(a, b) -> bool:
    if isinstance(b, list):
        return isinstance(a, list) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(b, (int, float)) and not isinstance(b, bool):
        return isinstance(a, (int, float)) and not isinstance(a, bool) and abs(a - b) <= 1e-12 * max(1, abs(b))
    return a == b


def test_readme_defaults_equal_the_specs():
    """Issue 23: the hand's spring defaults in the README had drifted from the specs (--help, docs/sim.md).
    Every default in the three parameter tables (the hand's, hand_sim's, stability_monitor's) is its
    Param's (a derived one, hardware_id and frame_id, as without a namespace and prefix)."""
    from hand_grasp.nodes import hand_sim, stability_monitor
    tables = default_tables()
    assert len(tables) == 3, [len(t) for t in tables]
    checked = 0
    for rows, specs in zip(tables, (hand_sim.SPECS, hand_sim.SPECS, stability_monitor.SPECS)):
        by_name = {s.name: s for s in specs}
        for names, cell in rows:
            values = parsed_defaults(cell, len(names))
            for name, value in zip(names, values):
                assert name in by_name, name
                assert same(value, by_name[name].default), (name, value, by_name[name].default)
                checked += 1
    assert checked >= 40 and {'hand.stiffness', 'hand.damping', 'hand.rest_offset'} <= {
        n for t in tables for names, _ in t for n in names}
