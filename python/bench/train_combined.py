"""Trains the combined verdict of `stictionvalve.detect` (a logistic model over the cycle's
figures, `stictionvalve.detection.combine`) on synthetic plant records only, and writes it to
stictionvalve-py/python/stictionvalve/detection/combined_model.py.

The records are the detector benchmark's kinds (`detect_benchmark.draw_case`: sticky valves,
linear valves under noise, linear valves under an outside oscillation (a sine, a triangle or an
upstream sticky valve's lagged square wave), behind aggressive tuning; compression,
quantisation, slow sampling, cascade set points, set-point steps) drawn with a seed of their
own (TRAINING_SEED), so the benchmark's records (its own seed) are held out. Each loop is
drawn twice: as the sweep makes it (first order or integrating, with dead time) and measured
through a second lag (`detect_benchmark.measurement_lag`), as most plant loops are. Trained on
first-order loops only, the model found 51 of 76 readable sticky cycles of the development
seeds' lagged records (4040, 5050: 600 each) and 84 of 99 of the first-order ones (3033, 4040,
5050), with 8 of 667 and 18 of 1003 false alarms; trained on both, 54 and 84, with 8 and 16.
A record is a positive when its valve sticks and its noise-free PV cycles (a sticky valve that
does not cycle shows nothing to learn from), a negative when its valve is linear; only records
that pass the detector's oscillation test are used, as only those reach the model.
L2-regularised logistic regression on standardised figures.

Run: python python/bench/train_combined.py [RECORDS]
"""

import itertools
import math
from pathlib import Path
import sys

import numpy as np
from scipy.optimize import minimize

sys.path.insert(0, str(Path(__file__).resolve().parent))

from detect_benchmark import draw_case, legible  # noqa: E402
from stictionvalve.dataset.plant import EXTERNAL_PERIOD_SAMPLES  # noqa: E402
from stictionvalve.detection import combine, detect, features, oscillation  # noqa: E402

TRAINING_SEED = 7001
# The figures the model reads. The oscillation test's regularity and correlation are left out:
# how regular a cycle from outside is depends on how this benchmark draws its disturbances,
# not on the valve, and a model that learned it would not carry over to a plant.
# The Hammerstein test is left out too: it is the verdict's second condition (`combine.sticky`),
# not a figure to be weighed against the shape's.
HAMMERSTEIN = tuple(name for name, _, _ in combine.HAMMERSTEIN_FITS)
MODEL_FEATURES = tuple(n for n in features.NAMES
                       if n not in ("regularity", "correlation") + HAMMERSTEIN)
L2 = 1.0
OUT = (Path(__file__).resolve().parents[2] / "stictionvalve-py" / "python" / "stictionvalve"
       / "detection" / "combined_model.py")


def training_period(rng):
    """The training records' outside load period, samples: uniform in 12-120, not the
    benchmark's 4-120. Trained with the benchmark's periods, the model gave textbook sticky
    cycles (tests/python/test_detect.py's plain loops, 1 s, 800-2500 samples) scores of
    0.34-0.60 against 0.54-0.80 and missed the sticky level loop under load, for 18 false
    alarms against 24 of the development seeds' 998 stiction-free records (4040, 3033, 5050; a
    third of their outside loads under 12 samples a period) and one sticky cycle fewer found
    of 101 readable: the shape of a cycle of 4-12 samples is barely read, and learning it there
    moved the weights for every cycle."""
    return rng.uniform(*EXTERNAL_PERIOD_SAMPLES)


def examples(count, seed=TRAINING_SEED, samples=751):
    """(figures of MODEL_FEATURES, labels, the Hammerstein figures as dicts) of the records that
    reach the model: `count` loops, each first order as drawn and through a second lag."""
    rows, labels, statistics = [], [], []
    for lagged, index in itertools.product((False, True), range(count)):
        kind, _, record = draw_case(seed, index, samples, external_period=training_period,
                                    lagged=lagged)
        found = detect(record.op, record.pv, time=record.time, quantify_friction=False)
        # The model decides only on records that pass the oscillation test (the verdict's
        # gate), so it learns on those alone.
        if not (found.figures and found.cycle["oscillates"] and legible(found)):
            continue
        if record.sticky and not oscillation.find(record.pv_true).oscillates:
            continue
        rows.append([found.figures[name] for name in MODEL_FEATURES])
        labels.append(1.0 if record.sticky else 0.0)
        statistics.append({name: found.figures[name] for name in HAMMERSTEIN})
    return np.array(rows, dtype=float), np.array(labels), statistics


def fit(x, y):
    means = np.nanmean(x, axis=0)
    spreads = np.nanstd(x, axis=0)
    spreads[~(spreads > 0)] = 1.0
    z = np.where(np.isfinite(x), (x - means) / spreads, 0.0)

    def loss(theta):
        logits = theta[0] + z @ theta[1:]
        return float(np.sum(np.logaddexp(0, logits) - y * logits) + L2 * theta[1:] @ theta[1:])

    found = minimize(loss, np.zeros(z.shape[1] + 1), method="BFGS")
    return found.x, means, spreads, z


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 800
    x, y, statistics = examples(count)
    theta, means, spreads, z = fit(x, y)
    predicted = (theta[0] + z @ theta[1:]) >= 0
    accuracy = float(np.mean(predicted == (y == 1)))
    weights = {name: (float(means[i]), float(spreads[i]), float(theta[i + 1]))
               for i, name in enumerate(MODEL_FEATURES)}
    lines = ['"""The combined verdict\'s logistic model, written by '
             'python/bench/train_combined.py',
             f"from {2 * count} synthetic plant records (seed {TRAINING_SEED}: {count} loops,",
             f"each first order and through a second lag): {len(y)} with a",
             f"cycle, {int(y.sum())} sticky; accuracy on them {accuracy:.3f}. Do not edit: train",
             'anew. Each weight is (mean, standard deviation, coefficient)."""', "",
             "MODEL = {", f"    \"intercept\": {float(theta[0])!r},", "    \"weights\": {"]
    lines += [f"        {name!r}: {value!r}," for name, value in weights.items()]
    lines += ["    },", "}", ""]
    OUT.write_text("\n".join(lines))
    print(f"{len(y)} examples ({int(y.sum())} sticky), training accuracy {accuracy:.3f}")
    for name, (_, _, weight) in sorted(weights.items(), key=lambda item: -abs(item[1][2])):
        print(f"  {name:15s} {weight:+.3f}")
    # The verdict's threshold is chosen from these training records, never the benchmark's.
    scores = 1.0 / (1.0 + np.exp(-(theta[0] + z @ theta[1:])))
    seen = np.array([combine.valve_seen(s) for s in statistics])
    print("score threshold: sticky called (of the sticky), stiction-free called (of those), "
          "with the Hammerstein test")
    for threshold in (0.2, 0.3, 0.4, 0.5, 0.6):
        called = (scores >= threshold) & seen
        print(f"  {threshold:.1f}: {np.mean(called[y == 1]):.3f} {np.mean(called[y == 0]):.3f}")
    called = (scores >= combine.STICTION_SCORE) & seen
    sure = called & ~combine.borderline(scores)
    for name, part in (("borderline", called & ~sure), ("sure", sure)):
        print(f"  {name} calls (SURE_SCORE {combine.SURE_SCORE:g}): {int(part.sum())}, "
              f"{int(part[y == 1].sum())} of them sticky")
    print(f"the predicted Hammerstein test's threshold (either test, score >= "
          f"{combine.STICTION_SCORE}): sticky called, stiction-free called (counts)")
    simulated = np.array([combine.passes(s["hammerstein"], combine.HAMMERSTEIN_LR) is True
                          for s in statistics])
    predicted = np.array([s["hammerstein_prediction"] for s in statistics])
    for threshold in (30.0, 60.0, 100.0, math.inf):
        called = (scores >= combine.STICTION_SCORE) & (simulated | (predicted >= threshold))
        print(f"  {threshold:g}: {int(called[y == 1].sum())} {int(called[y == 0].sum())}")
    alone = (scores >= combine.STICTION_SCORE) & (predicted >= combine.HAMMERSTEIN_LR)
    print(f"  the prediction alone at {combine.HAMMERSTEIN_LR:g}: {int(alone[y == 1].sum())} "
          f"{int(alone[y == 0].sum())}")


if __name__ == "__main__":
    main()
