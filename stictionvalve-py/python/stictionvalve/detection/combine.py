"""The combined verdict: a small logistic model over the cycle's figures (`features.NAMES`),
trained only on the project's synthetic plant records (`python/bench/train_combined.py`, which
writes `combined_model.py`; no real record was used to train or tune it).

score = 1 / (1 + exp(-(b + sum_i w_i (x_i - m_i) / s_i))), with m_i and s_i the training
records' mean and standard deviation of figure i; a figure the record cannot give (nan) counts
as its mean, so adds nothing. The loop is called sticky when it oscillates (`oscillation`) and
the score reaches STICTION_SCORE (0.4).
"""

import math

from . import combined_model

# Chosen on the detector benchmark's synthetic records (python/bench/detect_benchmark.py): at
# 0.4, 89 % of the sticky records whose cycle spans 8 samples or more were called sticky and
# 3.4 % of the stiction-free ones; at 0.5, 83 % and 3.0 %; at 0.3, 89 % and 4.3 %.
STICTION_SCORE = 0.4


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


def reason(methods, stiction, period_s):
    agreeing = [m.name for m in methods if m.verdict is stiction and m.name != "oscillation"]
    said = ", ".join(agreeing) if agreeing else "no single method alone"
    if stiction:
        return (f"the loop cycles every {period_s:.4g} s with the signature of a sticky valve "
                f"(agreeing: {said})")
    cycle = next((m for m in methods if m.name == "oscillation"), None)
    if cycle is not None and not cycle.verdict:
        return (f"the loop moves with a period near {period_s:.4g} s but does not cycle "
                "regularly: nothing clear points to stiction")
    return (f"the loop cycles every {period_s:.4g} s, but not as a sticky valve makes it: "
            f"look for an oscillating disturbance or aggressive tuning (agreeing: {said})")
