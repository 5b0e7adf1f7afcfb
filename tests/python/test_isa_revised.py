"""The revised model on the 15 ISA cases and the Li 2015 Fig. 5 reversal, through fmpy.

Expected traces come from the plain-Python reference (isa/reference.py), from the physical
expectation of SPEC section 3 (isa/stem_force.py), and from breakpoints derived by hand.
"""

import numpy as np
import pytest

from isa import reference, stem_force, suite
from isa.simulate import run, sampled_inputs

TOL = 1e-9


def simulate(test, valve, model=1):
    t, op = suite.TESTS[test]()
    result = run(t, op, valve.fs, valve.fd, model=model)
    return t, op, result


def first_move(result, at_rest):
    """The time of the OP sample at which MV first leaves `at_rest` (row time minus h)."""
    moved = np.nonzero(np.abs(result["MV"] - at_rest) > TOL)[0]
    return None if len(moved) == 0 else result["time"][moved[0]] - suite.STEP


@pytest.mark.parametrize("test,valve", suite.cases(), ids=lambda x: getattr(x, "name", x))
def test_matches_reference_and_physical_expectation(fmu, test, valve):
    t, op, result = simulate(test, valve)
    assert np.allclose(result["time"], t, atol=1e-12)
    inputs = sampled_inputs(op)
    expected = np.array(reference.revised(inputs, valve.fs, valve.fd))
    assert np.max(np.abs(result["MV"] - expected)) < TOL
    physical = np.array(stem_force.revised(inputs, valve.fs, valve.fd)[0])
    assert np.max(np.abs(result["MV"] - physical)) < TOL


def test_dynamic_rough_jumps_stops_and_waits(fmu):
    valve = suite.VALVE_BY_NAME["rough"]
    t, op, r = simulate("dynamic", valve)
    mv = r["MV"]
    # Breaks away once OP passes fs = 50.42 (OP 50.5 at t = 2.02): jump to 50.5 - 41.82.
    k = np.nonzero(np.abs(mv) > TOL)[0][0]
    assert r["time"][k] - suite.STEP == pytest.approx(2.02)
    jump = mv[k]
    assert jump == pytest.approx(50.5 - 41.82)
    assert 8.5 < jump < 8.7, "the jump is about 8.6 %"
    # Stops when OP stops at t = 4 s and stays while OP holds at 100.
    top = 100 - valve.fd
    hold = (r["time"] > 4.0 + 1.5 * suite.STEP) & (r["time"] <= 5.0)
    assert np.allclose(mv[hold], top)
    # On the way down it moves only when fs is overcome again: OP below 100 - 92.24.
    down = np.nonzero((r["time"] > 5.0) & (np.abs(mv - top) > TOL))[0][0]
    assert r["time"][down] - suite.STEP == pytest.approx(5.0 + 92.25 / 25)
    assert mv[down] == pytest.approx(7.75 + valve.fd)


def test_baseline_vendor_follows_and_rough_never_moves(fmu):
    vendor = suite.VALVE_BY_NAME["vendor"]
    t, op, r = simulate("baseline", vendor)
    # After each +2 % step the vendor valve sits 0.835 below OP (above on the way down).
    for n in range(1, 20):
        row = np.searchsorted(r["time"], n + 0.5)
        assert r["MV"][row] == pytest.approx(50 + 2 * n - 0.835)
    for n in range(1, 20):
        row = np.searchsorted(r["time"], 20 + n + 0.5)
        assert r["MV"][row] == pytest.approx(90 - 2 * n + 0.835)
    _, _, r = simulate("baseline", suite.VALVE_BY_NAME["rough"])
    assert np.all(r["MV"] == 50.0)


def test_baseline_nominal_first_moves_at_17_then_20(fmu):
    _, _, r = simulate("baseline", suite.VALVE_BY_NAME["nominal"])
    assert first_move(r, 50.0) == pytest.approx(17.0)
    # Pent-up 34 > fs at t = 17: MV = 84 - 26.72; next move needs J = 5.5 more: t = 20.
    after = r["MV"][np.searchsorted(r["time"], 17.5)]
    assert after == pytest.approx(84 - 26.72)
    assert first_move(r[r["time"] > 17.5], after) == pytest.approx(20.0)


def test_small_step_vendor_moves_at_9_and_others_never(fmu):
    _, _, r = simulate("smallStep", suite.VALVE_BY_NAME["vendor"])
    assert first_move(r, 50.0) == pytest.approx(9.0)
    assert r["MV"][np.searchsorted(r["time"], 9.5)] == pytest.approx(50.065)
    for name in ("nominal", "rough"):
        _, _, r = simulate("smallStep", suite.VALVE_BY_NAME[name])
        assert np.all(r["MV"] == 50.0), name


def test_response_time_nominal_moves_at_24_rough_never(fmu):
    _, _, r = simulate("responseTime", suite.VALVE_BY_NAME["nominal"])
    assert first_move(r, 50.0) == pytest.approx(24.0)
    assert r["MV"][np.searchsorted(r["time"], 24.5)] == pytest.approx(88.8 - 26.72)
    _, _, r = simulate("responseTime", suite.VALVE_BY_NAME["rough"])
    assert np.all(r["MV"] == 50.0), "OP clamped at 100 is only 50 away"


def test_fig5_reversal_revised_holds(fmu):
    valve = suite.REVERSAL_VALVE
    t, op = suite.reversal()
    r = run(t, op, valve.fs, valve.fd, model=1)
    at_top = r["MV"][np.searchsorted(r["time"], 2.0 + 1.5 * suite.STEP)]
    assert at_top == pytest.approx(40 - 15)
    after_drop = r["time"] > 2.0 + 1.5 * suite.STEP
    assert np.all(np.abs(r["MV"][after_drop] - at_top) < TOL)
