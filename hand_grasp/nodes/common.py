"""What every node shares: declared parameters with descriptions and ranges, --help, the main loop."""
from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import Any, Callable, Sequence

from hand_grasp.model import FingerParams, ParameterError, params_from_mapping
from hand_grasp.model.params import KEYS
from hand_grasp.nodes.teardown import shut_down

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


def hand_params_spec() -> list[Param]:
    """The hand's description beyond the finger (hand.*): palm layout, return springs, damping, link
    thickness, declared alike by hand_sim and stability_monitor (one parameter file for both), read-only:
    the monitor judges the hand the simulator simulates."""
    from hand_grasp.hand import (JOINT_DAMPING, LINK_THICKNESS, SPRING_REST_OFFSET, SPRING_STIFFNESS,
                                 HandLayout)
    lay = HandLayout()
    return [
        Param('hand.palm_radius', lay.palm_radius, "m, |x| of the fingers' base points (flexion axes) from the "
              'palm centre', 0.001, 1.0, read_only=True),
        Param('hand.finger_spacing', lay.finger_spacing, 'm, distance between the base points of fingers 2 and 3',
              0.001, 1.0, read_only=True),
        Param('hand.stiffness', list(SPRING_STIFFNESS), 'N m/rad, return springs of theta1, theta2, theta6, theta7',
              read_only=True),
        Param('hand.rest_offset', list(SPRING_REST_OFFSET), "rad, the springs' free angles minus home (beyond a "
              'stop: a preload)', read_only=True),
        Param('hand.damping', list(JOINT_DAMPING), 'N m s/rad, joint damping (loads a moving finger only)',
              read_only=True),
        Param('hand.link_thickness', LINK_THICKNESS, 'm, thickness of the links (contact faces at half of it)',
              0.0, 0.05, read_only=True),
    ]


def finger_params_spec() -> list[Param]:
    base = FingerParams()
    rng = {'delta7': (0.0, 3.141592653589793), 'alpha': (0.0, 3.141592653589793), 'eta': (0.0, 3.141592653589793),
           'f10': (0.0, 1000.0)}
    out = []
    for k in KEYS:
        lo, hi = rng.get(k, (-1.0, 1.0) if k.startswith('q') else (0.0, 1.0))
        out.append(Param(f'finger.{k}', float(getattr(base, k)), FINGER_DOC[k], lo, hi, read_only=True))
    return out


def _coerce(param, default: Any):
    """An INTEGER (array) given for a decimal (array) parameter, as ROS users type them
    (``-p sim_rate:=500``), as the DOUBLE (array) it is declared as; any other parameter unchanged."""
    from rclpy.parameter import Parameter
    if isinstance(default, float) and not isinstance(default, bool) and param.type_ == Parameter.Type.INTEGER:
        return Parameter(param.name, Parameter.Type.DOUBLE, float(param.value))
    if isinstance(default, list) and param.type_ == Parameter.Type.INTEGER_ARRAY:
        return Parameter(param.name, Parameter.Type.DOUBLE_ARRAY, [float(x) for x in param.value])
    if isinstance(default, list) and param.type_ == Parameter.Type.STRING:
        return _list_from_string(param)
    return param


def _list_from_string(param):
    """``ros2 param set NODE workpiece.pose '[0, 0, 0.05, 0, 0, 0]'``: ros2cli sends a list mixing
    integers and decimals as the STRING it was typed as; a list of numbers in it is that DOUBLE_ARRAY.
    Any other string is returned unchanged (then refused, naming the parameter)."""
    import yaml
    from rclpy.parameter import Parameter
    try:
        value = yaml.safe_load(param.value)
    except yaml.YAMLError:
        return param
    given = _given_value(value, [0.0])
    if isinstance(given, list) and given and all(isinstance(x, float) for x in given):
        return Parameter(param.name, Parameter.Type.DOUBLE_ARRAY, given)
    return param


def _type_problem(param, default: Any) -> str:
    """Why ``param`` (after _coerce) does not have the declared type of ``default``; '' when it has."""
    from rclpy.parameter import Parameter
    if param.type_ == Parameter.Type.from_parameter_value(default):
        return ''
    want = ('a list of numbers' if isinstance(default, list) else
            {bool: 'true or false', int: 'an integer', float: 'a number', str: 'a string'}[type(default)])
    return f"parameter '{param.name}': expected {want}, got {param.value!r}"


def _given_value(value: Any, default: Any) -> Any:
    """A value given in --ros-args (YAML-parsed) as the declared type: integers as decimals for a
    decimal parameter, a list of integers and decimals (``[0, 0, 0.05]``) as a list of decimals;
    anything else unchanged (declare then names the parameter with the type it has)."""
    def number(x: Any) -> bool:
        return isinstance(x, (int, float)) and not isinstance(x, bool)
    if isinstance(default, float) and not isinstance(value, bool) and isinstance(value, int):
        return float(value)
    if isinstance(default, list) and isinstance(value, list) and value and all(number(x) for x in value):
        return [float(x) for x in value]
    return value


def declare(node, specs: Sequence[Param], defaults: dict[str, Any] | None = None,
            problems: dict[str, str] | None = None) -> dict[str, Any]:
    """Declare every parameter with its description and range; raise StartupError naming a bad one,
    or a given parameter no node of the package declares (with the closest known name).

    ``defaults`` replaces some specs' defaults (e.g. ones derived from the namespace); a callable
    there is called with the values declared before it (``frame_id`` from ``joint_prefix``). An
    integer given for a decimal parameter is taken as that number (``-p warn_margin:=0``), integers
    in a list of decimals too. The values given are read from the ROS arguments (:func:`given_parameters`)
    and declared with ``ignore_override`` (rclpy's public API; its own overrides are not read).
    ``problems`` given (a managed node that must stay up to be fixed): a bad value is put there (name
    -> reason) and the parameter declared with its default instead of raising; an unknown name still
    raises (no parameter set can fix it).
    """
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    from rclpy.exceptions import ParameterException

    given, shared = given_parameters(node)
    values: dict[str, Any] = {}
    defaults = defaults or {}
    later = [s for s in specs if callable(defaults.get(s.name))]       # derived from the others
    for s in [s for s in specs if s not in later] + later:
        default = defaults.get(s.name, s.default)
        if callable(default):
            default = default(values)
        d = ParameterDescriptor(description=s.description, read_only=s.read_only)
        if s.lo is not None and isinstance(default, float):
            d.floating_point_range = [FloatingPointRange(from_value=float(s.lo), to_value=float(s.hi), step=0.0)]
        elif s.lo is not None and isinstance(default, int) and not isinstance(default, bool):
            d.integer_range = [IntegerRange(from_value=int(s.lo), to_value=int(s.hi), step=1)]
        try:
            if s.name in given:
                p = node.declare_parameter(s.name, _given_value(given[s.name], default), d, ignore_override=True)
            else:
                p = node.declare_parameter(s.name, default, d)
        except ParameterException as exc:
            if problems is None:
                raise StartupError(f"parameter '{s.name}': {exc}") from None
            problems[s.name] = f"parameter '{s.name}': {exc}"
            p = node.declare_parameter(s.name, default, d, ignore_override=True)
        value, bad = _declared_value(s.name, p.value, default)
        if bad and problems is None:
            raise StartupError(bad)
        if bad:
            problems[s.name] = bad
            node.undeclare_parameter(s.name)
            value = node.declare_parameter(s.name, default, d, ignore_override=True).value
        values[s.name] = value
    declared = [s.name for s in specs] + [n for n in ('use_sim_time', *given) if node.has_parameter(n)]
    problem = unknown_parameter(given, shared, declared)
    if problem:
        raise StartupError(problem)
    return {s.name: values[s.name] for s in specs}


def _declared_value(name: str, value: Any, default: Any) -> tuple[Any, str]:
    """(the value as the spec's type, '') or (value, the reason it does not fit the spec)."""
    if isinstance(default, list):
        if not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in value):
            return value, f"parameter '{name}': expected a list of numbers, got {value!r}"
        return [float(x) for x in value], ''
    if type(value) is not type(default):
        return value, f"parameter '{name}': expected {type(default).__name__}, got {value!r}"
    return value, ''


#: the ROS arguments the node's process was started with (set by :func:`run`; else sys.argv)
ROS_ARGV: list[str] | None = None
#: modules of the package's nodes whose SPECS a parameter file's wildcard section (/**) may serve
PACKAGE_NODES = ('hand_sim', 'stability_monitor')


def ros_arguments(argv: Sequence[str]) -> list[str]:
    """The tokens of every ``--ros-args ... [--]`` section of ``argv``."""
    out, inside = [], False
    for a in argv:
        if a == '--ros-args':
            inside = True
        elif a == '--' and inside:
            inside = False
        elif inside:
            out.append(a)
    return out


def _flatten(tree: dict, prefix: str = '') -> dict[str, Any]:
    """{'finger': {'l1': 0.05}} -> {'finger.l1': 0.05} (a parameter file's nesting)."""
    out: dict[str, Any] = {}
    for k, v in tree.items():
        if isinstance(v, dict):
            out.update(_flatten(v, f'{prefix}{k}.'))
        else:
            out[f'{prefix}{k}'] = v
    return out


def node_key_matches(key: str, fqn: str) -> tuple[bool, bool]:
    """(matches, wildcard): whether a parameter file's node key (``/**``, ``hand_sim``, ``/ns/hand_sim``,
    ``/**/hand_sim``, ``/*/hand_sim``) selects the node of fully qualified name ``fqn``, as rcl matches
    them, and whether it holds a wildcard (then it may serve several kinds of node)."""
    import re
    k = key if key.startswith('/') else '/' + key
    pattern = ''.join('(?:/[^/]+)*' if part == '**' else '/[^/]+' if part == '*' else '/' + re.escape(part)
                      for part in k.strip('/').split('/'))
    return re.fullmatch(pattern or '/', fqn) is not None, '*' in k


def given_parameters(node, argv: Sequence[str] | None = None) -> tuple[dict[str, Any], set[str]]:
    """The parameters the ROS arguments give this node, in their order (a later one wins): the
    sections of ``--params-file`` files whose key selects it and ``-p``/``--param NAME:=VALUE``
    (``NODE:NAME:=VALUE`` for this node only), values YAML-parsed as rcl parses them. Also the names
    given only through wildcard sections (``/**``: they may be another node's)."""
    import yaml
    ros = ros_arguments(sys.argv if argv is None and ROS_ARGV is None else (argv or ROS_ARGV))
    fqn, name = node.get_fully_qualified_name(), node.get_name()
    given: dict[str, Any] = {}
    shared: set[str] = set()
    for flag, arg in zip(ros, ros[1:]):
        if flag == '--params-file':
            try:
                with open(arg, encoding='utf-8') as fh:
                    doc = yaml.safe_load(fh) or {}
            except (OSError, yaml.YAMLError):
                continue                    # params_file_problem has said why
            for key, section in doc.items():
                matches, wildcard = node_key_matches(str(key), fqn)
                params = _flatten(section.get('ros__parameters') or {}) if matches else {}
                given.update(params)
                shared = (shared | set(params)) if wildcard else shared - set(params)
        elif flag in ('-p', '--param') and ':=' in arg:
            lhs, text = arg.split(':=', 1)
            node_part, _, pname = lhs.rpartition(':')
            if node_part and node_part not in (name, fqn):
                continue
            try:
                given[pname] = yaml.safe_load(text)
            except yaml.YAMLError:
                given[pname] = text
            shared.discard(pname)
    return given, shared


def _mixed_numbers(value: Any) -> bool:
    """A list of integers and decimals both (rcl refuses it: 'Sequence should be of same type')."""
    return (isinstance(value, list) and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in value)
            and any(isinstance(x, int) for x in value) and any(isinstance(x, float) for x in value))


def _as_decimals(tree: Any) -> tuple[Any, bool]:
    """``tree`` (YAML data) with each list of integers and decimals made of decimals; whether any was."""
    if isinstance(tree, dict):
        out = {k: _as_decimals(v) for k, v in tree.items()}
        return {k: v for k, (v, _) in out.items()}, any(c for _, c in out.values())
    if _mixed_numbers(tree):
        return [float(x) for x in tree], True
    return tree, False


def _private_dir(prog: str = 'hand_grasp') -> str:
    """A directory of this process's own, removed at its exit."""
    import atexit
    import shutil
    import tempfile
    path = tempfile.mkdtemp(prefix=f'{prog}_params_')
    atexit.register(shutil.rmtree, path, ignore_errors=True)
    return path


def decimal_lists(argv: Sequence[str], tmpdir: str | None = None) -> list[str]:
    """``argv`` with every list mixing integers and decimals (``-p workpiece.pose:=[0, 0, 0.05, 0, 0, 0]``,
    the same in a --params-file) given as decimals, which rcl would refuse ('Sequence should be of same
    type'): a ``-p`` value rewritten, a parameter file copied so into ``tmpdir`` (default: a directory
    removed at exit, made when needed). Others unchanged."""
    import os
    import yaml
    out, section = list(argv), False
    for i, a in enumerate(out):
        section = (a == '--ros-args') or (section and a != '--')
        if not section or i == 0 or out[i - 1] not in ('-p', '--param', '--params-file'):
            continue
        try:
            if out[i - 1] == '--params-file':
                with open(a, encoding='utf-8') as fh:
                    doc, changed = _as_decimals(yaml.safe_load(fh))
                if changed:
                    tmpdir = tmpdir or _private_dir()
                    out[i] = os.path.join(tmpdir, f'{i}_{os.path.basename(a)}')
                    with open(out[i], 'w', encoding='utf-8') as fh:
                        yaml.safe_dump(doc, fh)
            elif ':=' in a:
                lhs, text = a.split(':=', 1)
                value = yaml.safe_load(text)
                if _mixed_numbers(value):
                    out[i] = f'{lhs}:=[{", ".join(repr(float(x)) for x in value)}]'
        except (OSError, yaml.YAMLError):
            continue                    # left as given: params_file_problem or rcl says why
    return out


def package_parameter_names() -> set[str]:
    """Every parameter name some node of the package declares (for a wildcard section of a file)."""
    import importlib
    return {s.name for m in PACKAGE_NODES for s in importlib.import_module(f'hand_grasp.nodes.{m}').SPECS}


def unknown_parameter(given: dict[str, Any], shared: set[str], declared: Sequence[str]) -> str:
    """Why a given parameter is refused ('' when none is): one the node does not declare, or, given
    only in a wildcard section, one that no node of the package declares; with the closest known name."""
    import difflib
    declared = set(declared)
    unknown = [n for n in given if n not in declared]
    if not unknown:
        return ''
    everyone = package_parameter_names() | declared if any(n in shared for n in unknown) else set()
    for n in unknown:
        known = everyone if n in shared else declared
        if n in known:
            continue
        close = difflib.get_close_matches(n, sorted(known), n=1, cutoff=0.6)
        hint = f' (did you mean {close[0]}?)' if close else ''
        return f"unknown parameter '{n}'{hint}: not declared by this node, nothing reads it"
    return ''


def watch_parameters(node, specs: Sequence[Param], on_change: Callable[[dict[str, Any]], str],
                     add: Callable[[dict[str, Any]], dict[str, Any]] | None = None) -> None:
    """Run-time ``set_parameters`` of the declared parameters.

    Integers are accepted for decimals (as at start-up); a value of another type is refused with a
    reason naming the parameter (rclpy's own type error does not name it); ``on_change(changes)``
    (name -> new value, lists as floats) validates and applies them all, or none, and returns ''
    or the reason of a refusal, naming the parameter. ``add(changes)`` may return further changes
    that follow from these (e.g. a new workpiece type resets its size), set in the same call.
    Ranges and read-only are checked by rclpy from the declared descriptors before.
    """
    from rcl_interfaces.msg import SetParametersResult
    from rclpy.parameter import Parameter

    declared = {s.name: s.default for s in specs}
    refused: dict[str, str] = {}          # this call's wrong types, found before rclpy's own check

    def pre_set(params: list[Parameter]) -> list[Parameter]:
        refused.clear()
        out = []
        for prm in params:
            if prm.name in declared:
                prm = _coerce(prm, declared[prm.name])
                problem = _type_problem(prm, declared[prm.name])
                if problem:
                    # a stand-in of the declared type passes rclpy's type check, so that on_set
                    # refuses the call with our reason
                    refused[prm.name] = problem
                    prm = Parameter(prm.name, value=node.get_parameter(prm.name).value)
            out.append(prm)
        if add is not None and not refused:
            given = {prm.name for prm in out}
            extra = add({prm.name: prm.value for prm in out if prm.name in declared})
            out += [_coerce(Parameter(k, value=v), declared[k]) for k, v in extra.items() if k not in given]
        return out

    def on_set(params: list[Parameter]) -> SetParametersResult:
        if refused:
            return SetParametersResult(successful=False, reason='; '.join(refused.values()))
        changes = {}
        for prm in params:
            if prm.name in declared:
                changes[prm.name] = [float(x) for x in prm.value] if isinstance(declared[prm.name], list) \
                    else prm.value
        reason = on_change(changes) if changes else ''
        return SetParametersResult(successful=not reason, reason=reason)

    node.add_pre_set_parameters_callback(pre_set)
    node.add_on_set_parameters_callback(on_set)


def default_frame(values: dict[str, Any]) -> str:
    """frame_id's default, ``<joint_prefix>hand`` (``left_hand`` for ``left_``): two hands in one viewer
    are in two frames, as their joints are two sets of names."""
    return f"{values['joint_prefix']}hand"


def namespace_prefix(node) -> str:
    """The node's namespace without its slashes ('' in the root namespace), e.g. 'left_hand'."""
    return node.get_namespace().strip('/')


def with_namespace(node, name: str) -> str:
    """``name`` in the node's namespace, for the global /diagnostics: 'hand_grasp' in the root
    namespace (as without namespaces), 'left_hand/hand_grasp' under /left_hand."""
    ns = namespace_prefix(node)
    return f'{ns}/{name}' if ns else name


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


def params_file_problem(argv: Sequence[str]) -> str:
    """Why a ``--params-file FILE`` of the ROS arguments cannot be loaded ('' when each can).

    rcl would end in an RCLError traceback; checked first so that the node stops with one line.
    """
    import yaml
    ros = argv[list(argv).index('--ros-args') + 1:] if '--ros-args' in argv else []
    files = [ros[i + 1] for i, a in enumerate(ros[:-1]) if a == '--params-file']
    if ros and ros[-1] == '--params-file':
        return '--params-file needs a file name'
    for f in files:
        try:
            with open(f, encoding='utf-8') as fh:
                data = yaml.safe_load(fh)
        except OSError as exc:
            return f'--params-file {f}: cannot read it ({exc.strerror})'
        except yaml.YAMLError as exc:
            where = getattr(exc, 'problem_mark', None)
            return f'--params-file {f}: not valid YAML' + (f' (line {where.line + 1})' if where else '')
        if not isinstance(data, dict) or not all(isinstance(v, dict) and isinstance(v.get('ros__parameters'), dict)
                                                 for v in data.values()):
            return f"--params-file {f}: not a ROS 2 parameter file (NODE: {{ros__parameters: {{...}}}})"
    return ''


#: s of warm-up after which a node says it is compiling (a warm cache takes well under this)
WARM_UP_NOTICE = 5.0


def warm_up_with_notice(prog: str, warm_up: Callable[[], None], notice_after: float = WARM_UP_NOTICE) -> None:
    """``warm_up()``; if it takes longer than ``notice_after`` s (numba compiling on a cold cache, up
    to a minute), say so on stdout then, and how long it took at the end."""
    import threading
    import time
    t0 = time.monotonic()
    note = threading.Timer(notice_after, lambda: print(
        f'[{prog}] compiling the model\'s kernels (numba): up to a minute on a first start, then they load '
        'from the cache', flush=True))
    note.daemon = True
    note.start()
    try:
        warm_up()
    finally:
        note.cancel()
    took = time.monotonic() - t0
    if took > notice_after:
        print(f'[{prog}] kernels ready after {took:.1f} s', flush=True)


class StopSignals:
    """SIGINT and SIGTERM only set a flag, however often they come: the node finishes the callback it
    is in, leaves its loop, and shuts down with a valid context (ros2 launch sends SIGINT twice on
    Ctrl-C: a KeyboardInterrupt raised in destroy_node, or a publication after rclpy's own handler
    shut the context down, ended in a traceback)."""

    def __init__(self) -> None:
        import signal
        self.requested = False
        # set while nothing needs shutting down (the warm-up, before rclpy.init): a signal then prints
        # this and ends the process at once, exit 0. An exception raised from the handler instead can
        # land in one of llvmlite's ctypes callbacks, which swallows it and leaves numba broken.
        self.exit_now: str | None = None
        for s in (signal.SIGINT, signal.SIGTERM):
            signal.signal(s, self._handle)

    def _handle(self, _signum, _frame) -> None:
        self.requested = True
        if self.exit_now is not None:
            import os
            sys.stdout.flush()
            print(self.exit_now, file=sys.stderr, flush=True)
            os._exit(0)

    @staticmethod
    def ignore_sigint() -> None:
        """From the end of the loop on: Python's exit restores the default action of signals it
        handles (a SIGINT in the interpreter's finalization would kill the process, exit -2), not of
        ignored ones. A teardown that hangs in rcl or rmw ends by teardown.bounded_teardown."""
        import signal
        signal.signal(signal.SIGINT, signal.SIG_IGN)


#: HAND_GRASP_EXECUTOR: 'events' (default) or 'single'
EXECUTORS = ('events', 'single')


def make_executor(default: str = 'single'):
    """The executor that spins a node: 'events' is rclpy's events executor (rclpy.experimental.EventsExecutor,
    in C++: its dispatch of a message costs a fraction of SingleThreadedExecutor's, which rebuilds its wait
    set on every spin; SingleThreadedExecutor where this rclpy lacks it), 'single' SingleThreadedExecutor.
    The environment's HAND_GRASP_EXECUTOR, when set, chooses instead of ``default``."""
    import os
    from rclpy.executors import SingleThreadedExecutor
    kind = os.environ.get('HAND_GRASP_EXECUTOR') or default
    if kind not in EXECUTORS:
        raise StartupError(f"HAND_GRASP_EXECUTOR: one of {', '.join(EXECUTORS)} (got {kind!r})")
    if kind == 'events':
        try:
            from rclpy.experimental import EventsExecutor
        except ImportError:         # an rclpy without it
            return SingleThreadedExecutor()
        return EventsExecutor()
    return SingleThreadedExecutor()


def run(prog: str, summary: str, specs: Sequence[Param], topics: str, make_node: Callable[[], Any],
        argv: list[str] | None = None, *, warm_up: Callable[[], None] | None = None,
        executor_kind: str = 'single') -> int:
    """Entry point: --help without ROS, else ``warm_up()`` (hand_grasp.nodes.warmup: the node's
    kernels compiled before it subscribes), init, build the node, spin until SIGINT/SIGTERM (exit 0) with
    the executor of :func:`make_executor` (``executor_kind``).

    An invalid parameter or parameter file stops the node at start-up with one line (exit 2).
    """
    argv = sys.argv if argv is None else argv
    ros_at = argv.index('--ros-args') if '--ros-args' in argv else len(argv)
    if any(a in ('-h', '--help') for a in argv[1:ros_at]):
        print(help_text(prog, summary, specs, topics))
        return 0

    def fatal(message: str) -> int:
        print(f'[{prog}] FATAL: {message}', file=sys.stderr, flush=True)
        return 2
    problem = params_file_problem(argv)
    if problem:
        return fatal(problem)
    stop = StopSignals()            # before the warm-up: a signal during start-up stops the node too
    if warm_up is not None:         # a compilation cannot look at a flag: a signal ends the process
        stop.exit_now = f'[{prog}] stopped while compiling its kernels'
        warm_up_with_notice(prog, warm_up)
        stop.exit_now = None
    import rclpy
    from rclpy.signals import SignalHandlerOptions

    global ROS_ARGV
    argv = decimal_lists(argv)      # rcl refuses [0, 0, 0.05]: a list of decimals for it
    ROS_ARGV = list(argv)           # the node's parameters as given (declare reads them)
    try:
        rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    except Exception as exc:        # rcl's argument parsing (RCLError): one line, not a traceback
        return fatal(str(exc).splitlines()[0])
    node = executor = None
    try:
        node = make_node()
        executor = make_executor(executor_kind)
        executor.add_node(node)
        while not stop.requested and rclpy.ok() and not getattr(node, 'finalized', False):   # lifecycle shutdown
            executor.spin_once(timeout_sec=0.1)       # a signal is seen within 0.1 s
    except StartupError as exc:
        return fatal(str(exc))
    finally:
        stop.ignore_sigint()
        shut_down(node, executor)
    return 0
