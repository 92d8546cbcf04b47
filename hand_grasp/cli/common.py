"""Helpers shared by the command-line tools: parameter loading and error reporting."""
from __future__ import annotations

import sys
from pathlib import Path

from hand_grasp.model import FingerParams, ParameterError, default_params_path, load_params


def load_or_exit(path: str | None, prog: str) -> FingerParams:
    """Load finger parameters (default config/hand.yaml); exit 2 with the message on error."""
    try:
        return load_params(Path(path) if path else default_params_path())
    except ParameterError as exc:
        print(f'{prog}: error: {exc}', file=sys.stderr)
        raise SystemExit(2) from None


def linspace_arg(values: list[float] | None, default: tuple[float, float, int], name: str) -> tuple[float, float, int]:
    if values is None:
        return default
    lo, hi, n = values
    if not (n >= 2 and float(n).is_integer()):
        raise SystemExit(f'error: --{name} N must be an integer >= 2 (got {n})')
    if not hi > lo:
        raise SystemExit(f'error: --{name} MAX must be greater than MIN (got {lo} {hi})')
    return float(lo), float(hi), int(n)
