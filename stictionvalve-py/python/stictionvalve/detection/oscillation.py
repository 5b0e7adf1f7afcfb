"""Whether the loop oscillates, and where: the methods of `detect` all read a limit cycle.

The test is that of the dataset labels (`stictionvalve.dataset.labels`: regular zero crossings
of the autocorrelation, Thornhill, Huang and Zhang, J. Process Control 2003), read on a short
record: the crossings over the first two thirds of the lags (not half), and three period
estimates (not four), so that a 751-sample record holds a cycle of up to about 160 samples; the
autocorrelation one period on must still be PERIOD_CORRELATION. A record longer
than WINDOW samples is read in windows (half overlapping) and the most regular one that
oscillates is analysed: a long historian record oscillates only some of the time.
"""

from dataclasses import dataclass
import math

import numpy as np

from ..dataset.labels import PERIOD_CORRELATION, REGULARITY, oscillates, period_estimate

WINDOW = 1500
REFERENCE = "Thornhill, Huang, Zhang, J. Process Control 13 (2003) 91-100"
MIN_PERIODS = 3
LAG_SHARE = 2 / 3


@dataclass(frozen=True)
class Oscillation:
    oscillates: bool
    start: int  # the analysed window, samples
    stop: int
    period: float  # samples (nan without three period estimates)
    regularity: float
    correlation: float


def detrended(values):
    k = np.arange(len(values))
    slope, intercept = np.polyfit(k, values, 1)
    return values - (slope * k + intercept)


def _read(y, start, stop):
    found = period_estimate(detrended(y[start:stop]), LAG_SHARE, MIN_PERIODS)
    if found is None:
        return Oscillation(False, start, stop, math.nan, math.nan, math.nan)
    _, period, regularity, correlation = found
    # The period is kept for a cycle that misses the test: a sticky loop under a strong load
    # cycles irregularly, and the methods still read its shape.
    return Oscillation(oscillates(regularity, correlation), start, stop, period, regularity,
                       correlation)


def find(y):
    """The Oscillation of the signal y (PV), periods in samples."""
    n = len(y)
    whole = _read(y, 0, n)
    if n <= WINDOW:
        return whole
    windows = [whole] + [_read(y, start, start + WINDOW)
                         for start in range(0, n - WINDOW + 1, WINDOW // 2)]
    oscillating = [w for w in windows if w.oscillates]
    if not oscillating:
        return whole
    return max(oscillating, key=lambda w: (min(w.regularity, 10.0), w.correlation))


def smoothed(values, period, share=1.0):
    """A centred moving average over a tenth of the period (measurement noise off, the cycle's
    shape kept: a sine loses 1.6 %), or `share` of that width."""
    width = max(1, int(round(share * period / 10)))
    if width == 1:
        return values.astype(float)
    kernel = np.full(width, 1.0 / width)
    padded = np.pad(values, (width // 2, width - 1 - width // 2), mode="edge")
    return np.convolve(padded, kernel, mode="valid")


def band_passed(values, period, low=0.5, high=2.5):
    """values kept only between `low` and `high` times the oscillation's frequency (a zero-phase
    filter in the frequency domain, mean removed): the ellipse of Choudhury et al. is fitted to
    signals filtered so."""
    spectrum = np.fft.rfft(values - np.mean(values))
    frequency = np.fft.rfftfreq(len(values))
    f0 = 1.0 / period if period > 0 and math.isfinite(period) else 0.0
    spectrum[(frequency < low * f0) | (frequency > high * f0)] = 0
    return np.fft.irfft(spectrum, len(values))
