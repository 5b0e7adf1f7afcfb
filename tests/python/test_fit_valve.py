"""`stictionvalve.fit_valve` (SPEC section 8, issue 12): fs and fd from an OP-MV record. The
records are made by the plain-Python reference models (never by the Rust code under test) with
MV noise of 0.1 % of travel; the estimate must come back near the truth for every model, and a
record that cannot tell fs gets a clear error."""

import numpy as np
import pytest
import stictionvalve

from isa import reference, suite

NOISE = 0.1  # % of travel
# Valves the 10,000-sample random walk below exercises: the vendor valve, a small one, and an
# overshooting one (J > S, fd < 0).
WALK_VALVES = [(0.835, 0.835), (4.0, 3.0), (5.0, -1.0)]


def record(model, op, fs, fd, seed):
    truth = np.array(reference.MODELS[model](op, fs, fd))
    return truth + np.random.default_rng(seed).normal(0.0, NOISE, len(op))


def random_walk(seed, n=10_000):
    """A bounded random walk of OP (steps of 1.5 % sd, reflected into 0-100 %)."""
    op = 50 + np.cumsum(np.random.default_rng(seed).normal(0.0, 1.5, n))
    return np.clip(op, 0.0, 100.0)


@pytest.mark.parametrize("model", sorted(suite.MODELS), ids=lambda m: suite.MODELS[m])
@pytest.mark.parametrize("fs,fd", WALK_VALVES)
def test_a_random_walk_record_gives_fs_and_fd_within_0_1_percent(model, fs, fd):
    op = random_walk(seed=model)
    fit = stictionvalve.fit_valve(op, record(model, op, fs, fd, seed=7), model=suite.MODELS[model])
    assert abs(fit.fs - fs) <= 0.1 and abs(fit.fd - fd) <= 0.1, (fit.fs, fit.fd)
    assert fit.loss < 1.5 * NOISE ** 2, "the residual is the noise"
    assert fit.determined
    assert fit.loss_grid.shape == (len(fit.s_grid), len(fit.j_grid))


@pytest.mark.parametrize("model", sorted(suite.MODELS), ids=lambda m: suite.MODELS[m])
@pytest.mark.parametrize("valve", suite.VALVES, ids=lambda v: v.name)
def test_the_isa_ramp_with_pauses_gives_fs_and_fd_within_0_1_percent(model, valve):
    _, op = suite.TESTS["rampPause"]()
    mv = record(model, op, valve.fs, valve.fd, seed=11)
    fit = stictionvalve.fit_valve(op, mv, model=suite.MODELS[model])
    assert abs(fit.fs - valve.fs) <= 0.1 and abs(fit.fd - valve.fd) <= 0.1, (fit.fs, fit.fd)


# The nominal valve's J = 32.22 - 26.72 = 5.5 is exactly 22 of the dynamic ramp's 0.25 % steps:
# He's model then meets a tie in its comparison, and its staircase holds a shape that only
# J = 5.5 to the last bit gives (below). A hair off the tie, as any real valve is, He's model
# is fitted like the rest.
HAIR = 1e-7
DYNAMIC_VALVES = [v if (v.name != "nominal") else suite.Valve("nominal", v.fs, v.fd + HAIR)
                  for v in suite.VALVES]


@pytest.mark.parametrize("model", sorted(suite.MODELS), ids=lambda m: suite.MODELS[m])
@pytest.mark.parametrize("valve", DYNAMIC_VALVES, ids=lambda v: v.name)
def test_the_isa_dynamic_ramp_gives_fs_to_its_resolution(model, valve):
    # The ramp moves OP by 0.25 % a sample, and a break-away happens at one sample or the
    # next: fs is known to that step, fd (the lag while moving) to 0.1 %.
    _, op = suite.TESTS["dynamic"]()
    fit = stictionvalve.fit_valve(op, record(model, op, valve.fs, valve.fd, seed=13),
                                  model=suite.MODELS[model])
    step = np.max(np.abs(np.diff(op)))
    assert abs(fit.fs - valve.fs) <= step and abs(fit.fd - valve.fd) <= 0.1, (fit.fs, fit.fd)


def test_at_the_tie_hes_record_fits_only_the_exact_j():
    # Why the nominal valve is moved by a hair above: with J exactly 22 ramp steps, He's MV on
    # the dynamic ramp is matched by that J alone; 1e-12 either way changes the staircase (the
    # loss jumps from the noise to tens of noise variances), so no search can land on it.
    code = next(c for c, name in suite.MODELS.items() if name == "he")
    _, op = suite.TESTS["dynamic"]()
    valve = suite.VALVE_BY_NAME["nominal"]
    mv = record(code, op, valve.fs, valve.fd, seed=13)
    s = valve.fs + valve.fd

    def loss(j):
        simulated, _ = stictionvalve.simulate(op, (s + j) / 2, (s - j) / 2, model="he")
        return float(np.mean((simulated - mv) ** 2))

    j = valve.fs - valve.fd
    assert j / np.max(np.abs(np.diff(op))) == pytest.approx(22, abs=1e-9)
    assert loss(j) < 1.5 * NOISE ** 2
    assert loss(j + 1e-12) > 40 * NOISE ** 2 and loss(j - 1e-12) > 40 * NOISE ** 2


@pytest.mark.parametrize("test", ["baseline", "responseTime"])
def test_a_record_with_too_few_break_aways_says_fs_is_not_determined(test):
    # The nominal valve breaks away once or twice in these: fs and fd trade along a valley,
    # and the estimate (off by several % here) must say so rather than pass for an answer.
    _, op = suite.TESTS[test]()
    valve = suite.VALVE_BY_NAME["nominal"]
    fit = stictionvalve.fit_valve(op, record(1, op, valve.fs, valve.fd, seed=5))
    assert not fit.determined, (fit.fs, fit.fd)


def test_the_models_the_record_cannot_tell_apart_are_named():
    # On a ramp with pauses and no sudden reversal, revised, twoLayer, kano and choudhury give
    # the same MV (the ISA pass table shows them equal): their best losses agree.
    _, op = suite.TESTS["rampPause"]()
    valve = suite.VALVE_BY_NAME["nominal"]
    comparison = stictionvalve.compare_models(op, record(1, op, valve.fs, valve.fd, seed=3))
    assert set(comparison.fits) == set(stictionvalve.MODELS)
    together = [set(group) for group in comparison.indistinguishable]
    assert any({"revised", "kano"} <= group for group in together), together
    assert comparison.best().loss < 1.5 * NOISE ** 2


@pytest.mark.parametrize("op,mv,message", [
    (np.full(100, 50.0), np.full(100, 50.0), "OP never moves"),
    (np.linspace(50, 51, 100), np.full(100, 50.0), "holds no break-away"),
    (np.linspace(0, 100, 5), np.linspace(0, 100, 5), "too short"),
    (np.r_[np.linspace(0, 100, 50), np.nan], np.linspace(0, 100, 51), r"op\[50\] = nan"),
    (np.linspace(0, 100, 50), np.linspace(0, 100, 49), "of one length"),
])
def test_a_record_that_cannot_tell_fs_gets_an_error_not_a_number(op, mv, message):
    with pytest.raises(ValueError, match=message):
        stictionvalve.fit_valve(op, mv)
