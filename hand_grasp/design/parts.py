"""Parts families: the workpieces a design is scored on (``config/parts/*.yaml``).

Format (SI units; every field but ``type`` and ``size`` optional)::

    parts:
      - name: shaft_r25          # unique; default <type>_<index>
        type: cylinder           # sphere | cylinder | box
        size: [0.025, 0.12]      # m: sphere [radius], cylinder [radius, length], box [x, y, z]
        pose: [0.0, 0.0, 0.03, 1.5708, 0.0, 0.0]   # x, y, z (m), roll, pitch, yaw (rad), hand frame;
                                                  # default: centred, 5 mm above the palm
        weight: 1.0              # > 0, default 1: the part's share of the design's score

An error names the file and the field (``parts[2].size: ...``); nothing is computed before the whole
family is valid.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from hand_grasp.yamlfile import read_yaml
from hand_grasp.sim.workpiece import SIZE_DOC, SIZE_LEN, Workpiece, WorkpieceError

PART_TYPES = ('sphere', 'cylinder', 'box')
PART_FIELDS = ('name', 'type', 'size', 'pose', 'weight')


class PartsError(ValueError):
    """An invalid parts file: the message names the file and the field."""


@dataclass(frozen=True)
class Part:
    """One workpiece of a family, fixed in the hand frame, and its weight in the score."""

    name: str
    workpiece: Workpiece
    weight: float = 1.0


@dataclass(frozen=True)
class PartsFamily:
    """The parts a design is scored on, in file order."""

    parts: tuple[Part, ...]
    source: str = '<parts>'

    @property
    def weights(self) -> np.ndarray:
        """(P,) the parts' weights (> 0)."""
        return np.array([p.weight for p in self.parts], float)

    @property
    def names(self) -> list[str]:
        return [p.name for p in self.parts]

    def __len__(self) -> int:
        return len(self.parts)


def _numbers(value: Any, where: str) -> list[float]:
    if not isinstance(value, (list, tuple)):
        raise PartsError(f'{where}: must be a list of numbers (got {value!r})')
    out = []
    for x in value:
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            raise PartsError(f'{where}: must be finite numbers (got {list(value)!r})')
        out.append(float(x))
    return out


def part_from_mapping(entry: Any, index: int, where: str = 'parts') -> Part:
    """One validated part from its YAML mapping (``index`` for the default name and the messages)."""
    at = f'{where}[{index}]'
    if not isinstance(entry, dict):
        raise PartsError(f'{at}: must be a mapping with {", ".join(PART_FIELDS)} (got {entry!r})')
    unknown = sorted(set(entry) - set(PART_FIELDS), key=str)
    if unknown:
        raise PartsError(f'{at}.{unknown[0]}: unknown field (known: {", ".join(PART_FIELDS)})')
    for key in ('type', 'size'):
        if key not in entry:
            raise PartsError(f'{at}.{key}: missing')
    type_ = entry['type']
    if type_ not in PART_TYPES:
        raise PartsError(f'{at}.type: unknown workpiece type {type_!r} (known: {", ".join(PART_TYPES)})')
    name = entry.get('name', f'{type_}_{index}')
    if not isinstance(name, str) or not name or any(c in name for c in ',;\n'):
        raise PartsError(f'{at}.name: must be a non-empty string without , ; or newline (got {name!r})')
    size = _numbers(entry['size'], f'{at}.size')
    if len(size) not in SIZE_LEN[type_]:
        raise PartsError(f'{at}.size: a {type_} takes {SIZE_DOC[type_]} in m, {SIZE_LEN[type_][0]} values '
                         f'(got {len(size)}: {size})')
    if not all(x > 0 for x in size):
        raise PartsError(f'{at}.size: sizes must be > 0 m (got {size})')
    pose = None
    if entry.get('pose') is not None:
        pose = _numbers(entry['pose'], f'{at}.pose')
        if len(pose) != 6:
            raise PartsError(f'{at}.pose: [x, y, z, roll, pitch, yaw] (m, rad), 6 values (got {len(pose)}: {pose})')
    weight = entry.get('weight', 1.0)
    if isinstance(weight, bool) or not isinstance(weight, (int, float)) or not (math.isfinite(weight) and weight > 0):
        raise PartsError(f'{at}.weight: must be a finite number > 0 (got {weight!r})')
    try:
        wp = Workpiece.make(type_, size, pose)
    except WorkpieceError as exc:         # not reached with the checks above; kept so that nothing passes
        raise PartsError(f'{at}: {exc}') from None
    return Part(name, wp, float(weight))


def family_from_document(doc: Any, source: str = '<parts>') -> PartsFamily:
    """A validated family from a parsed YAML document ``{parts: [...]}``."""
    if not isinstance(doc, dict):
        raise PartsError(f'{source}: top level must be a mapping with a parts list')
    unknown = sorted(set(doc) - {'parts'}, key=str)
    if unknown:
        raise PartsError(f'{source}: {unknown[0]}: unknown field (known: parts)')
    entries = doc.get('parts')
    if not isinstance(entries, list) or not entries:
        raise PartsError(f'{source}: parts: must be a non-empty list of workpieces')
    parts = [part_from_mapping(e, i) for i, e in enumerate(entries)]
    seen: set[str] = set()
    for i, p in enumerate(parts):
        if p.name in seen:
            raise PartsError(f'parts[{i}].name: {p.name!r} is used twice')
        seen.add(p.name)
    return PartsFamily(tuple(parts), source)


def load_parts(path: str | Path) -> PartsFamily:
    """Read and validate a parts file; :class:`PartsError` names the file and the field."""
    path = Path(path)
    doc = read_yaml(path, PartsError)
    try:
        return family_from_document(doc, str(path))
    except PartsError as exc:
        msg = str(exc)
        raise PartsError(msg if msg.startswith(str(path)) else f'{path}: {msg}') from None


def family(parts: Sequence[Part], source: str = '<parts>') -> PartsFamily:
    """A family from Part objects (tests, scripts)."""
    return PartsFamily(tuple(parts), source)
