"""The finger model (numpy only): parameters, geometry and loop closures, J, T, f, validity."""
from .criterion import (COND_MAX, Criterion, evaluate, evaluate_at, evaluate_closed, held_joints, jacobian_J,
                        transmission_T)
from .geometry import FingerGeometry, Home, geometry, home, layout
from .params import FingerParams, ParameterError, default_params_path, load_params, params_from_mapping
from .reasons import Reason, reason_name, reason_names

__all__ = [
    'COND_MAX', 'Criterion', 'FingerGeometry', 'FingerParams', 'Home', 'ParameterError', 'Reason',
    'default_params_path', 'evaluate', 'evaluate_at', 'evaluate_closed', 'geometry', 'held_joints', 'home',
    'jacobian_J', 'layout', 'load_params', 'params_from_mapping', 'reason_name', 'reason_names', 'transmission_T',
]
