"""Parameter loading and validation: each constraint raises an error naming the parameter."""
from __future__ import annotations

import math

import pytest
import yaml

from hand_grasp.model import FingerParams, ParameterError, default_params_path, load_params, params_from_mapping


def test_default_file_is_the_table_in_si():
    p = load_params(default_params_path())
    assert p == FingerParams()
    assert p.l1 == 0.061 and p.a0 == 0.100 and p.c1 == 0.016 and p.b2 == 0.058
    assert math.isclose(p.alpha, math.radians(85)) and math.isclose(p.eta, math.radians(40))
    assert p.k1 == p.l1 / 2 and p.k3 == p.l2 / 2 and p.k4 == p.l3 / 2


def test_stable_design_file_loads():
    p = load_params(default_params_path().parent / 'hand_stable.yaml')
    assert p != FingerParams()


@pytest.mark.parametrize('name', ['l1', 'l2', 'l3', 'a0', 'a1', 'a2', 'b1', 'b2', 'c0', 'c1', 'c2'])
def test_non_positive_length(name):
    with pytest.raises(ParameterError, match=f"'{name}'.*> 0"):
        params_from_mapping({name: 0.0})
    with pytest.raises(ParameterError, match=f"'{name}'"):
        params_from_mapping({name: -0.01})


@pytest.mark.parametrize('name', ['alpha', 'eta', 'delta7'])
@pytest.mark.parametrize('value', [0.0, math.pi, -0.1, 4.0])
def test_angle_out_of_open_interval(name, value):
    with pytest.raises(ParameterError, match=f"'{name}'.*\\(0, pi\\)"):
        params_from_mapping({name: value})


@pytest.mark.parametrize('name,link', [('k1', 'l1'), ('k2', 'l1'), ('k3', 'l2'), ('k4', 'l3')])
def test_contact_outside_its_link(name, link):
    with pytest.raises(ParameterError, match=f"'{name}'.*{link}"):
        params_from_mapping({name: 1.0})


def test_negative_force_and_offset():
    with pytest.raises(ParameterError, match="'f10'"):
        params_from_mapping({'f10': -1.0})
    with pytest.raises(ParameterError, match="'h1'"):
        params_from_mapping({'h1': -0.001})


def test_not_a_number():
    with pytest.raises(ParameterError, match="'l2'.*number"):
        params_from_mapping({'l2': 'long'})
    with pytest.raises(ParameterError, match="'l2'.*finite"):
        params_from_mapping({'l2': float('nan')})


def test_unknown_parameter():
    with pytest.raises(ParameterError, match="'l4'.*unknown"):
        params_from_mapping({'l4': 0.01})


def test_no_home_rectangle():
    with pytest.raises(ParameterError, match="'alpha'.*tan"):
        params_from_mapping({'alpha': 2.6, 'eta': 1.2})


def test_loop_closures_at_home():
    with pytest.raises(ParameterError, match="'b2'.*Loop 2"):
        params_from_mapping({'b2': 0.005})          # |P5 P8| = l'2 = 44 mm at home > a2 + b2
    with pytest.raises(ParameterError, match="'b1'.*Loop 3"):
        params_from_mapping({'b1': 0.150})


def test_a_bad_value_names_its_own_parameter():
    """Issue 23: finger.l1: 0.5 in a full parameter file (every other value the Table's) failed naming
    b1, the rod of the loop it no longer closes; it names l1 now, and still says which loop."""
    from dataclasses import asdict
    given = {**asdict(FingerParams()), 'l1': 0.5}
    with pytest.raises(ParameterError, match=r"'l1': with this value, Loop 3 .*b1 = 0.058.*got 0.5") as e:
        params_from_mapping(given)
    assert e.value.name == 'l1' and e.value.value == 0.5
    with pytest.raises(ParameterError, match="'l1'"):
        params_from_mapping({'l1': 0.5})
    with pytest.raises(ParameterError) as e:         # b1 itself wrong: b1, as before
        params_from_mapping({**asdict(FingerParams()), 'b1': 0.150})
    assert e.value.name == 'b1' and 'with this value' not in str(e.value)


def test_bad_files(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('finger: [1, 2')
    with pytest.raises(ParameterError, match='params_file.*not valid YAML'):
        load_params(bad)
    with pytest.raises(ParameterError, match='params_file.*cannot read'):
        load_params(tmp_path / 'missing.yaml')
    neg = tmp_path / 'neg.yaml'
    neg.write_text(yaml.safe_dump({'/**': {'ros__parameters': {'finger': {'l3': -0.038}}}}))
    with pytest.raises(ParameterError, match="'l3'"):
        load_params(neg)
