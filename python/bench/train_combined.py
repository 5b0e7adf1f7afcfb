"""Trains the combined verdict of `stictionvalve.detect` (boosted trees over the cycle's
figures, `stictionvalve.detection.combine`; `boosted_trees`) on synthetic plant records only,
and writes it to stictionvalve-py/python/stictionvalve/detection/combined_model.py.

The records are the detector benchmark's kinds (`detect_benchmark.draw_case`: sticky valves,
linear valves under noise, linear valves under an outside oscillation (a sine, a triangle or an
upstream sticky valve's lagged square wave), behind aggressive tuning; compression,
quantisation, slow sampling, cascade set points, set-point steps) drawn with a seed of their
own (TRAINING_SEED), so the benchmark's records (its own seed) are held out. Each loop is
drawn twice: as the sweep makes it (first order or integrating, with dead time) and measured
through a second lag (`detect_benchmark.measurement_lag`), as most plant loops are. One loop
in DETUNED_EVERY (both of its records) has its controller detuned (`detect_benchmark.detuning`:
the gain at 25-60 % of the rule's), as many plant loops are. Trained on
first-order loops only, the logistic model of stop 36 found 51 of 76 readable sticky cycles of
the development seeds' lagged records (4040, 5050: 600 each) and 84 of 99 of the first-order
ones (3033, 4040, 5050), with 8 of 667 and 18 of 1003 false alarms; trained on both, 54 and
84, with 8 and 16. A record is a positive when its valve sticks and its noise-free PV cycles
(a sticky valve that does not cycle shows nothing to learn from), a negative when its valve is
linear; only records that pass the oscillation test are used, as only those reach the model.

The score's threshold and how sure a call is are read off out-of-fold scores (FOLDS: each
loop's two records in one fold, scored by trees grown on the other folds), as trees score
their own training records higher than new ones.

Run: python python/bench/train_combined.py [LOOPS] [JOBS]  (LOOPS 9000: about 40 minutes on
two cores)
"""

from concurrent.futures import ProcessPoolExecutor
import itertools
from pathlib import Path
import sys

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import boosted_trees  # noqa: E402
from detect_benchmark import draw_case, legible  # noqa: E402
from stictionvalve.dataset.plant import EXTERNAL_PERIOD_SAMPLES  # noqa: E402
from stictionvalve.detection import combine, detect, features, oscillation  # noqa: E402

TRAINING_SEED = 7001
LOOPS = 9000
FOLDS = 5
# Every third loop detuned (from stop 44; before, none: on detuned sticky loops the trees
# then found a quarter fewer of the readable cycles, `detect_benchmark.DETUNED_GAIN`).
DETUNED_EVERY = 3
# The figures the model reads. The oscillation test's regularity and correlation are left out:
# how regular a cycle from outside is depends on how this benchmark draws its disturbances,
# not on the valve, and a model that learned it would not carry over to a plant.
MODEL_FEATURES = tuple(n for n in features.NAMES if n not in ("regularity", "correlation"))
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


def example(seed, lagged, index, samples=751):
    """(figures, label) of one record, or None where it does not reach the model."""
    _, _, record = draw_case(seed, index, samples, external_period=training_period,
                             lagged=lagged, detuned=index % DETUNED_EVERY == 0)
    found = detect(record.op, record.pv, time=record.time, quantify_friction=False)
    # The model decides only on records that pass the oscillation test (the verdict's
    # gate), so it learns on those alone.
    if not (found.figures and found.cycle["oscillates"] and legible(found)):
        return None
    if record.sticky and not oscillation.find(record.pv_true).oscillates:
        return None
    return found.figures, 1.0 if record.sticky else 0.0


def examples(count, seed=TRAINING_SEED, jobs=1):
    """(figures dicts, labels, loop indices) of the records that reach the model: `count`
    loops, each first order as drawn and through a second lag."""
    drawn = list(itertools.product((False, True), range(count)))
    with ProcessPoolExecutor(jobs) as pool:
        found = list(pool.map(example, itertools.repeat(seed), *zip(*drawn), chunksize=50))
    kept = [(row, index) for row, (_, index) in zip(found, drawn) if row]
    figures = [row[0] for row, _ in kept]
    y = np.array([label for (_, label), _ in kept])
    return figures, y, np.array([index for _, index in kept])


def matrix(figures):
    """The figures of MODEL_FEATURES, a row a record (`boosted_trees.fit` reads them so)."""
    return np.array([[f[name] for name in MODEL_FEATURES] for f in figures], dtype=float)


def scores(model, figures):
    return np.array([combine.score(f, model) for f in figures])


def out_of_fold(figures, y, loops):
    """Each record's score by trees grown without its loop's fold."""
    fold = loops % FOLDS
    x = matrix(figures)
    found = np.empty(len(y))
    for k in range(FOLDS):
        model = boosted_trees.fit(x[fold != k], y[fold != k], MODEL_FEATURES)
        found[fold == k] = scores(model, [f for f, i in zip(figures, fold) if i == k])
    return found


def seen(figures, simulated=combine.HAMMERSTEIN_LR, predicted=combine.PREDICTION_LR):
    """Each record's Hammerstein verdict (`combine.valve_seen`) at these thresholds."""
    fits = tuple((name, threshold, how) for (name, _, how), threshold
                 in zip(combine.HAMMERSTEIN_FITS, (simulated, predicted)))
    return np.array([combine.valve_seen(f, fits) for f in figures])


def written(node, indent):
    """A tree as Python source, a node a line."""
    if not isinstance(node, tuple):
        return repr(float(node))
    name, cut, below, above = node
    inner = " " * (indent + 1)
    return (f"({name!r}, {cut!r},\n{inner}{written(below, indent + 1)},\n"
            f"{inner}{written(above, indent + 1)})")


def write(model, count, y):
    lines = ['"""The combined verdict\'s boosted trees, written by '
             'python/bench/train_combined.py',
             f"from {2 * count} synthetic plant records (seed {TRAINING_SEED}: {count} loops, "
             "each",
             f"first order and through a second lag): {len(y)} with a cycle, {int(y.sum())} "
             "sticky.",
             "Do not edit: train anew. `combine.score` reads it: fill is each figure's "
             "training median,",
             'a tree (name, cut, node at or below the cut, node above) or a leaf value."""',
             "", "MODEL = {", f"    \"base\": {model['base']!r},",
             f"    \"rate\": {model['rate']!r},", "    \"fill\": {"]
    lines += [f"        {name!r}: {value!r}," for name, value in model["fill"].items()]
    lines += ["    },", "    \"trees\": ("]
    lines += [f"        {written(tree, 8)}," for tree in model["trees"]]
    lines += ["    ),", "}", ""]
    OUT.write_text("\n".join(lines))


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else LOOPS
    jobs = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    figures, y, loops = examples(count, jobs=jobs)
    write(boosted_trees.fit(matrix(figures), y, MODEL_FEATURES), count, y)
    print(f"{len(y)} examples ({int(y.sum())} sticky); out of fold, with the Hammerstein test:")
    held = out_of_fold(figures, y, loops)
    valve = seen(figures)
    # The verdict's thresholds are chosen from these training records, never the benchmark's.
    print("  score threshold: sticky cycles called, stiction-free ones called")
    for threshold in (0.2, 0.3, 0.4, 0.45, 0.5, 0.6, 0.7):
        called = (held >= threshold) & valve
        print(f"  {threshold:.2f}: {int(called[y == 1].sum())} of {int(y.sum())}, "
              f"{int(called[y == 0].sum())} of {int((1 - y).sum())}")
    print("  calls scoring in each band (the test passed): sticky ones of all")
    for low in np.arange(0.3, 0.65, 0.05):
        part = (held >= low) & (held < low + 0.05) & valve
        print(f"  {low:.2f}-{low + 0.05:.2f}: {int(part[y == 1].sum())} of {int(part.sum())}")
    print(f"  the Hammerstein test's thresholds, simulated and predicted (score "
          f"{combine.STICTION_SCORE:g}): sticky, stiction-free called")
    scored = held >= combine.STICTION_SCORE
    for simulated, predicted in ((60, 60), (60, 40), (60, 30), (60, 20), (100, 30), (30, 30)):
        called = scored & seen(figures, simulated, predicted)
        print(f"  {simulated}, {predicted}: {int(called[y == 1].sum())}, "
              f"{int(called[y == 0].sum())}")
    print(f"  without the test: {int(scored[y == 1].sum())}, {int(scored[y == 0].sum())}")
    called = (held >= combine.STICTION_SCORE) & valve
    sure = called & ~combine.borderline(held)
    for name, part in (("borderline", called & ~sure), ("sure", sure)):
        print(f"  {name} calls (SURE_SCORE {combine.SURE_SCORE:g}): {int(part.sum())}, "
              f"{int(part[y == 1].sum())} of them sticky")


if __name__ == "__main__":
    main()
