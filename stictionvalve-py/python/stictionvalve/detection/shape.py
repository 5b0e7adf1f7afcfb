"""Curve fitting of triangles against sines (Q. P. He, J. Wang, M. Pottmann and S. J. Qin, "A
curve fitting method for detecting valve stiction in oscillating control loops", Ind. Eng.
Chem. Res. 46 (2007) 4549-4560).

A sticky valve in a self-regulating loop makes OP triangular (the integral action ramps it
while the valve is stuck) and, in an integrating loop, PV; an oscillation from outside or from
tuning is closer to a sine. Each half cycle of the signal (between zero crossings of its
smoothed, mean-free form) is fitted by least squares with a half sine (free frequency and
phase, amplitude and offset) and with a triangle (free apex time, free apex and end values);
the stiction index is SI = MSE_sine / (MSE_sine + MSE_triangle), summed over the half cycles:
> 0.6 stiction, < 0.4 none, between undetermined (the paper's bands).
"""

import math

import numpy as np

STICTION_ABOVE = 0.6
NONE_BELOW = 0.4
APEXES = 24  # trial apex times of a half cycle
REFERENCE = "He, Wang, Pottmann, Qin, Ind. Eng. Chem. Res. 46 (2007) 4549-4560"


def half_cycles(y, min_length=5):
    """(start, stop) of the spans between consecutive zero crossings of y, of `min_length`
    samples or more: the triangle and the half sine have four free figures each, so on four
    samples both pass through every point and SI says nothing."""
    sign = np.signbit(y)
    at = np.flatnonzero(sign[1:] != sign[:-1]) + 1
    return [(int(a), int(b)) for a, b in zip(at[:-1], at[1:]) if b - a >= min_length]


def _least_squares(design, values):
    coefficients, *_ = np.linalg.lstsq(design, values, rcond=None)
    return float(np.mean((design @ coefficients - values) ** 2))


def sine_error(values):
    """The best half sine's mean squared error (frequency 0.6-1.6 times a half cycle's)."""
    t = np.arange(len(values), dtype=float)
    best = math.inf
    for scale in np.linspace(0.6, 1.6, 21):
        omega = scale * math.pi / len(values)
        design = np.column_stack((np.sin(omega * t), np.cos(omega * t), np.ones_like(t)))
        best = min(best, _least_squares(design, values))
    return best


def triangle_error(values):
    """The best triangle's mean squared error: continuous, piecewise linear, one apex, the apex
    anywhere between the second and the last but one sample: on a cycle of 8 samples the
    apex lies between two of them, and a triangle held to apexes on samples lost to the sine
    (whose frequency and phase are free): SI 0.18 for a sticky valve's OP read every 8 s."""
    n = len(values)
    t = np.arange(n, dtype=float)
    best = math.inf
    for apex in np.linspace(1, n - 2, APEXES):
        rising = np.clip(t / apex, 0, 1) * (t <= apex)
        falling = np.clip((n - 1 - t) / (n - 1 - apex), 0, 1) * (t > apex)
        hat = rising + falling
        design = np.column_stack((hat, np.where(t <= apex, 1 - rising, 0.0),
                                  np.where(t > apex, 1 - falling, 0.0)))
        best = min(best, _least_squares(design, values))
    return best


def stiction_index(signal, reference):
    """SI of `signal` over the half cycles of `reference` (both smoothed, mean-free), or nan
    without two half cycles."""
    spans = half_cycles(reference)
    if len(spans) < 2:
        return math.nan
    sine = triangle = 0.0
    for start, stop in spans:
        values = signal[start:stop]
        sine += sine_error(values)
        triangle += triangle_error(values)
    total = sine + triangle
    return float(sine / total) if total > 0 else math.nan
