"""The combined verdict: a small logistic model over the cycle's figures (`features.NAMES`),
trained only on the project's synthetic plant records (`python/bench/train_combined.py`, which
writes `combined_model.py`; no real record was used to train or tune it).

score = 1 / (1 + exp(-(b + sum_i w_i (x_i - m_i) / s_i))), with m_i and s_i the training
records' mean and standard deviation of figure i; a figure the record cannot give (nan) counts
as its mean, so adds nothing. The loop is called sticky when it oscillates (`oscillation`),
the score reaches STICTION_SCORE and the Hammerstein test (`hammerstein`) passes, with PV
simulated from OP (HAMMERSTEIN_LR) or predicted one step ahead (PREDICTION_LR): the shape of
the cycle says stick-slip, and a sticky valve explains PV from OP better than a linear one
(a cycle from aggressive tuning has a stick-slip shape when it is sampled slowly, but is
linear between OP and PV). A sticky call scored under SURE_SCORE says it is borderline.
"""

import math

from . import combined_model

# Chosen on the training records (python/bench/train_combined.py prints the table), never the
# benchmark's: of the 1283 that cycle in 4 samples or more (3000 loops, each first order and
# through a second lag; outside loads a third each sines, triangles and lagged square waves),
# with the Hammerstein test, 77 % of the sticky ones are called sticky and 6.3 % of the
# stiction-free ones that cycle at 0.3; 74 % and 3.6 % at 0.4; 80 % and 8.6 % at 0.2. Most
# stiction-free records do not cycle, so of them all it is less. (On first-order loops alone,
# stop 35's training: 80 % and 5.6 % at 0.3.)
STICTION_SCORE = 0.3
# How sure a sticky call is. Of the model's own training records (seed 7001, 6000) that this
# model calls sticky, 205 of the 211 that score 0.7 or more are sticky, and 73 of the 125 that
# score between STICTION_SCORE and 0.7 (`train_combined.py` prints the split for the model it
# writes); on the development seeds' first-order records (3033, 4040 and 5050, 600 each) 68
# of 71 and 16 of 29, on their lagged ones (4040, 5050) 32 of 33 and 22 of 29; 20 of their
# 24 false alarms score under 0.7. So a call under SURE_SCORE is said to be borderline:
# little better than a coin toss, worth a travel test before the valve is pulled.
SURE_SCORE = 0.7
BORDERLINE_RIGHT = "about six in ten"  # of the sticky calls under SURE_SCORE

# The Hammerstein test's thresholds on samples x ln(L_linear / L_valve), chi-squared with two
# degrees of freedom for a linear valve: 13.8 at p = 0.001. With PV simulated from OP, over
# four times that, as the grid over S and J and the process's misfit (an integrated load
# above all) make the statistic larger than the chi-squared's. Since the fit holds the gain
# to the controller's sign (`quantify.held_gain_sign`), chosen on the training records (seed
# 7001, 1283 cycles, 360 sticky; with the score's threshold and either test): at 30, 293
# sticky called and 65 stiction-free ones; at 40, 290 and 59; at 60, 282 and 51; before the
# sign was held, at 30, 278 and 58 (60: the least at which both counts are better than
# before; held out, measured once, it found as many sticky cycles). With PV predicted, the
# test was added for what the simulation missed before the sign was held (level loops under
# load), and at 30 its passes let through more stiction-free cycles than they found sticky
# ones (either test at 30: 134 of the training's 164 sticky cycles and 27 of its 412
# stiction-free ones, against the simulation's 127 and 23; at 60, 132 and 23; at 100, 130 and
# 23; development seeds at 60: 83 of 98 and 14 of 256, against 79 and 14).
HAMMERSTEIN_LR = 60.0
PREDICTION_LR = 60.0
# The test's two fits: (figure, threshold, how PV is read).
HAMMERSTEIN_FITS = (("hammerstein", HAMMERSTEIN_LR, "simulated"),
                    ("hammerstein_prediction", PREDICTION_LR, "predicted one step ahead"))


def passes(statistic, threshold):
    """A Hammerstein statistic's verdict: True, False, or None when it could not be read."""
    # bool: a numpy statistic would give numpy's bool, which `is True` never is.
    return None if math.isnan(statistic) else bool(statistic >= threshold)


def valve_seen(figures):
    """Whether either fit of the Hammerstein test sees a valve between OP and PV."""
    return any(passes(figures.get(name, math.nan), threshold) is True
               for name, threshold, _ in HAMMERSTEIN_FITS)


def sticky(score, figures):
    """The combined verdict on a cycle's figures: the score and the Hammerstein test both."""
    return math.isfinite(score) and score >= STICTION_SCORE and valve_seen(figures)


def score(figures):
    """The score in [0, 1] of a cycle's figures, nan without figures."""
    if not figures:
        return math.nan
    model = combined_model.MODEL
    z = model["intercept"]
    for name, (mean, spread, weight) in model["weights"].items():
        value = figures.get(name, math.nan)
        if value is not None and math.isfinite(value) and spread > 0:
            z += weight * (value - mean) / spread
    return 1.0 / (1.0 + math.exp(-max(min(z, 50.0), -50.0)))


def borderline(score):
    """Whether a sticky call of this score (or array of scores) is borderline (SURE_SCORE)."""
    return score < SURE_SCORE


def reason(methods, stiction, period_s, score):
    agreeing = [m.name for m in methods if m.verdict is stiction and m.name != "oscillation"]
    said = ", ".join(agreeing) if agreeing else "no single method alone"
    if stiction:
        found = (f"the loop cycles every {period_s:.4g} s with the signature of a sticky valve "
                 f"(agreeing: {said})")
        if borderline(score):
            found += (f"; a borderline call (score under {SURE_SCORE:g}: {BORDERLINE_RIGHT} "
                      "such calls on the synthetic records were right): a travel test in manual "
                      "tells")
        return found
    cycle = next((m for m in methods if m.name == "oscillation"), None)
    if cycle is not None and not cycle.verdict:
        return (f"the loop moves with a period near {period_s:.4g} s but does not cycle "
                "regularly: nothing clear points to stiction")
    return (f"the loop cycles every {period_s:.4g} s, but not as a sticky valve makes it: "
            f"look for an oscillating disturbance or aggressive tuning (agreeing: {said})")
