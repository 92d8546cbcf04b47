"""Reading a YAML input file (scenario, study spec, parts family) with one-line errors. No ROS."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml


def read_yaml(path: Path, error: type[Exception], label: str = '') -> Any:
    """The document of ``path``; an unreadable file or invalid YAML raises ``error`` with one line,
    '<label><path>: cannot read it (...)' or '<label><path>: not valid YAML (line N)'."""
    try:
        return yaml.safe_load(path.read_text())
    except OSError as exc:
        raise error(f'{label}{path}: cannot read it ({exc.strerror})') from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, 'problem_mark', None)
        raise error(f'{label}{path}: not valid YAML' + (f' (line {mark.line + 1})' if mark else '')) from None
