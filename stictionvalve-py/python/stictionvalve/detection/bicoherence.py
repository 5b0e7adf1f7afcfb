"""Higher-order statistics and the PV-OP ellipse (M. A. A. S. Choudhury, S. L. Shah and
N. F. Thornhill, "Diagnosis of poor control-loop performance using higher-order statistics",
Automatica 40 (2004) 1719-1728; M. A. A. S. Choudhury, S. L. Shah, N. F. Thornhill and
D. S. Shook, "Automatic detection and quantification of stiction in control valves", Control
Engineering Practice 14 (2006) 1395-1412).

The squared bicoherence of PV (detrended) is estimated by the direct method (segments of
NFFT samples, half overlapping, Hann window). A linear loop driven by Gaussian noise has
bicoherence near zero everywhere; a limit cycle from a sticky valve couples the cycle's
harmonics in phase. NGI compares bic^2 with its 95 % level for a Gaussian signal
(chi^2_2 / 2K for K segments; see `indices` for the form used here): > 0 non-Gaussian.
NLI = max(bic^2) - (mean + 2 sd) of bic^2: > NLI_THRESHOLD non-linear (a peak above the rest:
the cycle's harmonics coupled). An oscillating loop whose bicoherence peaks (NLI >
NLI_THRESHOLD: the paper's 0.01 is for records of thousands of samples; a short record's
estimate scatters more) is read as non-linear, and so sticky.

Apparent stiction: an ellipse fitted (Fitzgibbon, Pilu and Fisher's direct least squares) to PV
against OP, both band-passed around the cycle; its chord along OP through its centre,
2 m n / sqrt(m^2 sin^2 a + n^2 cos^2 a) for semi-axes m, n and tilt a, is S in OP's units.
"""

import math

import numpy as np

NFFT = 32
PERIOD_SAMPLES = 10  # the cycle's period after decimation
NLI_THRESHOLD = 0.1
CHI2_2_95 = 5.991464547107979
REFERENCE = "Choudhury, Shah, Thornhill, Automatica 40 (2004) 1719-1728"
REFERENCE_ELLIPSE = "Choudhury, Shah, Thornhill, Shook, Control Eng. Practice 14 (2006) 1395"


def decimated(x, period):
    """x low-passed (below 4.5 times the cycle's frequency) and thinned so the cycle spans
    about PERIOD_SAMPLES samples, as Choudhury et al. decimate: the bispectrum then resolves
    the cycle and its harmonics within one FFT segment."""
    factor = max(1, int(period // PERIOD_SAMPLES))
    if factor == 1:
        return x - np.mean(x)
    spectrum = np.fft.rfft(x - np.mean(x))
    frequency = np.fft.rfftfreq(len(x))
    spectrum[frequency > min(0.5 / factor, 4.5 / period)] = 0
    return np.fft.irfft(spectrum, len(x))[::factor]


def squared_bicoherence(x, nfft=NFFT):
    """(bic^2 over the principal domain as a flat array, K segments)."""
    x = np.asarray(x, dtype=float) - np.mean(x)
    step = nfft // 2
    starts = range(0, len(x) - nfft + 1, step)
    window = np.hanning(nfft)
    segments = np.array([(x[s:s + nfft] - np.mean(x[s:s + nfft])) * window for s in starts])
    spectra = np.fft.fft(segments, axis=1)
    half = nfft // 2
    f1, f2 = np.meshgrid(np.arange(1, half), np.arange(1, half), indexing="ij")
    inside = (f2 <= f1) & (f1 + f2 < half)
    f1, f2 = f1[inside], f2[inside]
    x1, x2, x12 = spectra[:, f1], spectra[:, f2], spectra[:, f1 + f2]
    triple = np.mean(x1 * x2 * np.conj(x12), axis=0)
    denominator = np.mean(np.abs(x1 * x2) ** 2, axis=0) * np.mean(np.abs(x12) ** 2, axis=0)
    bic2 = np.abs(triple) ** 2 / np.maximum(denominator, 1e-300)
    return bic2, len(segments)


def indices(x, nfft=NFFT):
    """(NGI, NLI) of the signal x, or (nan, nan) when it is too short for four segments.

    NGI here is the share of bic^2 values above the Gaussian 95 % level, less the 5 % that
    chance puts there and two standard errors of that share: > 0, more points are coupled
    than a Gaussian signal would show. (Choudhury et al. average the significant values; on a
    751-sample record, a handful of segments, that average was above the level for noise too.)
    NLI is the peak above the rest: max(bic^2) - (mean + 2 sd)."""
    if len(x) < 2.5 * nfft:
        return math.nan, math.nan
    bic2, segments = squared_bicoherence(x, nfft)
    critical = CHI2_2_95 / (2 * segments)
    share = float(np.mean(bic2 > critical))
    ngi = share - 0.05 - 2 * math.sqrt(0.05 * 0.95 / len(bic2))
    nli = float(np.max(bic2) - (np.mean(bic2) + 2 * np.std(bic2)))
    return ngi, max(nli, 0.0)


def fit_ellipse(x, y):
    """(centre, semi-axes, axes as columns, (mean x, mean y, sd x, sd y)) of the direct
    least-squares ellipse through the points, in the coordinates scaled by their means and
    standard deviations, or None when they lie on no ellipse. Halir and Flusser's form of the
    fit (1998), which stays regular when the points lie exactly on an ellipse."""
    mx, my = np.mean(x), np.mean(y)
    sx, sy = np.std(x), np.std(y)
    if not (sx > 0 and sy > 0):
        return None
    u, v = (x - mx) / sx, (y - my) / sy
    quadratic = np.column_stack((u * u, u * v, v * v))
    linear = np.column_stack((u, v, np.ones_like(u)))
    s1, s2, s3 = quadratic.T @ quadratic, quadratic.T @ linear, linear.T @ linear
    try:
        t = -np.linalg.solve(s3, s2.T)
        m = s1 + s2 @ t
        reduced = np.vstack((m[2] / 2, -m[1], m[0] / 2))
        _, vectors = np.linalg.eig(reduced)
    except np.linalg.LinAlgError:
        return None
    vectors = np.real(vectors)
    for i in range(3):
        a, b, c = vectors[:, i]
        if 4 * a * c - b * b <= 0:
            continue
        d, e, f = t @ vectors[:, i]
        # Centre and axes of a u^2 + b uv + c v^2 + d u + e v + f = 0.
        matrix = np.array([[a, b / 2], [b / 2, c]])
        centre = np.linalg.solve(2 * matrix, [-d, -e])
        value = f + 0.5 * (d * centre[0] + e * centre[1])
        eigenvalues, axes = np.linalg.eigh(matrix)
        if value > 0:  # the same conic times -1
            eigenvalues, value = -eigenvalues, -value
        if not (np.all(eigenvalues > 0) and value < 0):
            continue
        semi = np.sqrt(-value / eigenvalues)
        return (centre, semi, axes, (mx, my, sx, sy))
    return None


def apparent_stiction(op, pv):
    """The ellipse's chord along OP through its centre (OP's units), or nan."""
    found = fit_ellipse(op, pv)
    if found is None:
        return math.nan
    _, semi, axes, (_, _, sx, sy) = found
    # Back in the record's units: the ellipse in (u, v) is scaled by sx, sy. The chord along u
    # through the centre of (p / m)^2 + (q / n)^2 = 1 with axes as columns of `axes`.
    direction = np.array([1.0, 0.0])
    p, q = axes.T @ direction
    half = 1.0 / math.sqrt((p / semi[0]) ** 2 + (q / semi[1]) ** 2)
    return float(2 * half * sx)
