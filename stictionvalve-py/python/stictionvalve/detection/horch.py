"""Horch's two tests.

Cross-correlation (A. Horch, "A simple method for detection of stiction in control valves",
Control Engineering Practice 7 (1999) 1221-1231): in a self-regulating loop that oscillates
because its valve sticks, the controller's integral action turns the square-ish PV into a
triangular OP a quarter period behind it, so the cross-correlation of OP and PV is odd (zero at
lag 0); an oscillation from aggressive tuning or from outside gives an even one (an extremum at
lag 0). The figure is the phase of the lobe around lag 0, from its two zero crossings:
0 for an even function, +-pi/2 for an odd one; stiction when |phase| > pi/4, closer to odd.

Derivative distribution (A. Horch and A. J. Isaksson, "Detection of valve stiction in
integrating processes", European Control Conference 2001; A. Horch, PhD thesis, KTH 2000): in
an integrating loop a sticky valve makes PV triangular, so its second derivative is spikes and
noise (a Gaussian-like distribution), where a sinusoidal cycle gives the two-peaked distribution
of a sine. The figure is rho, the share of the derivative's variance that the best fitting
"sine plus Gaussian noise" distribution gives the sine: stiction when rho < 0.5. For a
self-regulating loop the first derivative plays that part (a square-ish PV).
"""

import math

import numpy as np

PHASE_THRESHOLD = math.pi / 4
RHO_THRESHOLD = 0.5
REFERENCE_CCF = "Horch, Control Eng. Practice 7 (1999) 1221-1231"
REFERENCE_DERIVATIVE = "Horch and Isaksson, ECC 2001; Horch, PhD thesis KTH 2000"


def cross_correlation(u, y, max_lag):
    """r_uy(lag) for lag in -max_lag..max_lag, normalised (means removed)."""
    u = u - np.mean(u)
    y = y - np.mean(y)
    n = len(u)
    scale = n * np.std(u) * np.std(y)
    lags = np.arange(-max_lag, max_lag + 1)
    full = np.correlate(y, u, mode="full") / scale  # full[n - 1 + lag] = sum u[k] y[k + lag]
    return lags, full[n - 1 - max_lag: n + max_lag]


def ccf_phase(u, y, period):
    """The phase of the lobe of r_uy around lag 0 (radians, in [-pi/2, pi/2]), or nan when the
    lobe has no zero crossing on one side within a period."""
    max_lag = int(min(len(u) // 2, max(4, round(1.5 * period))))
    lags, r = cross_correlation(u, y, max_lag)
    zero = max_lag
    sign = np.signbit(r)
    crossings = np.flatnonzero(sign[1:] != sign[:-1])
    # The interpolated lag where r crosses zero between samples i and i + 1.
    at = lags[crossings] + r[crossings] / (r[crossings] - r[crossings + 1])
    right = at[at >= 0]
    left = at[at < 0]
    if right.size == 0 or left.size == 0:
        return math.nan, r[zero]
    tau_r, tau_l = float(right.min()), float(left.max())
    return math.pi * (tau_l + tau_r) / 2 / (tau_r - tau_l), float(r[zero])


def sine_noise_density(x, rho):
    """The density at x of a sin(theta) + e, theta uniform, e Gaussian, with unit variance of
    which the sine holds rho (a = sqrt(2 rho), var e = 1 - rho)."""
    a = math.sqrt(2 * rho)
    sigma = math.sqrt(max(1 - rho, 1e-4))
    theta = np.linspace(0, math.pi, 200, endpoint=False) + math.pi / 400
    centres = a * np.cos(theta)
    gaussians = np.exp(-0.5 * ((x[:, None] - centres[None, :]) / sigma) ** 2)
    return gaussians.mean(axis=1) / (sigma * math.sqrt(2 * math.pi))


def derivative_rho(y, order):
    """rho of the `order`-th difference of y (y smoothed by the caller), by least squares on
    its histogram over rho in [0, 0.98]."""
    d = np.diff(y, n=order)
    spread = np.std(d)
    if not spread > 0:
        return math.nan
    d = (d - np.mean(d)) / spread
    bins = max(10, min(40, int(math.sqrt(len(d)))))
    density, edges = np.histogram(d, bins=bins, range=(-3, 3), density=True)
    centres = (edges[:-1] + edges[1:]) / 2
    rhos = np.linspace(0, 0.98, 50)
    errors = [np.sum((sine_noise_density(centres, rho) - density) ** 2) for rho in rhos]
    return float(rhos[int(np.argmin(errors))])
