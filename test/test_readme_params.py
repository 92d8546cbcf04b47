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
