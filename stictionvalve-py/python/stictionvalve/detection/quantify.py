"""How sticky: S and J of the cycling window by a Hammerstein prediction-error fit.

The valve (the revised model, `simulate`) maps OP to MV for a trial (S, J); the process is
fitted to PV as a simulation from MV, not a one-step prediction (measurement noise then does
not enter the regressors): for each pole a = exp(-ts / tau) on a grid of time constants (or
a = 1, integrating) and each dead time d, x = the MV filtered by 1 / (1 - a q^-1) and delayed
by d, and PV = K x + c + v, where the residual v is given an AR(1) noise model (a slowly drifting
load): v_k = rho v_k-1 + e_k, rho from v's lag-1 autocorrelation (a two-step Box-Jenkins /
generalised least squares fit), and the loss is the variance of e. The process is physical by
construction: a stable pole in (0, 1) or the integrator, a dead time >= 0, the gain's sign as
the record gives it. The outer search is over S and J on a grid, then finer grids around the
best points (`search`); S, J >= 0 is |fd| <= fs."""

import math

import numpy as np
from scipy.signal import lfilter

from .. import search
from .._native import simulate as _simulate

TIME_CONSTANTS = (0.5, 1, 2, 4, 8, 16, 32, 64)  # in samples
INTEGRATING = math.inf


def _regressor(mv, pole, delay):
    x = lfilter([1.0], [1.0, -pole], mv - mv[0]) if pole < 1 else np.cumsum(mv - np.mean(mv))
    if delay:
        x = np.r_[np.zeros(delay), x[:-delay]]
    return x


def _line_fits(rows, y):
    """Per row x of `rows`: the least-squares y = K x + c, as (K, c, residuals)."""
    x_mean = rows.mean(axis=1, keepdims=True)
    y_mean = y.mean()
    dx = rows - x_mean
    var = np.einsum("ij,ij->i", dx, dx)
    gain = np.where(var > 0, dx @ (y - y_mean) / np.where(var > 0, var, 1.0), 0.0)
    residuals = (y - y_mean) - gain[:, None] * dx
    return gain, residuals


def noise_losses(rows, y):
    """Per row x: the loss of y = K x + c + v, v AR(1) (rho from the first fit's residuals;
    then K and c fitted again on the AR-filtered signals), and K."""
    _, residuals = _line_fits(rows, y)
    energy = np.einsum("ij,ij->i", residuals, residuals)
    lag = np.einsum("ij,ij->i", residuals[:, 1:], residuals[:, :-1])
    rho = np.clip(np.where(energy > 0, lag / np.where(energy > 0, energy, 1.0), 0.0), 0, 0.999)
    y_f = y[None, 1:] - rho[:, None] * y[None, :-1]
    x_f = rows[:, 1:] - rho[:, None] * rows[:, :-1]
    # c (1 - rho) is one more constant: centre both and fit the slope per row.
    x_c = x_f - x_f.mean(axis=1, keepdims=True)
    y_c = y_f - y_f.mean(axis=1, keepdims=True)
    var = np.einsum("ij,ij->i", x_c, x_c)
    gain = np.where(var > 0, np.einsum("ij,ij->i", x_c, y_c) / np.where(var > 0, var, 1.0), 0)
    e = y_c - gain[:, None] * x_c
    return np.einsum("ij,ij->i", e, e) / e.shape[1], gain


class ProcessFit:
    """The best process for each MV: poles and dead times searched, `best(mv)` the least
    (loss, gain, pole, dead time)."""

    def __init__(self, pv, max_delay, process):
        self.pv = pv
        self.max_delay = max_delay
        self.poles = ([1.0] if process == "integrating" else
                      [math.exp(-1.0 / tau) for tau in TIME_CONSTANTS])
        self.skip = max_delay + 1

    def best(self, mv):
        n, skip = len(mv), self.skip
        y = self.pv[skip:]
        found = None
        for pole in self.poles:
            base = _regressor(mv, pole, 0)
            rows = np.array([base[skip - d:n - d] for d in range(self.max_delay + 1)])
            losses, gains = noise_losses(rows, y)
            d = int(np.argmin(losses))
            if found is None or losses[d] < found[0]:
                found = (float(losses[d]), float(gains[d]), pole, d)
        return found


def fit(op, pv, ts, process="self-regulating", grid=13, zooms=4):
    """(S, J, loss, linear loss) of the window."""
    op = np.ascontiguousarray(op, dtype=float)
    pv = np.ascontiguousarray(pv, dtype=float)
    max_delay = max(1, min(10, len(op) // 20))
    processes = ProcessFit(pv, max_delay, process)
    span = float(np.ptp(op))

    def loss(s, j):
        mv, _ = _simulate(op, (s + j) / 2, (s - j) / 2, "revised", 1.0)
        return processes.best(mv)[0]

    values = search.axis(min(span, 50.0), grid)
    losses = search.grid(loss, values, values)
    found = [search.zoom(loss, start, step, zooms, points=7, half_width=2.0)[0]
             for start, step in search.grid_starts(losses, values, 3, span)]
    s, j, best = min(found, key=lambda point: point[2])
    linear = processes.best(op)[0]
    return float(s), float(j), float(best), float(linear)


def friction(op, pv, ts, process, period):
    """(S, J) in % of travel, or (nan, nan) when the fit cannot be made."""
    if len(op) < 50 or np.ptp(op) == 0:
        return math.nan, math.nan
    s, j, _, _ = fit(op, pv, ts, process)
    return s, j
