"""`stictionvalve.fit_loop` (issues 12 and 22): S and J from closed-loop OP and PV without MV, on
loops made in plain Python (`isa/loops.py`: SIMC-tuned PI, the reference revised valve, a FOPDT
or integrating process, load noise, white measurement noise where asked). On the loops that
cycle, S and J come back within 10 % (median) and the sticky valve explains PV better than a
linear one, with measurement noise too; the process is physical and the gain's sign the
controller's; bad records are refused by name."""

import numpy as np
import pytest
from stictionvalve.loop import controller_gain_sign, fit_loop

from isa import loops


def test_the_loops_that_cycle_give_s_and_j():
    results = loops.study(count=8, seed=4)
    cycling = [(loop, fit) for loop, cycles, fit in results if cycles]
    assert len(cycling) >= 4, "the draw holds cycling loops"
    s_errors = [abs(fit.S - loop.s) / loop.s for loop, fit in cycling]
    j_errors = [abs(fit.J - loop.j) / loop.j for loop, fit in cycling]
    assert np.median(s_errors) < 0.10, s_errors
    assert np.median(j_errors) < 0.10, j_errors
    assert all(fit.loss < fit.linear_loss for _, fit in cycling)


@pytest.mark.parametrize("op,pv,ts,message", [
    (np.full(500, 40.0), np.full(500, 40.0), 1.0, "OP never moves"),
    (np.linspace(0, 100, 50), np.linspace(0, 100, 50), 1.0, "too short"),
    (np.linspace(0, 100, 500), np.linspace(0, 100, 500), 0.0, "ts = 0"),
    (np.linspace(0, 100, 500), np.r_[np.nan, np.ones(499)], 1.0, r"pv\[0\] = nan"),
])
def test_bad_records_are_refused_by_name(op, pv, ts, message):
    with pytest.raises(ValueError, match=message):
        fit_loop(op, pv, ts)


def test_white_measurement_noise_goes_to_the_noise_model_not_the_process():
    # The equation-error fit before issue 22 took measurement noise for the process: on these
    # loops its pole came out below 0 or near 0.4 and J a median 90 % low.
    rng = np.random.default_rng(4)
    fits = []
    for _ in range(8):
        loop = loops.draw(rng)
        op, pv = loops.simulate(loop, rng, measurement_sd=0.1)
        fits.append((loop, fit_loop(op, pv, 1.0, grid=17, zooms=4)))
    assert np.median([abs(fit.S - loop.s) / loop.s for loop, fit in fits]) < 0.10
    assert np.median([abs(fit.J - loop.j) / loop.j for loop, fit in fits]) < 0.10
    # Physical: a stable pole or the integrator (a slow first-order process over a record of
    # a few cycles reads as either), and the gain's sign the loop's.
    assert all(0.5 < fit.a <= 1 and fit.b > 0 for _, fit in fits), [f.a for _, f in fits]


def test_an_integrating_loop_is_fitted_as_one():
    rng = np.random.default_rng(5)
    loop = loops.draw(rng)
    op, pv = loops.simulate(loop, rng, integrating=True)
    for process in ("integrating", None):
        fit = fit_loop(op, pv, 1.0, grid=17, zooms=4, process=process)
        if process:
            assert fit.process == "integrating" and fit.a == 1.0
            assert fit.time_constant_samples == np.inf
        else:  # the integrator, or a time constant of 100 samples or more
            assert fit.a > np.exp(-1 / 100), fit.a
        assert abs(fit.S - loop.s) / loop.s < 0.05 and abs(fit.J - loop.j) / loop.j < 0.10
        # PV per second per % of MV: K / tau in isa/loops.py.
        assert abs(fit.b - loop.gain / loop.time_constant) < 0.25 * fit.b
        assert fit.determined


def test_the_gain_sign_is_the_controllers_and_holds_for_the_whole_fit():
    rng = np.random.default_rng(4)
    loop = loops.draw(rng)
    op, pv = loops.simulate(loop, rng)
    assert controller_gain_sign(op, pv) == 1.0
    # The same loop seen through a transmitter of opposite sign: a direct-acting controller on
    # a process of negative gain. S and J are the same, the gain's sign the other.
    assert controller_gain_sign(op, -pv) == -1.0
    plain, mirrored = fit_loop(op, pv, 1.0, grid=17, zooms=4), fit_loop(op, -pv, 1.0, grid=17,
                                                                           zooms=4)
    assert plain.b > 0 > mirrored.b
    assert abs(plain.S - mirrored.S) < 1e-6 and abs(plain.J - mirrored.J) < 1e-6
    # A sign that the record contradicts leaves the valve unexplained.
    wrong = fit_loop(op, pv, 1.0, grid=17, zooms=4, gain_sign=-1)
    assert wrong.loss > 10 * plain.loss and not wrong.determined


def test_a_loop_without_a_stick_slip_cycle_is_not_determined():
    rng = np.random.default_rng(4)
    loop = loops.draw(rng)
    linear = loops.StickyLoop(0.0, 0.0, loop.gain, loop.time_constant, loop.dead_time, 0.05)
    op, pv = loops.simulate(linear, rng)
    fit = fit_loop(op, pv, 1.0, grid=17, zooms=4)
    assert not fit.oscillates and not fit.determined


def test_a_process_that_is_none_of_the_two_is_refused():
    op, pv = loops.simulate(loops.draw(np.random.default_rng(4)), np.random.default_rng(4))
    with pytest.raises(ValueError, match="process = 'level' must be one of"):
        fit_loop(op, pv, 1.0, process="level")
