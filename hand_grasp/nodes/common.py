"""What every node shares: declared parameters with descriptions and ranges, --help, the main loop."""
from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import Any, Callable, Sequence

from hand_grasp.model import FingerParams, ParameterError, params_from_mapping
from hand_grasp.model.params import KEYS

FINGER_DOC = {
    'l1': 'm, chord O2O3 = O4O5 of the spherical mechanism', 'l2': 'm, intermediate phalanx',
    'l3': 'm, distal phalanx', 'a0': 'm, actuator length at home', 'a1': 'm, Loop 3 lever P2P3',
    'a2': 'm, Loop 2 rocker P5P7', 'b1': 'm, Loop 3 rod', 'b2': 'm, Loop 2 rod', 'c0': 'm, actuator lever',
    'c1': 'm, Loop 3 rocker arm', 'c2': 'm, Loop 2 distal crank', 'k1': 'm, contact S1 from O2',
    'k2': 'm, contact S2 from O5', 'k3': 'm, contact S3 from O6', 'k4': 'm, contact S4 from O7',
    'q1': 'm, offset of S1', 'q2': 'm, offset of S2', 'q3': 'm, offset of S3', 'q4': 'm, offset of S4',
    'delta7': 'rad, distal crank angle, in (0, pi)', 'alpha': 'rad, arcs O2O3 = O4O5, in (0, pi)',
    'eta': 'rad, arcs O3O4 = O5O2, in (0, pi)', 'f10': 'N, nominal actuator force, >= 0',
    'h1': 'm, flexion axis below C (not in the paper\'s Table)',
}


@dataclass(frozen=True)
class Param:
    name: str
    default: Any
    description: str
    lo: float | None = None
    hi: float | None = None
    read_only: bool = False


class StartupError(RuntimeError):
    """An invalid parameter at start-up: the message names it; the node exits with status 2."""


def finger_params_spec() -> list[Param]:
    base = FingerParams()
    rng = {'delta7': (0.0, 3.141592653589793), 'alpha': (0.0, 3.141592653589793), 'eta': (0.0, 3.141592653589793),
           'f10': (0.0, 1000.0)}
    out = []
    for k in KEYS:
        lo, hi = rng.get(k, (-1.0, 1.0) if k.startswith('q') else (0.0, 1.0))
        out.append(Param(f'finger.{k}', float(getattr(base, k)), FINGER_DOC[k], lo, hi, read_only=True))
    return out


def declare(node, specs: Sequence[Param]) -> dict[str, Any]:
    """Declare every parameter with its description and range; raise StartupError naming a bad one."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    from rclpy.exceptions import ParameterException

    values = {}
    for s in specs:
        d = ParameterDescriptor(description=s.description, read_only=s.read_only)
        if s.lo is not None and isinstance(s.default, float):
            d.floating_point_range = [FloatingPointRange(from_value=float(s.lo), to_value=float(s.hi), step=0.0)]
        elif s.lo is not None and isinstance(s.default, int) and not isinstance(s.default, bool):
            d.integer_range = [IntegerRange(from_value=int(s.lo), to_value=int(s.hi), step=1)]
        try:
            p = node.declare_parameter(s.name, s.default, d)
        except ParameterException as exc:
            raise StartupError(f"parameter '{s.name}': {exc}") from None
        value = p.value
        if isinstance(s.default, list):
            if not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in value):
                raise StartupError(f"parameter '{s.name}': expected a list of numbers, got {value!r}")
            value = [float(x) for x in value]
        elif isinstance(s.default, float) and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        elif type(value) is not type(s.default):
            raise StartupError(f"parameter '{s.name}': expected {type(s.default).__name__}, got {value!r}")
        values[s.name] = value
    return values


def finger_params(values: dict[str, Any]) -> FingerParams:
    try:
        return params_from_mapping({k.split('.', 1)[1]: v for k, v in values.items() if k.startswith('finger.')})
    except ParameterError as exc:
        raise StartupError(f"parameter 'finger.{exc.name}': {exc.constraint}"
                           + ('' if exc.value is None else f' (got {exc.value!r})')) from None


def help_text(prog: str, summary: str, specs: Sequence[Param], topics: str) -> str:
    lines = [f'usage: ros2 run hand_grasp {prog} [--ros-args -p NAME:=VALUE | --params-file FILE ...]', '',
             summary, '', topics, '', 'parameters:']
    for s in specs:
        rng = '' if s.lo is None else f' [{s.lo:g}, {s.hi:g}]'
        lines.append(f'  {s.name} (default {s.default!r}{rng}): {s.description}')
    return '\n'.join(lines)


def warm_up_model() -> None:
    """Compile the model's kernels (or load them from numba's cache) before a node exists.

    numba compiles a kernel at its first call: about 20 s here with a cold cache, 0.5 s from the
    cache. A node that did it on its first message would have subscribed long before it could
    answer, and stability_monitor, whose timers cannot run meanwhile, then judged the silence
    STALE. Done here, the node's topics appear only once it is ready. Shapes and dtypes are those
    of the nodes' calls (three fingers, float64), so no later call compiles again.
    """
    import numpy as np

    from hand_grasp.model import FingerParams, evaluate, home
    p = FingerParams()
    evaluate(p, np.tile(home(p).q, (3, 1)), np.full(3, p.f10))


def run(prog: str, summary: str, specs: Sequence[Param], topics: str, make_node: Callable[[], Any],
        argv: list[str] | None = None) -> int:
    """Entry point: --help without ROS, else warm the model up, init, build the node, spin until
    SIGINT/SIGTERM."""
    argv = sys.argv if argv is None else argv
    ros_at = argv.index('--ros-args') if '--ros-args' in argv else len(argv)
    if any(a in ('-h', '--help') for a in argv[1:ros_at]):
        print(help_text(prog, summary, specs, topics))
        return 0
    warm_up_model()
    import rclpy
    from rclpy.executors import ExternalShutdownException

    rclpy.init(args=argv)
    node = None
    try:
        node = make_node()
        rclpy.spin(node)
    except StartupError as exc:
        print(f'[{prog}] FATAL: {exc}', file=sys.stderr, flush=True)
        return 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
