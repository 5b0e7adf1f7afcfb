"""The combined verdict's score: the trees are read as written, trained as boosting says, and
the committed model asks only for figures the detector computes."""

import math
import os
from pathlib import Path
import subprocess
import sys
from types import SimpleNamespace

import numpy as np
import pytest

from bench import boosted_trees, detect_benchmark, train_combined
from stictionvalve.detection import combine, combined_model, features


def logistic(z):
    return 1.0 / (1.0 + math.exp(-z))


# base 0.5, rate 0.1: a tree on a (and b below its cut) and a tree that is a leaf alone.
MODEL = {"base": 0.5, "rate": 0.1, "fill": {"a": 1.0, "b": 5.0},
         "trees": (("a", 2.0, ("b", 4.0, 1.0, 3.0), -1.0), -0.5)}


@pytest.mark.parametrize("figures, leaves", [
    ({"a": 2.0, "b": 4.0}, 1.0 - 0.5),  # at the cut is below it, both times
    ({"a": 2.0, "b": 4.5}, 3.0 - 0.5),
    ({"a": 3.0, "b": 0.0}, -1.0 - 0.5),
    ({"a": math.nan}, 3.0 - 0.5),  # a missing figure is the training median: a 1, b 5
    ({"a": None, "b": 4.0}, 1.0 - 0.5),
])
def test_a_tree_is_read_at_or_below_its_cut_and_a_missing_figure_as_the_median(figures,
                                                                                leaves):
    assert combine.score(figures, MODEL) == pytest.approx(logistic(0.5 + 0.1 * leaves))


def test_no_figures_have_no_score():
    assert math.isnan(combine.score({}, MODEL))


def test_boosting_finds_the_cut_on_the_figure_that_tells():
    rng = np.random.default_rng(5)
    x = np.column_stack([rng.uniform(0, 1, 600), rng.normal(0, 1, 600)])
    y = (x[:, 0] > 0.6).astype(float)
    model = boosted_trees.fit(x, y, ("tells", "noise"), rounds=40)
    name, cut, _, _ = model["trees"][0]
    # The first tree splits where the labels change, within a quantile bin (1/24) of it.
    assert name == "tells" and abs(cut - 0.6) <= 1 / 24 + 0.01
    above = [combine.score({"tells": t, "noise": n}, model) for t, n in ((0.7, 2.0), (0.9, -2.0))]
    below = [combine.score({"tells": t, "noise": n}, model) for t, n in ((0.5, 2.0), (0.1, -2.0))]
    assert min(above) > 0.8 and max(below) < 0.2, (above, below)


def test_the_committed_model_reads_the_figures_the_detector_computes():
    # Every figure but the oscillation test's own; a model trained on another set of figures
    # would read a median where the detector gives a value, and say nothing about it.
    read = {n for n in features.NAMES if n not in ("regularity", "correlation")}
    model = combined_model.MODEL
    assert set(model["fill"]) == read

    def names(tree):
        if not isinstance(tree, tuple):
            return set()
        return {tree[0]} | names(tree[2]) | names(tree[3])

    assert set().union(*map(names, model["trees"])) <= read
    assert len(model["trees"]) == boosted_trees.ROUNDS


@pytest.mark.parametrize("score, simulated, predicted, sticky", [
    (combine.STICTION_SCORE, combine.HAMMERSTEIN_LR, math.nan, True),  # at the thresholds
    (combine.STICTION_SCORE, math.nan, combine.PREDICTION_LR, True),  # either fit will do
    (combine.STICTION_SCORE - 1e-9, 1e3, 1e3, False),  # the shape says too little
    (0.99, combine.HAMMERSTEIN_LR - 1e-9, combine.PREDICTION_LR - 1e-9, False),  # no valve
    (0.99, math.nan, math.nan, False),  # neither fit could be read
    (math.nan, 1e3, 1e3, False),  # no figures, no score
])
def test_a_sticky_call_needs_the_score_and_either_fit_of_the_hammerstein_test(score, simulated,
                                                                                predicted,
                                                                                sticky):
    figures = {"hammerstein": simulated, "hammerstein_prediction": predicted}
    assert combine.sticky(score, figures, True) is sticky


def test_training_tries_the_hammerstein_test_at_other_thresholds():
    figures = [{"hammerstein": 50.0, "hammerstein_prediction": math.nan},
               {"hammerstein": 10.0, "hammerstein_prediction": 25.0}]
    assert list(train_combined.seen(figures, 60, 30)) == [False, False]
    assert list(train_combined.seen(figures, 40, 30)) == [True, False]
    assert list(train_combined.seen(figures, 60, 20)) == [False, True]
    # At the verdict's own thresholds, the verdict's own rule.
    assert list(train_combined.seen(figures)) == [combine.valve_seen(f) for f in figures]


def test_the_score_alone_at_another_threshold_skips_the_hammerstein_test():
    no_valve = {"hammerstein": 1.0, "hammerstein_prediction": 1.0}
    assert combine.sticky(0.3, no_valve, True, threshold=0.25, test=False) is True
    assert combine.sticky(0.3, no_valve, True, threshold=0.25) is False  # the test still asked
    assert combine.sticky(0.2, no_valve, True, threshold=0.25, test=False) is False
    assert combine.sticky(math.nan, no_valve, True, threshold=0.0, test=False) is False
    # A loop that does not cycle is never sticky, whatever its figures say.
    assert combine.sticky(0.99, {"hammerstein": 1e3}, False) is False


def _case(sticky, stiction, score, simulated, oscillates=True, period=20.0):
    detection = SimpleNamespace(stiction=stiction, score=score,
                                cycle={"oscillates": oscillates, "period_samples": period},
                                figures={"hammerstein": simulated,
                                         "hammerstein_prediction": math.nan})
    return SimpleNamespace(sticky=sticky, oscillates=oscillates, detection=detection)


def test_the_benchmark_reads_the_verdict_at_other_thresholds_as_detect_would():
    seen, unseen = 1e3, 0.0
    cases = [
        _case(True, True, 0.9, seen),  # found at every threshold up to 0.9
        _case(True, False, 0.3, seen),  # found from 0.3 down
        _case(True, False, 0.3, unseen),  # found from 0.3 down, by the score alone
        _case(True, None, 0.9, seen, period=3.0),  # too few samples a cycle: not readable
        _case(False, False, 0.0, math.nan, oscillates=False),  # no cycle: never called
        _case(False, False, 0.2, unseen),  # an outside load: called by the score alone at 0.2
        _case(False, None, 0.9, seen),  # cannot tell (a saturating OP): stays so
    ]
    # At detect's own threshold and with the test, the rule is detect's verdict.
    for case in cases:
        assert detect_benchmark.called_at(case.detection, combine.STICTION_SCORE,
                                          True) is (case.detection.stiction is True)
    points = {(t, test): rest for t, test, *rest in detect_benchmark.operating_points(cases)}
    # Three readable sticky cycles; three stiction-free records, two of them cycling.
    assert points[(0.2, True)] == pytest.approx([2 / 3, 0.0, 0.0])
    assert points[(0.2, False)] == pytest.approx([1.0, 1 / 3, 1 / 2])
    assert points[(0.45, True)] == pytest.approx([1 / 3, 0.0, 0.0])
    assert points[(0.7, False)] == pytest.approx([1 / 3, 0.0, 0.0])


def test_a_detuned_record_is_the_same_loop_behind_a_slower_controller():
    low, high = detect_benchmark.DETUNED_GAIN
    kinds = set()
    for index in range(12):
        kind, artefact, tuned = detect_benchmark.draw_case(9, index, 200)
        kind_d, artefact_d, detuned = detect_benchmark.draw_case(9, index, 200, detuned=True)
        kinds.add(kind)
        assert (kind_d, artefact_d, detuned.spec) == (kind, artefact, tuned.spec)
        assert np.array_equal(detuned.op, tuned.op) is (kind == "tuning")
        factor = detect_benchmark.detuning(9, index)
        assert low <= factor <= high
        if kind != "tuning":
            # The same loop, its PI's gain (and so its integral gain) times the factor.
            again = detect_benchmark.plant_record(9, index, 200, detuned.artefacts,
                                                  stiction=tuned.sticky,
                                                  friction=(tuned.spec.S, tuned.spec.J),
                                                  controller_gain=factor)
            assert np.array_equal(again.op, detuned.op)
    assert {"sticky", "clean"} <= kinds


def test_the_detuned_benchmark_prints_both_tunings_when_run():
    # As a script it printed nothing once: a refactor had dropped its call of main.
    root = Path(__file__).resolve().parents[2]
    env = {**os.environ, "PYTHONPATH": str(root / "python")}
    done = subprocess.run([sys.executable, str(root / "python" / "bench" /
                                               "detuned_benchmark.py"), "30", "2", "4040"],
                          capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert [line.split(":")[0] for line in lines] == ["seed 4040, as drawn",
                                                       "seed 4040, detuned"]
    assert all("readable sticky cycles called sticky" in line for line in lines)
