"""The whisker and its derived quantities, against numpy's own arithmetic on Table 1's values."""

import math
import pickle

import numpy as np
import pytest
from scipy import integrate

import vibrissa


def test_presets_are_table_1():
    w = vibrissa.Whisker.preset("rat-c1")
    assert (w.b, w.alpha, w.E, w.rho, w.zeta) == (88e-6, 1.8e-3, 3.3e9, 1.1e3, 0.041)
    a = vibrissa.Whisker.preset("artificial")
    assert (a.b, a.alpha, a.E, a.rho) == (600e-6, 8.1e-3, 1.19e9, 1.14e3)


def test_derived_quantities_by_numpy():
    w = vibrissa.Whisker(b=100e-6, alpha=2e-3, E=3e9, rho=1200.0, zeta=0.05, s_tip=0.1)
    L = 100e-6 / 2e-3
    assert w.length == pytest.approx(L, rel=1e-15)
    assert w.real_length == pytest.approx(L * 0.9, rel=1e-15)
    assert w.ei_base == pytest.approx(3e9 * math.pi * (100e-6) ** 4 / 4, rel=1e-14)
    assert w.k == pytest.approx(2 * math.sqrt(1200 / 3e9) * L / 2e-3, rel=1e-14)
    # Mass and inertia about the base by quadrature along the whisker, x from the base.
    radius = lambda x: 100e-6 * (1 - x / L)
    m, _ = integrate.quad(lambda x: 1200 * math.pi * radius(x) ** 2, 0, 0.9 * L)
    i, _ = integrate.quad(lambda x: 1200 * math.pi * radius(x) ** 2 * x ** 2, 0, 0.9 * L)
    assert w.mass == pytest.approx(m, rel=1e-10)
    assert w.inertia_base == pytest.approx(i, rel=1e-10)
    assert w.wave_speed_scale == pytest.approx(2e-3 * math.sqrt(3e9 / 1200), rel=1e-14)
    assert w.frequency_hz(10.0) == pytest.approx(10.0 / (2 * math.pi * w.k), rel=1e-14)
    assert w.distance_from_contact(0.4) == pytest.approx(0.6 * L, rel=1e-14)
    assert w.contact_from_distance(0.6 * L) == pytest.approx(0.4, rel=1e-14)


def test_tip_can_be_given_three_ways():
    a = vibrissa.Whisker(b=88e-6, alpha=1.8e-3, E=3.3e9, rho=1100.0, tip_radius=4.4e-6)
    b = vibrissa.Whisker(b=88e-6, alpha=1.8e-3, E=3.3e9, rho=1100.0, s_tip=0.05)
    c = vibrissa.Whisker(b=88e-6, alpha=1.8e-3, E=3.3e9, rho=1100.0, length=0.95 * 88e-6 / 1.8e-3)
    assert a.s_tip == pytest.approx(b.s_tip) and c.s_tip == pytest.approx(b.s_tip)


@pytest.mark.parametrize("kwargs, name", [
    (dict(b=-1.0), "b"), (dict(alpha=0.5), "alpha"), (dict(E=0.0), "E"),
    (dict(rho=float("nan")), "rho"), (dict(zeta=1.0), "zeta"), (dict(s_tip=1.0), "s_tip"),
    (dict(tip_radius=1.0), "tip_radius"),
])
def test_bad_parameters_name_themselves(kwargs, name):
    base = dict(b=88e-6, alpha=1.8e-3, E=3.3e9, rho=1100.0)
    base.update(kwargs)
    with pytest.raises(ValueError, match=f"invalid {name} ="):
        vibrissa.Whisker(**base)


def test_unknown_preset_and_contact_out_of_range():
    with pytest.raises(ValueError, match="invalid whisker = mouse"):
        vibrissa.Whisker.preset("mouse")
    with pytest.raises(ValueError, match="contact"):
        vibrissa.Whisker.preset("rat-c1").distance_from_contact(1.5)


def test_whiskers_pickle_as_their_parameters():
    w = vibrissa.Whisker.preset("rat-c1").with_zeta(0.02)
    assert pickle.loads(pickle.dumps(w)) == w


def test_to_dict_has_the_keys_and_values_of_the_cli_json(cli):
    import json
    import subprocess

    out = subprocess.run([cli, "whisker", "--whisker", "rat-c1", "--json"], check=True,
                         capture_output=True, text=True).stdout
    theirs = json.loads(out)
    ours = vibrissa.Whisker.preset("rat-c1").to_dict()
    assert set(ours) == set(theirs)
    for k, v in ours.items():
        assert v == pytest.approx(theirs[k], rel=1e-15), k
