"""How sticky: S and J by a Hammerstein output-error fit near the PV-OP ellipse's S.

The apparent stiction of Choudhury et al. (2006), the width along OP of the ellipse fitted to
PV against OP, both band-passed around the cycle (`bicoherence.apparent_stiction`), sets where
S is looked for: 0.5-4 times it (the ellipse's width fell short of the true S by 1.1-4
times on the benchmark's sticky records: a stick-slip cycle is no ellipse). Within that, S and
J are the least loss of a Hammerstein fit on a grid (J over 0-S): the revised model
(`simulate`) maps OP to MV for a trial (S, J), stepped four times a sample on OP interpolated
between records and averaged over each sample (`between_samples`: a valve slips between two
records); the process is fitted to PV as a simulation
from MV, not as a one-step prediction, so measurement noise does not enter the regressors: for
each pole a = exp(-1 / tau) on a grid of time constants (or a = 1, integrating) and each dead
time d + f (whole and fractional samples), x = MV filtered by 1 / (1 - a q^-1) and delayed by
d + f, and PV = K x + c by least squares. The process is physical by construction (a stable
pole in (0, 1) or the integrator, a dead time >= 0, the gain's sign as the record gives it).
The loss is the least mean squared residual over poles and dead times. How sure S and J are
is the span of the grid points whose loss is near the least (`INTERVAL_LR`): the ranges of
`refine`. The same fit against a linear valve is one of the Hammerstein test's two
(`hammerstein`: is there a valve at all).

J stops at S (fd = (S - J) / 2 >= 0, a kinetic friction that does not push the stem past OP):
an overshooting valve (J > S, which the models allow) reads as J = S. With J allowed up to
1.5 S, J came back too large (median +1 % and +10 %) and 0.33 and 0.24 off (median relative
error) on two development sets of sticky records called sticky
(`python/bench/quantify_benchmark.py`, seeds 4040 and 5050, 187 and 185 records); up to S, 0.30
and 0.17, S 0.11 on both (0.11 and 0.09 before).

S and J are then each put at the vertex of a parabola in ln L through the least grid point
and its two neighbours (`vertex`; S along the least loss over J at each S, J along the least
point's S): the grid's steps, 16 % in S and a tenth of S in J, were part of the error. On the
development records (`python/bench/quantify_benchmark.py`, seeds 4040, 5050 and 6060, 3000
sticky draws each, half of them lagged: 291, 300 and 312 called sticky) S's median relative
error went from 0.098, 0.112 and 0.093 to 0.089, 0.090 and 0.083, J's from 0.228, 0.198 and
0.207 to 0.209, 0.179 and 0.206, at no cost; held out (seed 2026, 339 records, measured once
before and once after, not tuned on) S from 0.11 to 0.09 and J from 0.23 to 0.22. Tried at
stop 37 and not kept, on seeds 4040 and 5050: a grid twice as fine in S (29 points), J 0.194
and 0.162 but S 0.099 and 0.100 at twice the time; a second pole in the process for a
second-order loop's lag (time constants 0.5-16 samples, up to the first pole's), S 0.096 and
0.113, J 0.213 and 0.198 at four times the time; the integrator beside the stable poles, J
0.226 and 0.201; for integrating loops PV differenced (the load then enters as it does, at the
input, not integrated), J 0.45 and 0.24 on them against 0.46 and 0.34, but `detect` is not
told the process, and chosen by the explained share of PV it made seed 4040's J worse (0.235).
UNSEEN_TRAVEL's best stays 1.5 with the vertex (1.25 and 1.75 no better on either seed; 1.25
since the valve is stepped between records, `SUBSTEPS`).

Measured on the detector benchmark's 22 sticky records called sticky of 600
(`python/bench/detect_benchmark.py`, seed 2026, held out; half of them measured through a
second lag since stop 36): S comes back with a median relative error of 0.16 and J of 0.28
(0.13 and 0.28 before the gain's sign was held, on 22 that differ by a few; 0.17 and 0.26
before the vertex); on its 26 first-order ones before stop 36, 0.13 and 0.22.
Twenty-odd records move a median by a few points: the report's section on 1000 sticky draws
of the same seed reads a hundred. On its first 240 records, 13 called sticky: 0.15 and 0.23,
and 0.12 and 0.25 before a compressed signal's turns were put within its band (on 13 that
differ by one record in and one out); 0.13 and 0.29 on the 14 of an earlier stop; on the 17
that the combined model trained on sine loads alone called sticky: 0.12 and 0.25, and 0.11 and
0.33 with J up to 1.5 S). Before
the correction for OP's unrecorded travel (`UNSEEN_TRAVEL`) S was 0.19 there; before the
regressor was made causal J was 0.54 (with MV[k] in it, PV[k] was partly fitted by the
controller's answer to it). Tried and worse here: fit_loop's prediction-error fit with its two
noise models (S 0.14, J 0.65: on these short, slowly sampled records the noise model absorbs
slip jumps that a valve at the record's rate mistimes, and J collapses to 0 on four of 13),
two-dimensional Hammerstein fits over S and J (S 0.42-0.83, J 0.45-0.91), two free taps of MV
for a fractional dead time (they let the fit invert the PI controller: a linear model then
explained a sticky loop's PV better than any valve), a fixed correction of J; tried and no
better: a bend in PV (a half cosine over the window, for the slow load the controller
answers), which took J from 0.23 to 0.20 on seeds 4040 and 5050 together but left it at 0.19
on a third (6060) and made the held-out benchmark's worse (0.25 to 0.28); fitting each of the
five published models and keeping the least loss (J 0.22 against 0.23 on seeds 4040 and 5050:
the fit picks the valve's own model no more often than chance, and with the valve's own model
J is 0.26, as a model stepped at the record's rate is not the valve stepped every second).
J is the weakest figure: the benchmark's valves follow five published models, and J is what
they define most differently (He's, which slips in small jumps while OP moves, comes back about
40 % small); integrating loops come back with J too small.
"""

import math

import numpy as np
from scipy.signal import lfilter

from .._native import simulate as _simulate
from ..loop import controller_gain_sign
from . import bicoherence, oscillation

TIME_CONSTANTS = (0.5, 1, 2, 4, 8, 16, 32, 64)  # in samples
MAX_DELAY = 10  # samples
# Fractions of a sample added to each whole dead time: with whole samples only, a linear
# valve's record was fitted 16 % better by a small dead band, the valve's lag standing in for
# the missing fraction, and the Hammerstein test called a linear loop sticky.
DELAY_FRACTIONS = (0.0, 0.25, 0.5, 0.75)
S_POINTS = 15
J_POINTS = 11  # 0, 0.1 S, ..., S
# S is the fit's plus OP's mean travel in this many samples: chosen on the development records
# (seed 3033, 21 sticky ones called sticky: S's median error 0.26 without, 0.11 with), checked
# on the benchmark's held-out ones (seed 2026: 0.19 without, 0.13 with); J is left as fitted (no
# such term helped it on either); 1.5 then. Since the valve is stepped between records
# (`SUBSTEPS`), it slips where OP crosses its band, not on the record after, and needs less:
# S's median relative error with 1, 1.25, 1.5 and 1.75 on the cached windows of seeds 4040 and
# 5050 (684 records) 0.095, 0.090, 0.098 and 0.111 (median signed error -0.058, -0.024,
# +0.003, +0.030); through the whole pipeline with 1.25 against 1.5, seeds 5050 and 6060, 0.084
# and 0.089 against 0.100 and 0.090, S in S_range on 93 % and 92 % against 91 % and 93 %.
UNSEEN_TRAVEL = 1.25
# The valve is stepped this many times a sample (`between_samples`). With one, J came back
# too small on the development seeds' sticky records called sticky (median signed error
# -0.11; -0.38 on integrating loops): the fit shrinks a slip it can only put on a record. On
# the cached windows of seeds 4040 and 5050 (684 records) J's median relative error went
# from 0.227 to 0.210, 0.209 and 0.212 with 2, 4 and 8 steps, S's from 0.094 to 0.098, 0.098
# and 0.097. Through the whole pipeline (3000 sticky draws of seeds 4040, 5050 and 6060; 342,
# 338 and 349 called sticky) J went from 0.261, 0.195 and 0.224 to 0.248, 0.182 and 0.203,
# S from 0.096, 0.091 and 0.084 to 0.095, 0.100 and 0.090 (UNSEEN_TRAVEL still 1.5).
# Integrating loops still come back with J too small (0.43, 0.35 and 0.47): the valve stepped
# on the loop's own OP every second (the development records' OP at 1 s, a cheat no record
# allows) left J there 0.42 off (median signed error -0.32).
# Weighing the residual's high frequencies (PV and the regressors through 1 - rho q^-1, rho
# 0.7-1, a prediction-error fit with a first-order noise model) made J smaller still: 0.32
# with rho 0.7, 0.82 with PV differenced.
SUBSTEPS = 4
# How far from the least loss a grid point may be and still lie in S's and J's ranges, in
# samples x ln(L / L_least). A chi-squared with two degrees of freedom would say 6, but the
# residuals are a slow load, not white noise: at 6, the true S fell in the range on 47 % of the
# development records, the true J on 33 %. Chosen so about nine in ten fall inside (seeds 4040
# and 5050, `python/bench/quantify_benchmark.py`), checked on seed 6060.
INTERVAL_LR = 400.0


# How clearly the controller's action must show the gain's sign (`loop.feedback_correlation`)
# for a fit to hold the gain to it (`held_gain_sign`). In a closed loop it shows clearly: on 2318
# cycling records of the training and development seeds (7001, 4040, 5050; every gain
# positive) it was under -0.086 on 99 %, and of the sign on 2312; of the 6 read wrong, 5 were
# within 0.035 of 0 (4 compressed records, whose noise the straight lines hide), 1 a
# cascade's under an outside load (0.37). A wrong sign does harm: the dead band that delays MV
# by half a cycle then fits a linear loop's PV, and the Hammerstein test reads a valve.
CLEAR_FEEDBACK = 0.05


def held_gain_sign(op, pv):
    """The process gain's sign as the controller's action shows it (`loop.
    controller_gain_sign`), or None (the gain left free) where it shows it less clearly than
    CLEAR_FEEDBACK."""
    return controller_gain_sign(op, pv, CLEAR_FEEDBACK)


def longest_delay(samples):
    """The longest dead time a fit of `samples` tries, in samples."""
    return max(1, min(MAX_DELAY, samples // 20))


def explained(cross, squares, floor):
    """cross^2 / squares, the squares a least-squares gain takes off the residual, for each
    candidate regressor (0 where its squares are at most `floor`: a regressor that never
    moves explains nothing)."""
    moving = squares > floor
    return np.where(moving, cross * cross / np.where(moving, squares, 1.0), 0.0)


def _regressor(mv, pole):
    if pole < 1:
        return lfilter([1.0], [1.0, -pole], mv - mv[0])
    return np.cumsum(mv - np.mean(mv))


class ProcessFit:
    """The best process for each MV over poles and dead times: `loss(mv)`. `process` None
    tries the stable poles and the integrator both; `gain_sign` (+1 or -1) holds the process
    gain to that sign (a fit of the other sign explains nothing), None leaves it free.

    Why the sign matters: PV follows from OP in a closed loop two ways, through the process
    and back through the controller, OP = -Kc (PV + sum(PV) / Ti). Read backwards, the
    controller is a linear "process" from OP to PV of the opposite sign, and in a slow cycle
    it explains PV well: on the development seeds' sticky level loops (seed 4040, cycles of
    over 100 samples) a linear valve through a stable pole of the wrong sign fitted PV better
    than the sticky valve through the integrator (statistic -4 against 1129 with the sign
    held), and the Hammerstein test missed the valve."""

    def __init__(self, pv, process, gain_sign=None):
        self.pv = np.asarray(pv, dtype=float)
        self.max_delay = longest_delay(len(pv))
        stable = [math.exp(-1.0 / tau) for tau in TIME_CONSTANTS]
        self.poles = {"integrating": [1.0], None: stable + [1.0]}.get(process, stable)
        self.gain_sign = gain_sign

    @property
    def samples(self):
        """How many residuals a loss averages."""
        return len(self.pv) - self.max_delay - 2

    def loss(self, mv):
        """The least mean squared residual of PV = K x + c over the poles and dead times, x
        being MV through the pole and delayed. PV[k] answers MV up to k - 1 - d (MV[k] already
        answers PV[k] through the controller: a regressor holding it fits the feedback). A dead
        time between two samples, d + f, is MV interpolated between them (fixed weights, one
        gain: two free taps would let the fit invert the controller). Every candidate's sums
        are read off each window's own (the record is short: numpy's cost a call counts)."""
        skip = self.max_delay + 2
        y = self.pv[skip:]
        m = len(y)
        dy = y - y.mean()
        yy = float(dy @ dy)
        a = 1 - np.asarray(DELAY_FRACTIONS)[:, None]
        b = 1 - a
        # Window w (w = 0 .. max_delay + 1) of pole p holds x_p[k - 1 - w], k = skip .. n - 1.
        first = skip - 1 - np.arange(self.max_delay + 2)
        bases = np.array([_regressor(mv, pole) for pole in self.poles])
        windows = np.lib.stride_tricks.sliding_window_view(bases, m, axis=1)[:, first]
        cross = windows @ dy
        sums = windows.sum(axis=2)
        squares = np.einsum("pij,pij->pi", windows, windows)
        neighbours = np.einsum("pij,pij->pi", windows[:, :-1], windows[:, 1:])
        # Rows (p, f, d) = (1 - f) window d + f window d + 1, for every pole, d and f at once.
        xy = a * cross[:, None, :-1] + b * cross[:, None, 1:]
        mean = (a * sums[:, None, :-1] + b * sums[:, None, 1:]) / m
        xx = (a * a * squares[:, None, :-1] + 2 * a * b * neighbours[:, None]
              + b * b * squares[:, None, 1:] - m * mean * mean)
        tiny = 1e-12 * max(float(squares.max()), 1e-300)
        gained = explained(xy, xx, tiny)
        if self.gain_sign is not None:
            # The gain is xy / xx (y centred), so its sign is xy's.
            gained = np.where(self.gain_sign * xy > 0, gained, 0.0)
        return (yy - float(gained.max())) / m


def interpolated(op):
    """OP interpolated linearly SUBSTEPS times a sample, the records included: what
    `between_samples` drives the valve with (once a record, for every trial valve)."""
    count = len(op)
    return np.interp(np.arange((count - 1) * SUBSTEPS + 1) / SUBSTEPS, np.arange(count), op)


def between_samples(fine_op, fs, fd):
    """MV of the revised model (friction fs and fd, % of travel) driven by `fine_op` (OP
    `interpolated`) and averaged over each sample's interval: a real valve slips between two
    records and the process answers MV over the whole interval, where a valve stepped at the
    record's rate can only slip on a record (`SUBSTEPS`). MV[0] is the valve's first position;
    MV[k] is the mean over (k - 1, k]."""
    mv, _ = _simulate(fine_op, fs, fd, "revised", 1.0)
    count = (len(fine_op) - 1) // SUBSTEPS + 1
    averaged = np.empty(count)
    averaged[0] = mv[0]
    averaged[1:] = mv[1:].reshape(count - 1, SUBSTEPS).mean(axis=1)
    return averaged


def vertex(below, at, above):
    """Where the parabola through three losses a grid step apart (the middle one least) is
    least, in steps from the middle one: -0.5 to 0.5, read on ln L (the likelihood's scale);
    0 when the three do not bend upwards or a loss is 0 (a record the grid fits exactly)."""
    if not (below > 0 and at > 0 and above > 0):
        return 0.0
    low, mid, high = math.log(below), math.log(at), math.log(above)
    bend = low - 2 * mid + high
    return 0.5 * (low - high) / bend if bend > 0 else 0.0


def refine(op, pv, s_apparent, process, gain_sign=None):
    """(S, J, S range, J range): the least loss on a grid of S over 0.5-4 times the apparent
    stiction and of J over 0-S, each then put at the vertex of a parabola through the least
    and its neighbours (S along the least loss over J at each S, J along the least point's S),
    and the span of the grid points whose loss is within INTERVAL_LR of it (samples x ln(L /
    L_least)), widened by half a grid step each way; the process gain held to `gain_sign`
    (None: free)."""
    processes = ProcessFit(pv, process, gain_sign)
    fine_op = interpolated(np.asarray(op, dtype=float))
    stick_grid = s_apparent * np.geomspace(0.5, 4.0, S_POINTS)
    slip_shares = np.linspace(0.0, 1.0, J_POINTS)
    losses = np.empty((S_POINTS, J_POINTS))
    for i, s in enumerate(stick_grid):
        for k, j in enumerate(s * slip_shares):
            mv = between_samples(fine_op, (s + j) / 2, (s - j) / 2)
            losses[i, k] = processes.loss(mv)
    i, k = np.unravel_index(int(np.argmin(losses)), losses.shape)
    least = float(losses[i, k])
    stick_step = float(stick_grid[1] / stick_grid[0])  # of the geometric S grid
    profile = losses.min(axis=1)
    stick = float(stick_grid[i])
    slip = stick * float(slip_shares[k])
    if 0 < i < S_POINTS - 1:
        stick *= stick_step ** vertex(*profile[i - 1:i + 2])
    if 0 < k < J_POINTS - 1:
        slip += float(stick_grid[i] * slip_shares[1]) * vertex(*losses[i, k - 1:k + 2])
    slip = min(slip, stick)  # J stops at S (see the module's docstring)
    # The best point is always near itself; a loss of 0 has no ratio: only the points as good.
    near = (processes.samples * np.log(np.maximum(losses, 1e-300) / least) <= INTERVAL_LR
            if least > 0 else losses <= least)
    rows, columns = np.nonzero(near)
    sticks = stick_grid[rows]
    slips = sticks * slip_shares[columns]
    half_step = math.sqrt(stick_step)
    half_j_step = float(sticks.max()) / (J_POINTS - 1) / 2
    return (stick, slip, (float(sticks.min()) / half_step, float(sticks.max()) * half_step),
            (max(float(slips.min()) - half_j_step, 0.0), float(slips.max()) + half_j_step))


def friction(op, pv, process, period):
    """(S, J, S range, J range) in % of travel of the window (op in %, pv, the cycle's period
    in samples), or nan when no ellipse fits."""
    s = bicoherence.apparent_stiction(oscillation.band_passed(op, period),
                                      oscillation.band_passed(pv, period))
    if not (math.isfinite(s) and s > 0):
        return math.nan, math.nan, (math.nan, math.nan), (math.nan, math.nan)
    # The process gain held to the sign the controller shows (`held_gain_sign`): S's and J's
    # median relative errors on the development seeds 4040, 5050 and 6060 (291, 300 and 312
    # records) went from 0.089, 0.090 and 0.083 to 0.088, 0.090 and 0.082 and from 0.205,
    # 0.179 and 0.206 to 0.198, 0.178 and 0.206; on their integrating loops S from 0.20, 0.16
    # and 0.17 to 0.18, 0.15 and 0.15, J from 0.43, 0.33 and 0.52 to 0.41, 0.30 and 0.50.
    stick, slip, stick_range, slip_range = refine(op, pv, s, process, held_gain_sign(op, pv))
    # The fitted valve turns and slips only where OP was recorded; the real one where OP went
    # between two records, further by about a sample's travel at each end of the band (the
    # controller's answer to a slip turns OP back within a sample). At the true S the valve
    # simulated on a 10 s record's OP slipped 3 times where the real one slipped 89.
    unseen = UNSEEN_TRAVEL * float(np.mean(np.abs(np.diff(op))))
    return (stick + unseen, slip, (stick_range[0] + unseen, stick_range[1] + unseen),
            slip_range)
