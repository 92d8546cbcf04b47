"""Study specs (``config/study.yaml``): which finger parameters vary, within which bounds, and how a
design is closed on a part.

Format (SI units; only ``parameters`` is required)::

    parameters:                 # FingerParams fields (hand_grasp/model/params.py)
      delta7: {min: 0.6, max: 1.6}          # rad
      c2: {min: 0.010, max: 0.020, n: 3}    # m; n: points of this axis for --method grid
    base: hand.yaml             # finger parameter file the designs start from, relative to this file
                                # (default: the package's config/hand.yaml, the paper's Table)
    f10: 2.0                    # N, holding force of the actuators (0 < f10 <= 20, hand_sim's limit)
    closing: {dt: 0.005, ramp_time: 0.2, max_time: 4.0, rest_speed: 0.001, hold_dt_max: 0.02, step_motion: 0.005}   # the stepping path to rest
    sim: {stiffness: [...], damping: [...], rest_offset: [...], link_thickness: 0.008}  # hand_sim's sim.*
    hand: {palm_radius: 0.025, finger_spacing: 0.05}                               # hand_sim's hand.*

An error names the file and the field (``parameters.zz: unknown finger parameter``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any


from hand_grasp.yamlfile import read_yaml
from hand_grasp.hand import MAX_ACTUATOR_FORCE, HandLayout
from hand_grasp.model import FingerParams, ParameterError, default_params_path, load_params
from hand_grasp.model.params import KEYS
from hand_grasp.sim.quasistatic import SimConfig

from .grasp import Closing

SPEC_FIELDS = ('parameters', 'base', 'f10', 'closing', 'sim', 'hand')
BOUND_FIELDS = ('min', 'max', 'n')
SIM_FIELDS = ('stiffness', 'damping', 'rest_offset', 'link_thickness')
HAND_FIELDS = ('palm_radius', 'finger_spacing')
CLOSING_FIELDS = tuple(f.name for f in fields(Closing))
DEFAULT_F10 = 2.0       # N


class SpecError(ValueError):
    """An invalid study spec: the message names the file and the field."""


@dataclass(frozen=True)
class Bound:
    """A varied parameter: [lo, hi] in SI units; n points on a grid (None: from the budget)."""

    name: str
    lo: float
    hi: float
    n: int | None = None


@dataclass(frozen=True)
class StudySpec:
    bounds: tuple[Bound, ...]
    base: FingerParams = field(default_factory=FingerParams)
    f10: float = DEFAULT_F10                   # N
    closing: Closing = field(default_factory=Closing)
    sim: SimConfig = field(default_factory=SimConfig)
    hand: HandLayout = field(default_factory=HandLayout)
    sim_given: bool = False                    # the spec set sim.* (written to the saved parameter file)
    hand_given: bool = False                   # the spec set hand.*
    source: str = '<spec>'

    @property
    def names(self) -> list[str]:
        return [b.name for b in self.bounds]


def _number(v: Any, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise SpecError(f'{where}: must be a finite number (got {v!r})')
    return float(v)


def _mapping(v: Any, where: str, known: tuple[str, ...]) -> dict:
    if not isinstance(v, dict):
        raise SpecError(f'{where or "top level"}: must be a mapping of {", ".join(known)} (got {v!r})')
    unknown = sorted(set(v) - set(known), key=str)
    if unknown:
        at = f'{where}.{unknown[0]}' if where else str(unknown[0])
        raise SpecError(f'{at}: unknown field (known: {", ".join(known)})')
    return v


def _bounds(doc: Any) -> tuple[Bound, ...]:
    if not isinstance(doc, dict) or not doc:
        raise SpecError('parameters: must be a non-empty mapping NAME: {min: , max: } of finger parameters')
    out = []
    for name, b in doc.items():
        where = f'parameters.{name}'
        if name not in KEYS:
            raise SpecError(f'{where}: unknown finger parameter (known: {", ".join(KEYS)})')
        b = _mapping(b, where, BOUND_FIELDS)
        for key in ('min', 'max'):
            if key not in b:
                raise SpecError(f'{where}.{key}: missing')
        lo, hi = _number(b['min'], f'{where}.min'), _number(b['max'], f'{where}.max')
        if not lo < hi:
            raise SpecError(f'{where}: min must be less than max (got min {lo!r}, max {hi!r})')
        n = b.get('n')
        if n is not None and (isinstance(n, bool) or not isinstance(n, int) or n < 2):
            raise SpecError(f'{where}.n: grid points must be an integer >= 2 (got {n!r})')
        out.append(Bound(str(name), lo, hi, n))
    return tuple(out)


def spec_from_document(doc: Any, source: str = '<spec>', root: Path | None = None) -> StudySpec:
    """A validated spec from a parsed YAML document; ``root`` resolves a relative ``base``."""
    doc = _mapping(doc, '', SPEC_FIELDS)
    if 'parameters' not in doc:
        raise SpecError('parameters: missing (NAME: {min: , max: } of finger parameters)')
    bounds = _bounds(doc['parameters'])
    base = FingerParams()
    if doc.get('base') is not None:
        if not isinstance(doc['base'], str):
            raise SpecError(f'base: a finger parameter file name (got {doc["base"]!r})')
        path = Path(doc['base'])
        path = path if path.is_absolute() or root is None else root / path
        try:
            base = load_params(path)
        except ParameterError as exc:
            raise SpecError(f'base: {path}: {exc}') from None
    else:
        try:
            base = load_params(default_params_path())
        except ParameterError as exc:
            raise SpecError(f'base: {default_params_path()}: {exc}') from None
    f10 = _number(doc.get('f10', DEFAULT_F10), 'f10')
    if not 0 < f10 <= MAX_ACTUATOR_FORCE:
        raise SpecError(f'f10: holding force must be in (0, {MAX_ACTUATOR_FORCE:g}] N (hand_sim\'s '
                        f'max_actuator_force) (got {f10!r})')
    cl = _mapping(doc.get('closing') or {}, 'closing', CLOSING_FIELDS)
    closing = Closing(**{k: _number(v, f'closing.{k}') for k, v in cl.items()})
    if closing.problem():
        raise SpecError(f'closing.{closing.problem()}')
    sm = _mapping(doc.get('sim') or {}, 'sim', SIM_FIELDS)
    kw: dict[str, Any] = {}
    for k, v in sm.items():
        if k == 'link_thickness':
            kw[k] = _number(v, f'sim.{k}')
        else:
            if not isinstance(v, list) or len(v) != 4:
                raise SpecError(f'sim.{k}: 4 numbers (theta1, theta2, theta6, theta7) (got {v!r})')
            kw[k] = tuple(_number(x, f'sim.{k}') for x in v)
    sim = SimConfig(**kw)
    try:
        sim.validate()
    except ValueError as exc:
        raise SpecError(str(exc).replace("parameter '", '').replace("':", ':', 1)) from None
    hd = _mapping(doc.get('hand') or {}, 'hand', HAND_FIELDS)
    hand = HandLayout(**{k: _number(v, f'hand.{k}') for k, v in hd.items()})
    try:
        hand.validate()
    except ValueError as exc:
        raise SpecError(str(exc).replace("parameter '", '').replace("':", ':', 1)) from None
    return StudySpec(bounds, base, f10, closing, sim, hand, sim_given=bool(sm), hand_given=bool(hd), source=source)


def load_spec(path: str | Path) -> StudySpec:
    """Read and validate a spec file; :class:`SpecError` names the file and the field."""
    path = Path(path)
    doc = read_yaml(path, SpecError)
    try:
        return spec_from_document(doc, str(path), path.parent)
    except SpecError as exc:
        msg = str(exc)
        raise SpecError(msg if msg.startswith(str(path)) else f'{path}: {msg}') from None
