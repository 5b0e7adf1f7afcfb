"""How sticky: S and J by a Hammerstein output-error fit near the PV-OP ellipse's S.

The apparent stiction of Choudhury et al. (2006), the width along OP of the ellipse fitted to
PV against OP, both band-passed around the cycle (`bicoherence.apparent_stiction`), sets where
S is looked for: 0.5-2 times it. Within that, S and J are the least loss of a Hammerstein fit on
a grid (J over 0-1.5 S): the revised model (`simulate`) maps OP to MV for a trial (S, J); the process
is fitted to PV as a simulation from MV, not as a one-step prediction, so measurement noise
does not enter the regressors: for each pole a = exp(-1 / tau) on a grid of time constants (or
a = 1, integrating) and each dead time d, x = MV filtered by 1 / (1 - a q^-1) and delayed by d,
and PV = K x + c by least squares. The process is physical by construction (a stable pole in
(0, 1) or the integrator, a dead time >= 0, the gain's sign as the record gives it). The loss
is the least mean squared residual over poles and dead times.

Measured on the detector benchmark's 13 sticky records called sticky
(`python/bench/detect_benchmark.py`, seed 2026): S comes back with a median relative error of
0.21 and J of 0.30 (0.54 before the regressor was made causal: with MV[k] in it, PV[k] was
partly fitted by the controller's answer to it). Tried and worse here: fit_loop's
prediction-error fit with its two noise models (S 0.14, J 0.65: on these short, slowly sampled
records the noise model absorbs slip jumps that a valve at the record's rate mistimes, and J
collapses to 0 on four of the 13), two-dimensional Hammerstein fits over S and J (S 0.42-0.83,
J 0.45-0.91). Short of the issue's targets (0.10, 0.25): the benchmark's valves follow five
published models sampled at 1 s while the record is read at 1-60 s, and at 5-10 s a valve
simulated on the record's OP misses the slips that OP's noise between two samples set off, so
the fit prefers a smaller S (record 217: S 1.83, the true valve on the recorded OP never slips
where the real one did).
"""

import math

import numpy as np
from scipy.signal import lfilter

from .._native import simulate as _simulate
from . import bicoherence, oscillation

TIME_CONSTANTS = (0.5, 1, 2, 4, 8, 16, 32, 64)  # in samples
MAX_DELAY = 10  # samples
S_POINTS = 11
J_POINTS = 16


def _regressor(mv, pole):
    if pole < 1:
        return lfilter([1.0], [1.0, -pole], mv - mv[0])
    return np.cumsum(mv - np.mean(mv))


def output_error_losses(rows, y):
    """Per row x of `rows`: the mean squared residual of the least-squares y = K x + c."""
    dx = rows - rows.mean(axis=1, keepdims=True)
    dy = y - y.mean()
    var = np.einsum("ij,ij->i", dx, dx)
    gain = np.where(var > 0, dx @ dy / np.where(var > 0, var, 1.0), 0.0)
    residuals = dy - gain[:, None] * dx
    return np.einsum("ij,ij->i", residuals, residuals) / len(y)


class ProcessFit:
    """The best process for each MV over poles and dead times: `loss(mv)`."""

    def __init__(self, pv, process):
        self.pv = np.asarray(pv, dtype=float)
        self.max_delay = max(1, min(MAX_DELAY, len(pv) // 20))
        self.poles = ([1.0] if process == "integrating" else
                      [math.exp(-1.0 / tau) for tau in TIME_CONSTANTS])

    def loss(self, mv):
        n, skip = len(mv), self.max_delay + 1
        y = self.pv[skip:]
        best = math.inf
        for pole in self.poles:
            base = _regressor(mv, pole)
            # PV[k] answers MV up to k - 1 - d (MV[k] already answers PV[k] through the
            # controller: a regressor holding it fits the feedback).
            rows = np.array([base[skip - 1 - d:n - 1 - d] for d in range(self.max_delay + 1)])
            best = min(best, float(np.min(output_error_losses(rows, y))))
        return best


def refine(op, pv, s_apparent, process):
    """(S, J) of the least loss on a grid of S over 0.5-2 times the apparent stiction and of J
    over 0-1.5 S."""
    processes = ProcessFit(pv, process)
    op = np.ascontiguousarray(op, dtype=float)
    best = (math.inf, math.nan, math.nan)
    for s in s_apparent * np.geomspace(0.5, 2.0, S_POINTS):
        for j in np.linspace(0.0, 1.5 * s, J_POINTS):
            mv, _ = _simulate(op, (s + j) / 2, (s - j) / 2, "revised", 1.0)
            best = min(best, (processes.loss(mv), float(s), float(j)))
    return best[1], best[2]


def friction(op, pv, process, period):
    """(S, J) in % of travel of the window (op in %, pv, the cycle's period in samples), or
    (nan, nan) when no ellipse fits."""
    s = bicoherence.apparent_stiction(oscillation.band_passed(op, period),
                                      oscillation.band_passed(pv, period))
    if not (math.isfinite(s) and s > 0):
        return math.nan, math.nan
    return refine(op, pv, s, process)
