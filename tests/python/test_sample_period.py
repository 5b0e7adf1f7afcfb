"""The sample period Ts in fmpy, at its default (0.01 s; nothing here sets it): an OP that the
master describes exactly (a staircase held between steps, or a piecewise-linear ramp given with
its derivative) gives the same MV at the sample instants whether the master steps 0.001 s,
0.01 s, 0.1 s or unevenly, with its time accumulated step by step (t += h, which drifts from
the exact multiples), and that MV is the plain-Python reference fed with OP at the instants
n Ts."""

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from isa import reference, suite
from isa.importers import VR_FD, VR_FS, VR_MV, VR_OP, fmpy_slave
from isa.simulate import FMU

TS = 0.01  # the FMU's default sample period (checked below)
VR_TS = 7
STOP = 10.0


def test_the_default_sample_period_is_ten_milliseconds(fmu):
    ts = next(v for v in read_model_description(str(fmu)).modelVariables if v.name == "Ts")
    assert float(ts.start) == TS
DYNAMIC_KINKS = ([0.0, 4.0, 5.0, 9.0, 10.0], [0.0, 100.0, 100.0, 0.0, 0.0])


def dynamic_op(t):
    """The ISA dynamic test as the piecewise-linear function it is."""
    return np.interp(t, *DYNAMIC_KINKS)


def dynamic_slope(t):
    """dOP/dt on the segment that starts at t."""
    return 25.0 if t < 4.0 - 1e-9 else (-25.0 if 5.0 - 1e-9 <= t < 9.0 - 1e-9 else 0.0)


def staircase(t):
    """+2 % at every whole second from 50, 5 s long; the level set at n applies from n on."""
    return 50.0 + 2.0 * np.floor(np.asarray(t) + 1e-9)


def fmpy_run(signal, h, fs, fd):
    """fmpy's own master: records after every step of h, OP from the table, held over a step."""
    result = simulate_fmu(
        str(FMU), start_time=0.0, stop_time=STOP, output_interval=h, input=signal,
        start_values={"fs": fs, "fd": fd}, output=["MV"])
    return result["time"], result["MV"]


def at_tenths(time, mv):
    """MV at t = 0.1, 0.2, ..., 10 (every master above records there)."""
    wanted = np.round(np.arange(1, 101) * 0.1, 9)
    index = {round(t, 9): i for i, t in enumerate(time)}
    return np.array([mv[index[t]] for t in wanted])


UNEVEN = (0.03, 0.05, 0.02)


def stepped_run(op, slope, fs, fd, steps):
    """A hand-written fmpy FMU2Slave master taking the steps in turn (each cycle ends on a tenth)
    that sets OP and, when `slope` is given, dOP/dt at each communication point. Its time is
    the running sum of its steps: after 10 s of 0.001 s steps it is off 10.0 by rounding."""
    slave = fmpy_slave()
    try:
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.setReal([VR_FS, VR_FD, VR_OP], [fs, fd, float(op(0.0))])
        slave.exitInitializationMode()
        t, k, recorded = 0.0, 0, {}
        while t < STOP - 1e-9:
            h = steps[k % len(steps)]
            slave.setReal([VR_OP], [float(op(t))])
            if slope is not None:
                slave.setRealInputDerivatives([VR_OP], [1], [slope(t)])
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t, k = t + h, k + 1
            recorded[round(t, 9)] = slave.getReal([VR_MV])[0]
        slave.terminate()
    finally:
        slave.freeInstance()
    return np.array([recorded[round(n * 0.1, 9)] for n in range(1, 101)])


def expected_at_tenths(op_at_instants, fs, fd):
    """The reference on OP at the instants n Ts, read at every tenth."""
    instants = np.arange(0, round(STOP / TS) + 1) * TS
    mv = reference.revised(list(op_at_instants(instants)), fs, fd)
    return np.array(mv)[10::10]


@pytest.mark.parametrize("valve", suite.VALVES, ids=lambda v: v.name)
def test_ramp_with_derivatives_is_independent_of_the_step(fmu, valve):
    # fmpy's own simulate_fmu cannot be the master here: with set_input_derivatives=True
    # fmpy 0.3.32 fails for one input ("Can only assign sequence of same size": it sizes the
    # derivative buffer for 9 inputs), and it would give the slope of the segment before a kink
    # at the kink itself, not the one the step is about to follow.
    expected = expected_at_tenths(dynamic_op, valve.fs, valve.fd)
    assert np.ptp(expected) > 50, "the valve moves"
    for steps in ((0.001,), (0.01,), (0.1,), UNEVEN):
        mv = stepped_run(dynamic_op, dynamic_slope, valve.fs, valve.fd, steps)
        assert np.max(np.abs(mv - expected)) < 1e-9, f"steps {steps}"


@pytest.mark.parametrize("valve", suite.VALVES[:2], ids=lambda v: v.name)
def test_held_staircase_is_independent_of_the_step(fmu, valve):
    # The sample at an instant on a step's end sees the level held over that step: the left
    # limit. Duplicate time points make fmpy treat each jump as an input event.
    edges = np.arange(0, 11)
    t = np.repeat(edges, 2)[1:]
    v = np.repeat(staircase(edges[:-1]), 2)
    signal = np.array(list(zip(t, v)), dtype=[("time", float), ("OP", float)])
    expected = expected_at_tenths(lambda s: staircase(np.maximum(s - 1e-6, 0.0)),
                                  valve.fs, valve.fd)
    for h in (0.001, 0.01, 0.1):
        mv = at_tenths(*fmpy_run(signal, h, valve.fs, valve.fd))
        assert np.max(np.abs(mv - expected)) < 1e-9, f"h = {h}"
    mv = stepped_run(staircase, None, valve.fs, valve.fd, UNEVEN)
    assert np.max(np.abs(mv - expected)) < 1e-9, "uneven steps"


def test_an_hour_in_one_step_with_op_held(fmu):
    valve = suite.VALVE_BY_NAME["nominal"]
    slave = fmpy_slave()
    try:
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.setReal([VR_FS, VR_FD, VR_OP], [valve.fs, valve.fd, 10.0])
        slave.exitInitializationMode()
        slave.setReal([VR_OP], [60.0])
        slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=3600.0)
        # 50 of pent-up command > fs: breaks away to 60 - fd and sticks for the rest of the hour.
        assert slave.getReal([VR_MV])[0] == pytest.approx(60.0 - valve.fd, abs=1e-12)
        slave.setReal([VR_OP], [61.0])
        slave.doStep(currentCommunicationPoint=3600.0, communicationStepSize=TS)
        assert slave.getReal([VR_MV])[0] == pytest.approx(60.0 - valve.fd, abs=1e-12)
    finally:
        slave.freeInstance()


def test_ts_equal_to_the_step_is_the_per_step_sampling(fmu):
    # Ts = h = 0.01 s samples at t + h the OP held from t: exactly what Ts = 0 does.
    valve = suite.VALVE_BY_NAME["nominal"]
    t, op = suite.TESTS["baseline"]()
    signal = np.array(list(zip(t, op)), dtype=[("time", float), ("OP", float)])
    runs = [simulate_fmu(str(fmu), stop_time=float(t[-1]), output_interval=suite.STEP,
                         input=signal, output=["MV"],
                         start_values={"fs": valve.fs, "fd": valve.fd, "Ts": ts})["MV"]
            for ts in (0.0, suite.STEP)]
    assert np.array_equal(runs[0], runs[1])
