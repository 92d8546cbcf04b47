"""Demo scenarios as data (config/scenarios/*.yaml): a workpiece, a force profile, a design.

A scenario file (SI units)::

    description: the hand closes on a lying cylinder      # optional text
    params: ../hand_stable.yaml     # optional: ROS 2 parameter file of both nodes (finger.*, and
                                    # hand.* if present), relative to the scenario file;
                                    # default config/hand.yaml
    workpiece:
      type: cylinder                # none, sphere, cylinder, box
      size: [0.03, 0.12]            # optional, m (the type's default)
      pose: [0, 0, 0.035, 1.5708, 0, 0]   # optional, x y z (m) roll pitch yaw (rad), hand frame
    force:
      f10: 2.0                      # N, one value for every finger or three; > 0 closes
      ramp: 0.3                     # s, f10 rises linearly from 0
      hold: 2.0                     # s, f10 held: the grasp ends at the end of the hold
      lift: 1.0                     # optional, s, f10 held, gravity on (the MuJoCo engine's lift, below)
      release: 0.5                  # s, f10 falls linearly to 0
    lift:                           # optional: how the hand lifts the part (hand_grasp.physics.lift)
      gravity: [0, -9.81, 0]        # m/s^2 in the hand frame during force.lift (default [0, 0, 9.81]:
                                    # palm down); before it the part rests, gravity off
    workpiece:
      mass: 0.1                     # optional, kg, and friction (Coulomb): the free part of the lift
      friction: 0.8

Everything is checked by :func:`load_scenario` before anything runs: an unknown field, a wrong
type, a negative duration, a force out of [0, MAX_ACTUATOR_FORCE] or an invalid workpiece raises a
:class:`ScenarioError` that names the file and the field. No ROS here; the demo and grasp_figure
share it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import yaml

from hand_grasp.yamlfile import read_yaml
from hand_grasp.hand import MAX_ACTUATOR_FORCE, N_FINGERS, HandLayout
from hand_grasp.model import FingerParams, ParameterError, default_params_path, load_params
from hand_grasp.sim.workpiece import TYPES, Workpiece, WorkpieceError

#: the phases of a force profile, in order
PHASES = ('ramp', 'hold', 'lift', 'release')
_TOP = {'description', 'params', 'workpiece', 'force', 'lift'}
_WORKPIECE = {'type', 'size', 'pose', 'mass', 'friction'}
_LIFT = {'gravity'}
#: m/s^2, gravity in the hand frame during a lift: the palm down, the part hangs from the fingers
LIFT_GRAVITY = (0.0, 0.0, 9.81)
_FORCE = {'f10', *PHASES}
#: the hand_sim parameters of a params file that the simulation core takes too (name -> SimConfig field)
SIM_KEYS = ('stiffness', 'damping', 'rest_offset', 'link_thickness')


class ScenarioError(ValueError):
    """An invalid scenario file: the message names the file and the field."""


@dataclass(frozen=True)
class Scenario:
    """A validated scenario: what to grasp, with which force profile (N, s), with which design."""

    name: str                                   # the file's stem
    path: Path
    description: str
    params_file: Path                           # ROS 2 parameter file of both nodes
    params: FingerParams
    hand: HandLayout                            # hand.* of the params file, else the default layout
    sim: dict[str, Any]                         # hand.* springs etc. of the params file (SimConfig fields), may be empty
    workpiece: Workpiece
    f10: tuple[float, float, float]             # N, per finger, during the hold
    durations: dict[str, float] = field(default_factory=dict)   # s, phase -> duration
    lift_gravity: tuple[float, float, float] = LIFT_GRAVITY     # m/s^2, hand frame, during the lift
    mass: float = 0.1                           # kg, the workpiece free in the lift
    friction: float = 0.8                       # Coulomb coefficient workpiece - links

    @property
    def duration(self) -> float:
        """s, the whole profile."""
        return sum(self.durations[p] for p in PHASES)

    @property
    def hold_end(self) -> float:
        """s, the end of the hold phase: where the grasp ends (before the lift and the release)."""
        return self.durations['ramp'] + self.durations['hold']

    def phase_at(self, t: float) -> str:
        """The phase at time t (s from the start): 'ramp', 'hold', 'release', or 'done' after them."""
        end = 0.0
        for p in PHASES:
            end += self.durations[p]
            if t < end:
                return p
        return 'done'

    def f10_at(self, t: float) -> tuple[float, float, float]:
        """N per finger at time t (s): linear ramp from 0, hold (and lift), linear release to 0, then 0."""
        ramp, hold, lift, release = (self.durations[p] for p in PHASES)
        hold += lift
        if t < 0:
            s = 0.0
        elif t < ramp:
            s = t / ramp
        elif t < ramp + hold:
            s = 1.0
        elif t < ramp + hold + release:
            s = 1.0 - (t - ramp - hold) / release
        else:
            s = 0.0
        return tuple(s * f for f in self.f10)    # type: ignore[return-value]

    def hand_sim_parameters(self) -> dict[str, Any]:
        """The workpiece as hand_sim parameters (with the scenario's params file as --params-file)."""
        return {'workpiece.type': self.workpiece.type,
                'workpiece.size': list(self.workpiece.size) or [0.0],
                'workpiece.pose': list(self.workpiece.pose)}


def _fail(path: Path, name: str, problem: str) -> ScenarioError:
    return ScenarioError(f"scenario {path}: field '{name}': {problem}")


def _mapping(path: Path, name: str, value: Any, known: set[str]) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise _fail(path, name, f'expected a mapping, got {value!r}')
    for k in value:
        if k not in known:
            full = f'{name}.{k}' if name else str(k)
            raise _fail(path, full, f'unknown field (known: {", ".join(sorted(known))})')
    return value


def _number(path: Path, name: str, value: Any, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise _fail(path, name, f'expected a finite number ({unit}), got {value!r}')
    return float(value)


def _numbers(path: Path, name: str, value: Any, unit: str) -> list[float]:
    if not isinstance(value, list):
        raise _fail(path, name, f'expected a list of numbers ({unit}), got {value!r}')
    return [_number(path, f'{name}[{i}]', x, unit) for i, x in enumerate(value)]


def _sim_section(path: Path, params_file: Path) -> tuple[HandLayout, dict[str, Any]]:
    """hand.* of a ROS 2 parameter file (layout, springs, damping, link thickness: the ones both the nodes
    and the core take)."""
    doc = yaml.safe_load(params_file.read_text()) or {}
    section: Mapping[str, Any] = {}
    for key in ('/**', 'hand_sim'):
        node = doc.get(key) if isinstance(doc, Mapping) else None
        if isinstance(node, Mapping) and isinstance(node.get('ros__parameters'), Mapping):
            section = node['ros__parameters']
            break
    hand_doc = section.get('hand', {}) or {}
    sim_doc = hand_doc if isinstance(hand_doc, Mapping) else {}
    default = HandLayout()
    try:
        hand = HandLayout(float(hand_doc.get('palm_radius', default.palm_radius)),
                          float(hand_doc.get('finger_spacing', default.finger_spacing)))
        hand.validate()
    except (TypeError, ValueError) as exc:
        raise _fail(path, 'params', f'{params_file}: {exc}') from None
    from hand_grasp.sim.quasistatic import SimConfig
    try:
        sim = {k: (tuple(float(x) for x in sim_doc[k]) if isinstance(sim_doc[k], list) else float(sim_doc[k]))
               for k in SIM_KEYS if k in sim_doc}
        SimConfig(**sim).validate()
    except (TypeError, ValueError) as exc:
        raise _fail(path, 'params', f'{params_file}: hand.*: {exc}') from None
    return hand, sim


def hand_from_params(params_file: str | Path) -> tuple[HandLayout, dict[str, Any]]:
    """hand.* of a ROS 2 parameter file: the palm layout and SimConfig's keyword arguments (springs,
    damping, link thickness), as hand_sim reads them; ScenarioError naming the file and the parameter."""
    params_file = Path(params_file)
    return _sim_section(params_file, params_file)


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file; ScenarioError naming the field on any problem."""
    path = Path(path)
    doc = read_yaml(path, ScenarioError, 'scenario ')
    top = _mapping(path, '', doc, _TOP)
    for required in ('workpiece', 'force'):
        if required not in top:
            raise _fail(path, required, 'missing')
    description = top.get('description', '')
    if not isinstance(description, str):
        raise _fail(path, 'description', f'expected a string, got {description!r}')
    # the design
    if 'params' in top:
        if not isinstance(top['params'], str):
            raise _fail(path, 'params', f'expected a file name, got {top["params"]!r}')
        params_file = (path.parent / top['params']).resolve()
    else:
        params_file = default_params_path()
    try:
        params = load_params(params_file)
    except ParameterError as exc:
        raise _fail(path, 'params', str(exc)) from None
    hand, sim = _sim_section(path, params_file)
    # the workpiece
    wp = _mapping(path, 'workpiece', top['workpiece'], _WORKPIECE)
    if 'type' not in wp:
        raise _fail(path, 'workpiece.type', 'missing')
    if not isinstance(wp['type'], str) or wp['type'] not in TYPES:
        raise _fail(path, 'workpiece.type', f'must be one of {", ".join(TYPES)} (got {wp["type"]!r})')
    size = _numbers(path, 'workpiece.size', wp['size'], 'm') if 'size' in wp else None   # mass, friction: below
    pose = _numbers(path, 'workpiece.pose', wp['pose'], 'm, rad') if 'pose' in wp else None
    try:
        workpiece = Workpiece.make(wp['type'], size, pose)
    except WorkpieceError as exc:
        raise ScenarioError(f'scenario {path}: field {str(exc).removeprefix("parameter ")}') from None
    # the force profile
    force = _mapping(path, 'force', top['force'], _FORCE)
    if 'f10' not in force:
        raise _fail(path, 'force.f10', 'missing')
    f10 = force['f10']
    values = _numbers(path, 'force.f10', f10, 'N') if isinstance(f10, list) else [_number(path, 'force.f10', f10, 'N')]
    if len(values) not in (1, N_FINGERS):
        raise _fail(path, 'force.f10', f'one value for every finger or {N_FINGERS}, got {len(values)}')
    for v in values:
        if not 0.0 <= v <= MAX_ACTUATOR_FORCE:
            raise _fail(path, 'force.f10', f'must be in [0, {MAX_ACTUATOR_FORCE:g}] N (got {v:g})')
    durations = {}
    for p in PHASES:
        v = _number(path, f'force.{p}', force.get(p, 0.0), 's')
        if v < 0:
            raise _fail(path, f'force.{p}', f'duration must be >= 0 s (got {v:g})')
        durations[p] = v
    if sum(durations.values()) <= 0:
        raise _fail(path, 'force', 'the profile lasts 0 s: give force.ramp, force.hold or force.release')
    return Scenario(name=path.stem, path=path, description=description, params_file=params_file, params=params,
                    hand=hand, sim=sim, workpiece=workpiece,
                    f10=tuple(values * N_FINGERS if len(values) == 1 else values),  # type: ignore[arg-type]
                    durations=durations, **_lift_fields(path, top, wp))


def _lift_fields(path: Path, top: Mapping[str, Any], wp: Mapping[str, Any]) -> dict[str, Any]:
    """lift.gravity (m/s^2, 3 values), workpiece.mass (kg, > 0), workpiece.friction (>= 0), validated."""
    lift = _mapping(path, 'lift', top.get('lift', {}), _LIFT)
    gravity = _numbers(path, 'lift.gravity', lift['gravity'], 'm/s^2') if 'gravity' in lift else list(LIFT_GRAVITY)
    if len(gravity) != 3 or max(abs(g) for g in gravity) > 100:
        raise _fail(path, 'lift.gravity', f'3 values in m/s^2, each within 100 (got {gravity})')
    mass = _number(path, 'workpiece.mass', wp.get('mass', 0.1), 'kg')
    if mass <= 0:
        raise _fail(path, 'workpiece.mass', f'must be > 0 kg (got {mass:g})')
    friction = _number(path, 'workpiece.friction', wp.get('friction', 0.8), 'Coulomb coefficient')
    if friction < 0:
        raise _fail(path, 'workpiece.friction', f'must be >= 0 (got {friction:g})')
    return {'lift_gravity': tuple(gravity), 'mass': mass, 'friction': friction}


def scenarios_dir() -> Path:
    """config/scenarios: from the installed share directory, else from the source tree."""
    return default_params_path().parent / 'scenarios'


def shipped_scenarios() -> list[Path]:
    """The scenario files shipped with the package, sorted by name."""
    return sorted(scenarios_dir().glob('*.yaml'))
