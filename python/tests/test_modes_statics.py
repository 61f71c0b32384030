"""Statics (Table 2) by the unit-load method and eigenmodes (Eq. 5) against scipy.special's Bessel
functions and the equation they solve."""

import math

import numpy as np
import pytest
from scipy import integrate, special

import vibrissa


@pytest.mark.parametrize("eps", [0.2, 0.44, 0.8])
def test_fixed_torque_rate_is_the_unit_load_stiffness(eps):
    # A clamped cone pushed sideways at d by a point load F: the deflection there is
    # δ = F ∫0^d (d − x)²/EI(x) dx (virtual work), the base torque F·d, so M/δ = d / ∫ … .
    w = vibrissa.Whisker.preset("artificial")
    L, d = w.length, w.distance_from_contact(eps)
    flex, _ = integrate.quad(lambda x: (d - x) ** 2 / (w.ei_base * (1 - x / L) ** 4), 0, d,
                             epsabs=0, epsrel=1e-13)
    r = vibrissa.statics(w, "fixed", contact=eps)
    assert r.torque_rate == pytest.approx(d / flex, rel=1e-9)
    assert r.curvature_rate == pytest.approx(r.torque_rate / w.ei_base, rel=1e-12)
    assert r.distance_m == pytest.approx(d)


def test_statics_by_distance_is_statics_by_contact():
    w = vibrissa.Whisker.preset("rat-c1")
    a = vibrissa.statics(w, "rotating", contact=0.5)
    b = vibrissa.statics(w, "rotating", distance=w.distance_from_contact(0.5))
    assert a.torque_rate == pytest.approx(b.torque_rate, rel=1e-13)
    with pytest.raises(ValueError, match="experiment"):
        vibrissa.statics(w, "sliding", contact=0.5)
    with pytest.raises(ValueError, match="contact"):
        vibrissa.statics(w, "fixed")


@pytest.mark.parametrize("boundary, contact", [("clamped-pinned", 0.44), ("clamped-free", None)])
def test_mode_shapes_lie_in_the_bessel_span(boundary, contact):
    # Eq. 5's solutions are V = s⁻¹ Z₂(2√(μ s)), Z any combination of J₂, Y₂, I₂, K₂.
    w = vibrissa.Whisker.preset("rat-c1")
    m = vibrissa.modes(w, boundary, contact=contact, count=4)
    s = np.linspace(m.start, 1.0, 60)
    V = m.shapes(s)
    for i, mu in enumerate(m.mu):
        z = 2 * np.sqrt(mu * s)
        basis = np.column_stack([f(2, z) / s for f in (special.jv, special.yv, special.iv,
                                                       special.kv)])
        scale = np.abs(basis).max(axis=0)
        coef, *_ = np.linalg.lstsq(basis / scale, V[i], rcond=None)
        resid = V[i] - (basis / scale) @ coef
        assert np.abs(resid).max() < 1e-8 * np.abs(V[i]).max(), (i, np.abs(resid).max())


def test_modes_solve_equation_5_and_are_normalized():
    # (s⁴V'')'' = μ² s² V, checked with V'''' by differences of the exact V'''; ∫ s²V² ds = 1.
    w = vibrissa.Whisker.preset("artificial")
    m = vibrissa.modes(w, "clamped-pinned", contact=0.3, count=3)
    s = np.linspace(0.35, 0.95, 2001)
    V, d2, d3 = m.shapes(s), m.shapes(s, 2), m.shapes(s, 3)
    d4 = np.gradient(d3, s, axis=1)
    lhs = 12 * s**2 * d2 + 8 * s**3 * d3 + s**4 * d4
    for i, mu in enumerate(m.mu):
        rhs = mu**2 * s**2 * V[i]
        inner = slice(5, -5)
        err = np.abs(lhs[i][inner] - rhs[inner]).max() / np.abs(rhs).max()
        assert err < 1e-4, (i, err)
    grid = np.linspace(m.start, 1.0, 4001)
    Vg = m.shapes(grid)
    norms = integrate.simpson(grid**2 * Vg**2, x=grid, axis=1)
    assert np.allclose(norms, 1.0, rtol=1e-6)
    # The eigenvalues' frequencies are f = μ/(2πk).
    assert np.allclose(m.frequency_hz, m.mu / (2 * math.pi * w.k), rtol=1e-14)


def test_modes_bad_arguments():
    w = vibrissa.Whisker.preset("rat-c1")
    with pytest.raises(ValueError, match="contact"):
        vibrissa.modes(w, "clamped-pinned")
    with pytest.raises(ValueError, match="boundary"):
        vibrissa.modes(w, "pinned-pinned", contact=0.4)
    with pytest.raises(ValueError, match="count"):
        vibrissa.modes(w, "clamped-free", count=0)
    with pytest.raises(ValueError, match="derivative"):
        vibrissa.modes(w, "clamped-free", count=2).shapes([0.5], derivative=4)
