"""Design parameters of one finger: the paper's Table "Design parameters", in SI units.

The table (mm, deg, N) is the default, stored in ``config/hand.yaml`` under
``/**: ros__parameters: finger:`` so that the same file is a ROS 2 parameter file for the nodes.
Nothing outside the Table enters the model: every other placement follows from the text
(docs/model.md §1).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path
from typing import Any, Mapping

import yaml


class ParameterError(ValueError):
    """An invalid design parameter; the message names the parameter and the violated constraint."""

    def __init__(self, name: str, constraint: str, value: Any = None) -> None:
        self.name = name
        self.constraint = constraint
        self.value = value
        shown = '' if value is None else f' (got {value!r})'
        super().__init__(f"parameter '{name}': {constraint}{shown}")


@dataclass(frozen=True)
class FingerParams:
    """One finger. Lengths in m, angles in rad, force in N. Names are the paper's symbols."""

    l1: float = 0.061            # m, chord of the alpha links O2O3, O4O5 (= the proximal phalanx P1O6 at home)
    l2: float = 0.041            # m, intermediate phalanx O6O7
    l3: float = 0.038            # m, distal phalanx
    a0: float = 0.100            # m, |P9 O1|: the actuator's palm anchor from the flexion axis
    a1: float = 0.038            # m, Loop 3 lever P2P3
    a2: float = 0.038            # m, Loop 2 rocker P5P7
    b1: float = 0.058            # m, Loop 3 rod P3P4
    b2: float = 0.058            # m, Loop 2 rod P7P8
    c0: float = 0.028            # m, |P11 O1|: the actuator lever P2P11
    c1: float = 0.016            # m, Loop 3 rocker arm P5P4
    c2: float = 0.016            # m, Loop 2 crank O7P8 on the distal phalanx
    k1: float = 0.0305           # m, |O2 S1| along O2O3 (table: l1/2)
    k2: float = 0.0305           # m, |O5 S2| along O5O4 (table: l1/2)
    k3: float = 0.0205           # m, |O6 S3| along the intermediate phalanx (table: l2/2)
    k4: float = 0.019            # m, |O7 S4| along the distal phalanx (table: l3/2)
    q1: float = 0.0              # m, offset of S1 along its force direction (table: q_i = 0)
    q2: float = 0.0              # m, offset of S2
    q3: float = 0.0              # m, offset of S3 (thickness side of the intermediate phalanx)
    q4: float = 0.0              # m, offset of S4
    delta7: float = math.pi / 2  # rad, angle between the distal phalanx and its crank O7P8
    alpha: float = math.radians(85.0)  # rad, arcs O2O3 = O4O5 of the spherical mechanism
    eta: float = math.radians(40.0)    # rad, arcs O3O4 = O5O2
    f10: float = 1.0             # N, nominal actuator force

    # -- derived lengths (paper's symbols) ----------------------------------------------------
    @property
    def r(self) -> float:
        """m, radius of the sphere through O2..O5: chord l1 subtends alpha."""
        return self.l1 / (2.0 * math.sin(self.alpha / 2.0))

    @property
    def z1(self) -> float:
        """m, Eq. moneq4: z1 = l1 cos(eta/2) / (2 sin(alpha/2)) = |C P1| = |C P5| (= |C O6|)."""
        return self.l1 * math.cos(self.eta / 2.0) / (2.0 * math.sin(self.alpha / 2.0))

    def with_(self, **changes: float) -> 'FingerParams':
        """A validated copy with some parameters changed."""
        p = replace(self, **changes)
        p.validate()
        return p

    def as_dict(self) -> dict[str, float]:
        return asdict(self)

    # -- validation ---------------------------------------------------------------------------
    def validate(self) -> None:
        """Raise :class:`ParameterError` naming the first parameter that breaks a constraint."""
        for f in fields(self):
            v = getattr(self, f.name)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
                raise ParameterError(f.name, 'must be a finite number', v)
        for name in ('l1', 'l2', 'l3', 'a0', 'a1', 'a2', 'b1', 'b2', 'c0', 'c1', 'c2'):
            if getattr(self, name) <= 0.0:
                raise ParameterError(name, 'length must be > 0 m', getattr(self, name))
        for name in ('alpha', 'eta'):
            v = getattr(self, name)
            if not 0.0 < v < math.pi:
                raise ParameterError(name, 'angle must be in (0, pi) rad', v)
        if not 0.0 < self.delta7 < math.pi:
            raise ParameterError('delta7', 'angle must be in (0, pi) rad', self.delta7)
        for name, link in (('k1', 'l1'), ('k2', 'l1'), ('k3', 'l2'), ('k4', 'l3')):
            v, lv = getattr(self, name), getattr(self, link)
            if not 0.0 <= v <= lv:
                raise ParameterError(name, f'contact location must be in [0, {link}] = [0, {lv}] m', v)
        if self.f10 < 0.0:
            raise ParameterError('f10', 'actuator force must be >= 0 N', self.f10)
        # Home of the spherical mechanism (Eqs. theta1, theta2): a spherical rectangle exists only
        # when the argument of the acos is in [-1, 1] and tan(alpha/2) tan(eta/2) < 1.
        t = math.tan(self.alpha / 2.0) * math.tan(self.eta / 2.0)
        if t >= 1.0:
            raise ParameterError('alpha', 'tan(alpha/2) tan(eta/2) < 1 is needed for the home (rectangle) '
                                          f'configuration of the spherical mechanism; with eta={self.eta}', self.alpha)
        # Loop closures at home are checked by the geometry (hand_grasp.model.geometry.check_closures).
        from .geometry import check_home_closures  # local import: geometry imports this module
        check_home_closures(self)


KEYS = tuple(f.name for f in fields(FingerParams))
#: the angles among KEYS (rad); f10 is a force (N), every other key a length (m)
ANGLES = ('delta7', 'alpha', 'eta')


def unit(name: str) -> str:
    """SI unit of the finger parameter ``name``: 'rad', 'N' or 'm' (e.g. for an axis label)."""
    return 'rad' if name in ANGLES else 'N' if name == 'f10' else 'm'


def params_from_mapping(values: Mapping[str, Any], *, base: FingerParams | None = None) -> FingerParams:
    """Build and validate parameters from a mapping of the paper's symbols to SI values."""
    base = base or FingerParams()
    unknown = sorted(set(values) - set(KEYS))
    if unknown:
        raise ParameterError(unknown[0], f'unknown finger parameter (known: {", ".join(KEYS)})')
    clean: dict[str, float] = {}
    for k, v in values.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ParameterError(k, 'must be a number in SI units', v)
        clean[k] = float(v)
    p = replace(base, **clean)
    try:
        p.validate()
    except ParameterError as exc:
        raise _culprit(exc, clean, base) from None
    return p


def _culprit(exc: ParameterError, clean: Mapping[str, float], base: FingerParams) -> ParameterError:
    """The error of a check that failed on a parameter left as in ``base`` (a loop that does not close,
    named after its rod) renamed after the given parameter that caused it: the first changed one
    without which the design is valid (``finger.l1: 0.5`` names l1, not b1); else ``exc`` itself."""
    if clean.get(exc.name, getattr(base, exc.name, None)) != getattr(base, exc.name, None):
        return exc                          # its own value was changed: rightly named
    for k in KEYS:
        if k not in clean or clean[k] == getattr(base, k):
            continue
        try:
            replace(base, **{**clean, k: getattr(base, k)}).validate()
        except ParameterError:
            continue
        return ParameterError(k, f'with this value, {exc.constraint} ({exc.name} = {getattr(base, exc.name)})',
                              clean[k])
    return exc


def finger_section(doc: Mapping[str, Any], source: str = '<mapping>') -> Mapping[str, Any]:
    """The ``finger`` mapping of a parameter document (ROS 2 params layout or plain)."""
    if not isinstance(doc, Mapping):
        raise ParameterError('finger', f'{source}: top level must be a mapping')
    for node_key in ('/**', 'hand_sim', 'stability_monitor'):
        node = doc.get(node_key)
        if isinstance(node, Mapping) and isinstance(node.get('ros__parameters'), Mapping):
            doc = node['ros__parameters']
            break
    section = doc.get('finger', doc)
    if not isinstance(section, Mapping):
        raise ParameterError('finger', f'{source}: must be a mapping of parameters')
    return section


def load_params(path: str | Path) -> FingerParams:
    """Load the ``finger`` section of a YAML file (``config/hand.yaml`` layout)."""
    path = Path(path)
    try:
        doc = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise ParameterError('params_file', f'cannot read {path}: {exc.strerror}') from None
    except yaml.YAMLError as exc:
        raise ParameterError('params_file', f'{path} is not valid YAML: {exc}') from None
    return params_from_mapping(finger_section(doc or {}, str(path)))


def default_params_path() -> Path:
    """``config/hand.yaml``: from the installed share directory, else from the source tree."""
    try:
        from ament_index_python.packages import get_package_share_directory
        p = Path(get_package_share_directory('hand_grasp')) / 'config' / 'hand.yaml'
        if p.exists():
            return p
    except Exception:  # noqa: BLE001 - not installed / no ament index: fall back to the source tree
        pass
    return Path(__file__).resolve().parents[2] / 'config' / 'hand.yaml'
