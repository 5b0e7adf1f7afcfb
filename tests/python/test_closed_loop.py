"""The closed loop of python/closed_loop.py: PI controller, the packaged FMU in fmpy, FOPDT
process. Stiction makes the nominal and rough valves cycle and leaves the ideal valve still;
the cycle is the one the revised model predicts (the same loop around the plain-Python
reference of SPEC section 2), and its period and amplitude are where stick-slip says."""

import numpy as np
import pytest

from isa import loop, suite

SETTINGS = loop.Loop()
STICKY = [suite.VALVE_BY_NAME["nominal"], suite.VALVE_BY_NAME["rough"]]


@pytest.fixture(scope="module")
def traces(fmu):
    valves = STICKY + [suite.Valve("ideal", 0.0, 0.0)]
    return {v.name: (v, loop.run_fmu(v.fs, v.fd, SETTINGS)) for v in valves}


@pytest.mark.parametrize("name", ["nominal", "rough", "ideal"])
def test_loop_with_the_fmu_is_the_loop_the_model_predicts(traces, name):
    valve, trace = traces[name]
    expected = loop.run_reference(valve.fs, valve.fd, SETTINGS)
    for signal in ("MV", "PV", "OP"):
        worst = np.max(np.abs(trace[signal] - expected[signal]))
        assert worst < 1e-9, f"{signal}: max deviation {worst}"


@pytest.mark.parametrize("name", ["nominal", "rough"])
def test_sticky_valves_cause_a_limit_cycle(traces, name):
    valve, trace = traces[name]
    period, amplitude = loop.cycle(trace)
    assert period is not None, "a sustained oscillation"
    # Every slip moves the stem by at least the jump J = fs - fd, so PV swings by at least J.
    jump = valve.fs - valve.fd
    assert jump / 2 <= amplitude <= jump, f"PV amplitude {amplitude}"
    # The stick-slip estimate leaves out the moving time and the process lag: a lower bound,
    # and the lag (tau = 10 s, theta = 2 s) adds well under a third to it here.
    estimate = loop.stick_slip_estimate(valve.fs, valve.fd, amplitude, SETTINGS)
    assert estimate <= period <= 1.3 * estimate, f"period {period}, estimate {estimate}"
    # The stem sits still most of the time: stick-slip, not a smooth oscillation.
    late = trace["time"] >= SETTINGS.stop / 2
    still = np.mean(np.abs(np.diff(trace["MV"][late])) < 1e-12)
    assert still > 0.8, f"MV still {still:.0%} of the time"
    # The same period in OP and MV: one cycle of the loop.
    for signal in ("OP", "MV"):
        other, _ = loop.cycle(trace, signal)
        assert other == pytest.approx(period, rel=0.02), signal


def test_the_ideal_valve_settles_on_the_set_point(traces):
    _, trace = traces["ideal"]
    period, amplitude = loop.cycle(trace)
    assert period is None
    late = trace["time"] >= SETTINGS.stop / 2
    assert np.max(np.abs(trace["PV"][late] - SETTINGS.setpoint)) < 1e-6
