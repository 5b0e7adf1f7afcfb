"""S and J from a closed-loop OP-PV record without MV: a Hammerstein prediction-error fit.

The valve model maps OP to MV for a trial (S, J); the process and its noise are a Box-Jenkins
model fitted for each trial (Ljung, System Identification, 2nd ed., 1999, section 4.2):

    PV[k] = b / (1 - a q^-1) MV[k - 1 - d] + (1 + c q^-1) / (1 - q^-1) e[k]

The process is physical by construction: the pole a on a grid of time constants in [0, 1) for
a self-regulating process, a = 1 for an integrating one (`process`; None takes the better of
the two), a dead time d >= 0 samples, and the gain's sign fixed for the whole search (by the
controller's action in the record, `controller_gain_sign`, or given: `gain_sign`). The noise
model is integrated: an offset and a slowly drifting load (the usual disturbance of a flow or
level loop) cannot bias the fit; its moving-average term c, searched from 0 (a load entering
as an equation error, a random walk in PV) towards -1 (white measurement noise on PV), lets
measurement noise be what it is. For each (a, c) the prediction error H^-1 (PV - G MV) is
linear in b, so b is least squares; the loss is the mean squared prediction error. S and J are
searched within OP's range (a larger S never breaks away in this record): a grid over S and J
(both >= 0), then finer grids around the best points.

Two things made the difference, measured on 24 loops of the sweep's distribution (revised
valve, first-order process, load and white measurement noise; python/fit_report.py): the
regressor holds MV up to k - 1 only (MV[k] already answers PV[k] through the controller, so a
regressor holding it fits the feedback), and the noise model (the equation error in
differences before issue 22 took the measurement noise for the process: the pole came out
below 0 in 11 of 24 loops and J a median 86 % low on the oscillating ones; now 0 and 4 %).

What it cannot see: a loop that does not oscillate (J below the load noise) holds no stick-slip
pattern, so S and J are not in the record; the fit then reports a loss no better than a linear
valve's (`oscillates` False), and `determined` says whether the record pins S down."""

from dataclasses import dataclass, field
import math

import numpy as np

from .extras import require

require("fit", "stictionvalve.fit_loop", ("scipy",))

from scipy.signal import lfilter  # noqa: E402

from . import checked_process, search
from ._native import simulate as _simulate
from .fit import MIN_SAMPLES, FrictionBands

# The self-regulating process's time constants searched, in samples (a factor 2.4 apart).
TIME_CONSTANTS = tuple(float(tau) for tau in np.geomspace(0.5, 512.0, 9))
# The noise model's moving-average terms searched: 0 a load entering as an equation error (a
# random walk in PV), towards -1 white measurement noise on PV.
MA_TERMS = (0.0, -0.5, -0.8, -0.95)
# The two noise models, H: "through the process", (1 + c q^-1) / ((1 - a q^-1) (1 - q^-1)), a
# load entering at the valve or inside the process (an ARMAX model in differences); and
# "integrated", (1 + c q^-1) / (1 - q^-1), a load at PV or white measurement noise (c near -1).
NOISE_MODELS = ("through the process", "integrated")
# The 99.9 % point of a chi-square with two degrees of freedom (S and J): `oscillates`.
LIKELIHOOD_RATIO = 13.8
J_SCAN = 61  # points of the final scan of J at the S found
# `determined`: S moved this far (relative) either way, J chosen anew, must fit worse than the
# noise allows.
DETERMINED_WITHIN = 0.25


@dataclass
class LoopFit(FrictionBands):
    fs: float
    fd: float
    # The process: PV[k + 1] = a PV[k] + b MV[k - delay] (+ an offset the fit does not need),
    # MV in %, PV in the record's units; the gain is b / (1 - a) (a = 1: integrating, b per
    # sample).
    a: float
    b: float
    delay: int
    loss: float  # mean squared one-step prediction error of dPV
    linear_loss: float  # the same with a linear valve (MV = OP)
    s_grid: np.ndarray = field(repr=False)
    j_grid: np.ndarray = field(repr=False)
    loss_grid: np.ndarray = field(repr=False)
    c: float = 0.0  # the noise model's moving-average term
    noise: str = "through the process"  # which of NOISE_MODELS fitted best
    process: str = "self-regulating"
    # Whether S moved by DETERMINED_WITHIN either way (J chosen anew) fits worse than the noise
    # allows (a loss above loss (1 + 6 / n): the 95 % level of a chi-square with two
    # parameters).
    determined: bool = False
    samples: int = 0  # the prediction errors the losses average

    @property
    def time_constant_samples(self):
        return -1.0 / np.log(self.a) if 0 < self.a < 1 else np.inf

    @property
    def gain(self):
        """PV units per % of MV (per sample for an integrating process)."""
        return self.b / (1 - self.a) if self.a < 1 else self.b

    @property
    def oscillates(self):
        """Whether stiction explains PV better than a linear valve (MV = OP) beyond chance: a
        likelihood-ratio test of the two more parameters at the 0.1 % level,
        n ln(linear_loss / loss) > LIKELIHOOD_RATIO. Measured on plain-Python loops: a linear
        valve's record gives 0 to 9, a sticky valve's that cycles 9 to 6,600."""
        if not (self.loss > 0 and self.samples > 0):
            return self.loss < self.linear_loss
        return self.samples * math.log(self.linear_loss / self.loss) > LIKELIHOOD_RATIO


@dataclass(frozen=True)
class _Process:
    loss: float
    a: float
    b: float
    c: float
    delay: int
    noise: str  # NOISE_MODELS


def _whiten(c, signal):
    """H^-1's common part: (1 - q^-1) / (1 + c q^-1)."""
    return lfilter([1.0, -1.0], [1.0, c], signal)


class _ProcessFit:
    """The best physical process and noise model for each MV: `fit(mv)`, searched over the
    poles (or the integrator), the noise models and their moving-average terms and the dead
    times, the gain by least squares for each (its sign held to `gain_sign`). All candidates are
    fitted at once, as rows of one array: the record is short, so numpy's cost a call, not a
    sample, is what counts."""

    def __init__(self, pv, max_delay, process, gain_sign):
        self.max_delay = max_delay
        poles = [math.exp(-1.0 / tau) for tau in TIME_CONSTANTS]
        self.poles = poles = {"self-regulating": poles, "integrating": [1.0],
                              None: [*poles, 1.0]}[process]
        self.gain_sign = gain_sign
        pv = np.asarray(pv, dtype=float)
        skip = max_delay + 2
        # (noise model, pole, c) of each row, and H^-1 PV, the regressand of every trial MV.
        self.candidates = ([(NOISE_MODELS[0], pole, c) for c in MA_TERMS for pole in poles]
                           + [(NOISE_MODELS[1], pole, c) for pole in poles for c in MA_TERMS])
        self.targets = np.array([
            _whiten(c, lfilter([1.0, -pole], [1.0], pv) if noise == NOISE_MODELS[0] else pv)
            [skip:] for noise, pole, c in self.candidates])
        self.target_squares = np.einsum("ij,ij->i", self.targets, self.targets)

    def _regressors(self, mv):
        """H^-1 G MV / b of each candidate: through the process (1 - q^-1) / (1 + c q^-1) MV,
        integrated the same filtered by 1 / (1 - a q^-1) (the filters commute)."""
        whitened = np.array([_whiten(c, mv) for c in MA_TERMS])
        integrated = {pole: lfilter([1.0], [1.0, -pole], whitened, axis=1)
                      for pole in self.poles}
        column = {c: i for i, c in enumerate(MA_TERMS)}
        return np.array([whitened[column[c]] if noise == NOISE_MODELS[0] else
                         integrated[pole][column[c]] for noise, pole, c in self.candidates])

    def fit(self, mv):
        """PV[k] answers MV up to k - 1 - d: MV[k] itself already answers PV[k] through the
        controller, so a regressor holding it would fit the feedback, not the process."""
        regressors = self._regressors(mv - mv[0])
        y, skip = self.targets, self.max_delay + 2
        length = y.shape[1]
        first = skip - 1 - np.arange(self.max_delay + 1)  # of the regressor, for each d
        xy = np.stack([np.einsum("ij,ij->i", regressors[:, f:f + length], y) for f in first],
                      axis=1)
        squares = np.concatenate((np.zeros((len(y), 1)),
                                  np.cumsum(regressors * regressors, axis=1)), axis=1)
        xx = squares[:, first + length] - squares[:, first]
        b = np.where(xx > 0, xy / np.where(xx > 0, xx, 1.0), 0.0)
        if self.gain_sign:
            b = np.where(np.sign(b) == np.sign(self.gain_sign), b, 0.0)
        losses = (self.target_squares[:, None] - 2 * b * xy + b * b * xx) / length
        row, d = np.unravel_index(int(np.argmin(losses)), losses.shape)
        noise, pole, c = self.candidates[row]
        return _Process(float(losses[row, d]), pole, float(b[row, d]), c, int(d), noise)


def controller_gain_sign(op, pv, least_correlation=0.0):
    """The process gain's sign as the controller's own action shows it: feedback moves OP
    against PV within a sample when the gain is positive (a reverse-acting controller), with PV
    when it is negative. A fit of PV on past OP cannot tell it: in a closed loop past OP also
    answers past PV. Measured: right on 90 of 90 plain-Python loops (self-regulating,
    integrating, with and without measurement noise) and 59 of 60 of the sweep's loops (the
    other: a correlation of 0.03). None where `feedback_correlation` is smaller in size than
    `least_correlation` (the action too unclear to tell)."""
    correlation = feedback_correlation(op, pv)
    if abs(correlation) < least_correlation:
        return None
    return -1.0 if correlation > 0 else 1.0


def feedback_correlation(op, pv):
    """The correlation of OP's and PV's moves from one sample to the next: negative where the
    controller moves OP against PV (a positive process gain), positive where with it, 0 where
    either never moves."""
    d_op, d_pv = np.diff(op), np.diff(pv)
    moving = np.std(d_op) * np.std(d_pv)
    return float(np.mean((d_op - d_op.mean()) * (d_pv - d_pv.mean()))) / moving \
        if moving > 0 else 0.0


def fit_loop(op, pv, ts, model="revised", max_delay_seconds=None, grid=25, zooms=5, *,
             process=None, gain_sign=None):
    """S, J and the process of a closed loop from OP and PV sampled every `ts` s. `process`:
    "self-regulating", "integrating" or None (the better fit of the two); `gain_sign`: +1 when
    opening the valve raises PV, -1 when it lowers it, None to take it from the record."""
    if not (np.isfinite(ts) and ts > 0):
        raise ValueError(f"ts = {ts} must be a finite number > 0")
    checked_process(process)
    op, pv = search.checked_record(op, pv, "pv", 10 * MIN_SAMPLES)
    max_delay = int(round((max_delay_seconds or 20 * ts) / ts))
    max_delay = max(1, min(max_delay, len(op) // 10))
    if gain_sign is None:
        gain_sign = controller_gain_sign(op, pv)
    processes = _ProcessFit(pv, max_delay, process, gain_sign)
    span = float(np.ptp(op))

    def fitted(s, j):
        mv, _ = _simulate(op, (s + j) / 2, (s - j) / 2, model, 1.0)
        return processes.fit(mv)

    def loss(s, j):
        return fitted(s, j).loss

    values = search.axis(span, grid)
    losses = search.grid(loss, values, values)
    found = [search.zoom(loss, start, step, zooms, points=7, half_width=2.0)[0]
             for start, step in search.grid_starts(losses, values, 4, span)]
    best_point = min(found, key=lambda point: point[2])
    # S is pinned by the slips' timing, J can sit in a needle that the grids step over (a slip
    # jump a little off mistimes the next slip): scan J finely at the S found, then refine.
    s = best_point[0]
    j_values = np.linspace(0.0, max(1.5 * s, 1.2 * best_point[1]), J_SCAN)
    scanned = [loss(s, j) for j in j_values]
    if min(scanned) < best_point[2]:
        at = int(np.argmin(scanned))
        start = (s, j_values[at], scanned[at])
        best_point = search.zoom(loss, start, j_values[1], zooms, points=7, half_width=2.0)[0]
    s, j, _ = best_point
    best = fitted(s, j)
    linear = processes.fit(op).loss
    fit = LoopFit(fs=(s + j) / 2, fd=(s - j) / 2, a=best.a, b=best.b, delay=best.delay,
                  loss=best.loss, linear_loss=linear, s_grid=values, j_grid=values,
                  loss_grid=losses, c=best.c, noise=best.noise,
                  samples=len(op) - max_delay - 2,
                  process="integrating" if best.a >= 1.0 else "self-regulating")
    # A loop that stiction does not explain clearly better than a linear valve has no S to pin
    # down, however the loss bends near its minimum.
    fit.determined = fit.oscillates and _determined(loss, s, j, best.loss, len(op), span)
    return fit


def _determined(loss, s, j, best, n, span):
    """Whether S moved by DETERMINED_WITHIN either way, with the best J for it, fits worse than
    the noise allows. A record with one or two slips lets S and J trade along a valley, and a
    loop that does not cycle has a flat loss: both fail this."""
    threshold = best * (1 + 6 / n)
    for shifted in (s * (1 - DETERMINED_WITHIN), s * (1 + DETERMINED_WITHIN)):
        if shifted > span:
            return False
        js = np.clip(j * shifted / max(s, 1e-12) + np.linspace(-0.5, 0.5, 21) * shifted, 0.0,
                     None)
        if min(loss(shifted, trial) for trial in js) <= threshold:
            return False
    return s > 0
