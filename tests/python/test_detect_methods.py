"""The methods of `stictionvalve.detect` on signals whose answer is known by hand: an even and an
odd cross-correlation, triangles against sines, Gaussian noise against a sine's derivative,
bicoherence of noise against quadratically phase-coupled harmonics, and ellipses whose chord
along OP is worked out from their axes."""

import math

import numpy as np
import pytest
from stictionvalve.detection import bicoherence, horch, oscillation, shape

T = np.arange(3000.0)
PERIOD = 100.0
W = 2 * math.pi / PERIOD


def test_an_even_cross_correlation_has_phase_zero_and_an_odd_one_pi_over_two():
    # OP in antiphase with PV (a proportional controller against an outside cycle): even.
    phase, at_zero = horch.ccf_phase(-np.cos(W * T), np.cos(W * T), PERIOD)
    assert abs(phase) < 0.02 and at_zero == pytest.approx(-1, abs=0.01)
    # OP a quarter period behind PV (integral action on a stuck valve's cycle): odd.
    phase, at_zero = horch.ccf_phase(np.sin(W * T), np.cos(W * T), PERIOD)
    assert abs(phase) == pytest.approx(math.pi / 2, abs=0.02) and abs(at_zero) < 0.01
    # An eighth of a period: half way, pi / 4.
    phase, _ = horch.ccf_phase(-np.cos(W * T - math.pi / 4), np.cos(W * T), PERIOD)
    assert abs(phase) == pytest.approx(math.pi / 4, abs=0.03)


def test_curve_fitting_tells_a_triangle_from_a_sine():
    triangle = 2 / math.pi * np.arcsin(np.sin(W * T))
    sine = np.sin(W * T)
    assert shape.stiction_index(triangle, triangle) > shape.STICTION_ABOVE
    assert shape.stiction_index(sine, sine) < shape.NONE_BELOW
    # Noise does not turn a sine into a triangle.
    noisy = sine + np.random.default_rng(3).normal(0, 0.05, len(T))
    assert shape.stiction_index(noisy, sine) < shape.NONE_BELOW


def test_half_cycles_are_the_spans_between_zero_crossings():
    spans = shape.half_cycles(np.sin(W * (T[:400] + 0.5)))
    # Zeros at 49.5, 99.5, ..., 349.5: six whole half cycles in 400 samples.
    assert spans == [(50 + 50 * k, 100 + 50 * k) for k in range(6)]


def test_the_derivative_of_noise_is_gaussian_and_of_a_sine_two_peaked():
    rng = np.random.default_rng(1)
    assert horch.derivative_rho(np.cumsum(rng.normal(size=3000)), 1) < horch.RHO_THRESHOLD
    assert horch.derivative_rho(np.sin(W * T), 1) > 0.9
    # A triangle's second difference is spikes: Gaussian-like once noise is in.
    triangle = 2 / math.pi * np.arcsin(np.sin(W * T)) + rng.normal(0, 1e-3, len(T))
    assert horch.derivative_rho(triangle, 2) < horch.RHO_THRESHOLD


def test_the_sine_noise_density_integrates_to_one_and_has_unit_variance():
    x = np.linspace(-6, 6, 4001)
    for rho in (0.0, 0.5, 0.9):
        density = horch.sine_noise_density(x, rho)
        assert np.trapezoid(density, x) == pytest.approx(1, abs=1e-3)
        assert np.trapezoid(density * x * x, x) == pytest.approx(1, abs=1e-2)


def test_bicoherence_is_low_for_noise_and_high_for_coupled_harmonics():
    rng = np.random.default_rng(1)
    noise_ngi, nli = bicoherence.indices(rng.normal(size=4000))
    assert noise_ngi < 0 and nli < bicoherence.NLI_THRESHOLD
    # A period that is no whole share of the segments: a tone whose phase repeats from segment
    # to segment leaks into its neighbour bins coherently and looks coupled.
    theta = 2 * math.pi * np.arange(4000) / 10.6
    coupled = np.cos(theta) + 0.6 * np.cos(2 * theta + 0.4) + 0.2 * rng.normal(size=4000)
    ngi, nli = bicoherence.indices(coupled)
    assert ngi > noise_ngi and nli > bicoherence.NLI_THRESHOLD
    # A pure sine in noise is linear and Gaussian enough: no harmonic to couple.
    assert bicoherence.indices(np.cos(theta) + 0.2 * rng.normal(size=4000))[0] < 0


def test_too_short_a_record_has_no_bicoherence():
    assert all(math.isnan(v) for v in bicoherence.indices(np.ones(40)))


@pytest.mark.parametrize("tilt", [0.0, 0.5, -1.1])
def test_the_ellipse_chord_along_op_is_worked_out_from_its_axes(tilt):
    theta = np.linspace(0, 2 * math.pi, 400, endpoint=False)
    m, n = 6.0, 2.0
    op = 50 + m * np.cos(theta) * math.cos(tilt) - n * np.sin(theta) * math.sin(tilt)
    pv = 20 + m * np.cos(theta) * math.sin(tilt) + n * np.sin(theta) * math.cos(tilt)
    expected = 2 * m * n / math.sqrt(m * m * math.sin(tilt) ** 2 + n * n * math.cos(tilt) ** 2)
    assert bicoherence.apparent_stiction(op, pv) == pytest.approx(expected, rel=1e-6)


def test_points_on_a_line_have_no_ellipse():
    x = np.linspace(0, 1, 50)
    assert math.isnan(bicoherence.apparent_stiction(x, 2 * x))


def test_a_regular_cycle_oscillates_and_noise_does_not():
    rng = np.random.default_rng(5)
    found = oscillation.find(np.sin(W * T[:751]) + 0.1 * rng.normal(size=751))
    assert found.oscillates and found.period == pytest.approx(PERIOD, rel=0.05)
    assert not oscillation.find(rng.normal(size=751)).oscillates


def test_a_long_record_is_read_where_it_oscillates():
    rng = np.random.default_rng(6)
    quiet = rng.normal(0, 0.1, 3000)
    cycling = np.sin(W * np.arange(1500)) + rng.normal(0, 0.1, 1500)
    found = oscillation.find(np.r_[quiet, cycling])
    assert found.oscillates and found.start >= 2250
