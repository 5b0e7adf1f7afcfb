"""fs and fd from an OP-MV record: least squares on MV over the valve's own models.

The loss is the mean squared difference between the record's MV and the model's answer to the
record's OP (`simulate`, the FMU's models). It is searched on a grid over S = fs + fd and
J = fs - fd (both >= 0, which is |fd| <= fs), then on finer grids around the best point, then
polished by Nelder-Mead: the loss is piecewise flat in fs (a break-away happens at one sample or
the next), so a purely local method started anywhere stalls; the grid finds the basin first.
"""

from dataclasses import dataclass, field
from functools import partial

import numpy as np

from .extras import require

require("fit", "stictionvalve.fit_valve", ("scipy",))
from scipy.optimize import minimize  # noqa: E402

from . import search
from ._native import simulate as _simulate
from .search import checked_record

# How closely `ValveFit.determined` asks the record to pin fs down, % of travel.
DETERMINED_TO = 0.5
# Below this MV range the record holds no break-away: fs cannot be found, only bounded.
MIN_MV_RANGE = 1.0
MIN_SAMPLES = 10


class FrictionBands:
    """S and J of anything with fs and fd."""

    @property
    def S(self):  # noqa: N802 (the literature's name)
        return self.fs + self.fd

    @property
    def J(self):  # noqa: N802
        return self.fs - self.fd


@dataclass
class ValveFit(FrictionBands):
    """The estimate and what it was found on."""

    model: str
    fs: float
    fd: float
    loss: float
    # Whether the record pins fs down to DETERMINED_TO: moved that far either way (fd set
    # anew), the fit gets worse than the noise allows.
    determined: bool
    s_grid: np.ndarray = field(repr=False)
    j_grid: np.ndarray = field(repr=False)
    loss_grid: np.ndarray = field(repr=False)


def _record(op, mv):
    op, mv = checked_record(op, mv, "mv", MIN_SAMPLES)
    if np.ptp(mv) < MIN_MV_RANGE:
        raise ValueError(f"MV moves {np.ptp(mv):.3g} % of travel (less than {MIN_MV_RANGE} %): "
                         "the record holds no break-away, so fs cannot be found, only bounded")
    return op, mv


def _loss(op, mv, model, s, j):
    fs, fd = (s + j) / 2, (s - j) / 2
    simulated, _ = _simulate(op, fs, fd, model, 1.0)
    return float(np.mean((simulated - mv) ** 2))


def _seed(op, mv):
    """S and J read off the record, to start a refinement from: while the stem moves MV lags
    OP by fd (so fd is the median signed lag over moving samples), and a break-away in the
    direction the stem last went jumps by about J (the lower quartile of the break-away jumps,
    reversals jumping by about S). None when the record shows too few moves to read them."""
    step = np.diff(mv)
    noise = 1.4826 * np.median(np.abs(step - np.median(step)))
    moving = np.abs(step) > max(5 * noise, 1e-9)
    if moving.sum() < 3:
        return None
    k = np.flatnonzero(moving) + 1
    fd = float(np.median(np.sign(step[k - 1]) * (op[k] - mv[k])))
    starts = k[~moving[np.maximum(k - 2, 0)]]
    if starts.size == 0:
        return None
    j = float(np.percentile(np.abs(mv[starts] - mv[starts - 1]), 25))
    return max(2 * fd + j, 0.0), max(j, 0.0)


def fit_valve(op, mv, model="revised", grid=61, candidates=6, zooms=8):
    """fs and fd of `model` that best explain MV for OP (sample k of MV answers OP k, the valve
    at rest at OP 0 when the record starts). Returns a ValveFit with the coarse loss grid over
    S and J (for a contour plot). Raises ValueError for a record that cannot tell fs: OP never
    moving, MV never breaking away, too short, not finite."""
    op, mv = _record(op, mv)
    span = float(np.ptp(op))
    loss = partial(_loss, op, mv, model)
    values = search.axis(span, grid)
    losses = search.grid(loss, values, values)
    starts = search.grid_starts(losses, values, candidates, span)
    # And the point the record's own lags and jumps suggest: the minimum can be a needle that
    # no grid point hits (an overshooting valve, J > S; He's model).
    seed = _seed(op, mv)
    if seed is not None:
        # A fine grid around the reading (0.02 % of travel across 0.8 % each way).
        s_values = np.clip(seed[0] + np.linspace(-0.8, 0.8, 81), 0.0, None)
        j_values = np.clip(seed[1] + np.linspace(-0.8, 0.8, 81), 0.0, None)
        fine = search.grid(loss, s_values, j_values)
        i, k = np.unravel_index(np.argmin(fine), fine.shape)
        at_seed = (s_values[i], j_values[k], fine[i, k])
        starts.append((at_seed, 0.004))
        # Close around it (the needle is often right there) and wider (the reading is rough).
        starts.append((at_seed, max(0.02 * max(seed), span / 1000)))
        starts.append((at_seed, max(0.2 * max(seed), span / 200)))
    best = None
    for start, step in starts:
        found, step = search.zoom(loss, start, step, zooms)
        if best is None or found[2] < best[2]:
            best, best_step = found, step
    polished = minimize(lambda x: loss(abs(x[0]), abs(x[1])),
                        x0=[best[0], best[1]], method="Nelder-Mead",
                        options={"xatol": 1e-5, "fatol": 1e-14, "initial_simplex": [
                            [best[0], best[1]], [best[0] + 5 * best_step, best[1]],
                            [best[0], best[1] + 5 * best_step]]})
    if polished.fun < best[2]:
        best = (abs(polished.x[0]), abs(polished.x[1]), float(polished.fun))
    s, j, loss = best
    fs, fd = (s + j) / 2, (s - j) / 2
    return ValveFit(model=model, fs=fs, fd=fd, loss=loss,
                    determined=_determined(op, mv, model, fs, fd, loss), s_grid=values,
                    j_grid=values, loss_grid=losses)


def _determined(op, mv, model, fs, fd, loss):
    """Whether fs moved by DETERMINED_TO either way, with the best fd for it, fits worse than
    the noise allows (a mean squared error above loss (1 + 6 / n): the 95 % level of a
    chi-square with two parameters). A record with one or two break-aways lets fs and fd trade
    along a valley and fails this."""
    threshold = loss * (1 + 6 / len(op))
    for shifted in (fs - DETERMINED_TO, fs + DETERMINED_TO):
        if shifted < 0:
            continue
        fds = np.clip(fd + np.linspace(-3 * DETERMINED_TO, 3 * DETERMINED_TO, 121),
                      -shifted, shifted)
        best = min(_loss(op, mv, model, shifted + d, shifted - d) for d in fds)
        if best <= threshold:
            return False
    return True


@dataclass
class ModelComparison:
    """Each model's best fit, and the groups of models the record cannot tell apart."""

    fits: dict
    indistinguishable: list

    def best(self):
        return min(self.fits.values(), key=lambda f: f.loss)


def compare_models(op, mv, models=None, tolerance=1e-9):
    """`fit_valve` with every model; models whose best losses agree to `tolerance` (relative)
    are reported together: on this record they give the same MV, so it cannot tell them apart."""
    from . import MODELS

    fits = {model: fit_valve(op, mv, model=model) for model in (models or MODELS)}
    groups = []
    for model, fit in sorted(fits.items(), key=lambda item: item[1].loss):
        for group in groups:
            reference = fits[group[0]].loss
            if abs(fit.loss - reference) <= tolerance * max(reference, 1e-300):
                group.append(model)
                break
        else:
            groups.append([model])
    return ModelComparison(fits=fits, indistinguishable=[g for g in groups if len(g) > 1])
