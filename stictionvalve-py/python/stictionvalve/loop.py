"""S and J from a closed-loop OP-PV record without MV: a Hammerstein fit. The valve model maps
OP to MV for a trial (S, J); a first-order-plus-dead-time process in discrete form is fitted by
linear least squares for each dead time d, in differences,
PV[k + 1] - PV[k] = a (PV[k] - PV[k - 1]) + b (MV[k - d] - MV[k - d - 1]), so that an offset
and a slowly drifting load (the usual disturbance of a flow or level loop) do not bias it:
fitted on levels, the drift's colour let a wrong J fit as well as the right one (J off by a
median 51 % on the study's loops, 2 % in differences). The loss of (S, J) is the smallest
residual over d. The outer search is a grid over S and J (J >= 0, S >= 0), then finer grids
around the best points.

What it cannot see: a loop that does not oscillate (J below the load noise) holds no
stick-slip pattern, so S and J are not in the record; the fit then reports a loss no better
than a linear valve's, and `oscillates` tells the two apart."""

from dataclasses import dataclass, field

import numpy as np

from .extras import require

require("fit", "stictionvalve.fit_loop", ("scipy",))

from . import search
from ._native import simulate as _simulate
from .fit import MIN_SAMPLES, FrictionBands


@dataclass
class LoopFit(FrictionBands):
    fs: float
    fd: float
    # The process: PV[k + 1] = a PV[k] + b MV[k - delay] (+ an offset the fit does not need),
    # MV in %, PV in the record's units; the gain is b / (1 - a).
    a: float
    b: float
    delay: int
    loss: float
    linear_loss: float
    s_grid: np.ndarray = field(repr=False)
    j_grid: np.ndarray = field(repr=False)
    loss_grid: np.ndarray = field(repr=False)

    @property
    def time_constant_samples(self):
        return -1.0 / np.log(self.a) if 0 < self.a < 1 else np.inf

    @property
    def oscillates(self):
        """Whether stiction explains PV clearly better than a linear valve (MV = OP)."""
        return self.loss < 0.8 * self.linear_loss


def _process_fit(mv, pv, max_delay):
    """(residual, a, b, d) of the best dead time, fitted in differences."""
    best = None
    d_pv, d_mv = np.diff(pv), np.diff(mv)
    y = d_pv[max_delay + 1:]
    for d in range(max_delay + 1):
        x = np.column_stack((d_pv[max_delay:-1], d_mv[max_delay - d:len(d_mv) - 1 - d]))
        coef, *_ = np.linalg.lstsq(x, y, rcond=None)
        residual = float(np.mean((x @ coef - y) ** 2))
        if best is None or residual < best[0]:
            best = (residual, *coef, d)
    return best


def _loss(op, pv, s, j, max_delay, model):
    mv, _ = _simulate(op, (s + j) / 2, (s - j) / 2, model, 1.0)
    return _process_fit(mv, pv, max_delay)


def fit_loop(op, pv, ts, model="revised", max_delay_seconds=None, grid=25, zooms=5):
    """S, J and the FOPDT process of a closed loop from OP and PV sampled every `ts` s."""
    if not (np.isfinite(ts) and ts > 0):
        raise ValueError(f"ts = {ts} must be a finite number > 0")
    op, pv = search.checked_record(op, pv, "pv", 10 * MIN_SAMPLES)
    max_delay = int(round((max_delay_seconds or 20 * ts) / ts))
    max_delay = max(1, min(max_delay, len(op) // 10))
    span = float(np.ptp(op))

    def loss(s, j):
        return _loss(op, pv, s, j, max_delay, model)[0]

    values = search.axis(span, grid)
    losses = search.grid(loss, values, values)
    found = [search.zoom(loss, start, step, zooms, points=9, half_width=2.0)[0]
             for start, step in search.grid_starts(losses, values, 4, span)]
    s, j, _ = min(found, key=lambda point: point[2])
    residual, a, b, d = _loss(op, pv, s, j, max_delay, model)
    linear = _process_fit(op, pv, max_delay)[0]
    return LoopFit(fs=(s + j) / 2, fd=(s - j) / 2, a=a, b=b, delay=d, loss=residual,
                   linear_loss=linear, s_grid=values, j_grid=values, loss_grid=losses)
