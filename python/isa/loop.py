"""A flow loop as control engineers build it around the valve: a PI controller, the valve and a
first-order-plus-dead-time process, advanced together with one communication step h.

At t_k the controller reads y_k and sets OP_k; the valve's doStep(t_k, h) takes its samples at
the multiples of its sample period Ts in (t_k, t_k + h] with OP_k held (h = 0.1 s, Ts = 0.01 s:
ten samples) and ends at MV_{k+1}; over (t_k, t_k+1] the process sees the MV the valve held,
MV_k, delayed by the dead time, and is integrated exactly for an input held over the step
(zero-order hold). A master whose step is coarser than Ts thus holds OP for several samples:
the valve can stick in mid-step, which it could not with one sample per step.
"""

from dataclasses import dataclass
import math

import numpy as np

from .importers import VR_FD, VR_FS, VR_MODEL, VR_MV, VR_OP, VR_TS, fmpy_slave
from .reference import RevisedValve


@dataclass(frozen=True)
class Loop:
    gain: float = 1.0          # process gain K, flow % per valve %
    time_constant: float = 10.0  # tau, s
    dead_time: float = 2.0     # theta, s
    kc: float = 1.0            # controller gain
    ti: float = 5.0            # integral time, s
    h: float = 0.1             # communication step, s
    ts: float = 0.01           # the valve's sample period (the FMU's default), s
    # From 40 % to 53 %: the rough valve (fs = 50.42) can only break away from a stem position
    # more than fs from one end of OP's 0-100 % range, so the loop must work away from 50 %.
    start: float = 40.0        # steady state before the set-point step, %
    setpoint: float = 53.0     # set point after t_step, %
    t_step: float = 10.0       # s
    stop: float = 2000.0       # s


class FmuValve:
    """The packaged FMU in fmpy, one doStep per call."""

    def __init__(self, op0, fs, fd, h, ts, model=1):
        self.slave = fmpy_slave(name="loop-valve")
        self.h, self.t = h, 0.0
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        self.slave.setReal([VR_FS, VR_FD, VR_OP, VR_TS], [fs, fd, op0, ts])
        self.slave.setInteger([VR_MODEL], [model])
        self.slave.exitInitializationMode()
        self.x = self.slave.getReal([VR_MV])[0]

    def sample(self, op):
        self.slave.setReal([VR_OP], [op])
        self.slave.doStep(currentCommunicationPoint=self.t, communicationStepSize=self.h)
        self.t += self.h
        self.x = self.slave.getReal([VR_MV])[0]
        return self.x

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()


def simulate(valve, loop=Loop()):
    """Runs the loop; `valve` has .x (MV now) and .sample(op) -> MV after the sample."""
    n = int(round(loop.stop / loop.h))
    delay = int(round(loop.dead_time / loop.h))
    a = math.exp(-loop.h / loop.time_constant)
    t = np.arange(n + 1) * loop.h
    y, op, mv, sp = (np.zeros(n + 1) for _ in range(4))
    # Start in steady state: y = K MV, and the integral holds the OP that keeps it there.
    y[0] = loop.start
    mv_history = [valve.x] * (delay + 1)
    integral = valve.x / loop.kc
    for k in range(n + 1):
        sp[k] = loop.setpoint if t[k] >= loop.t_step - 1e-9 else loop.start
        error = sp[k] - y[k]
        unlimited = loop.kc * (error + integral)
        # The controller's output is limited to the valve's travel, and its integral stops
        # while that limit holds against the error (anti-windup by conditional integration).
        op[k] = min(max(unlimited, 0.0), 100.0)
        mv[k] = valve.x
        if k == n:
            break
        if op[k] == unlimited or (unlimited > 100.0) != (error > 0):
            integral += error * loop.h / loop.ti
        mv_history.append(valve.x)
        delayed = mv_history[-1 - delay]
        y[k + 1] = a * y[k] + (1 - a) * loop.gain * delayed
        valve.sample(op[k])
    return {"time": t, "setpoint": sp, "PV": y, "OP": op, "MV": mv}


def run_fmu(fs, fd, loop=Loop(), model=1):
    start_op = loop.start / loop.gain
    valve = FmuValve(start_op, fs, fd, loop.h, loop.ts, model)
    try:
        return simulate(valve, loop)
    finally:
        valve.close()


class HeldSamples:
    """A reference valve sampled h / Ts times per communication step with OP held."""

    def __init__(self, valve, samples_per_step):
        self.valve, self.n = valve, samples_per_step

    @property
    def x(self):
        return self.valve.x

    def sample(self, op):
        for _ in range(self.n):
            self.valve.sample(op)
        return self.valve.x


def run_reference(fs, fd, loop=Loop()):
    samples_per_step = int(round(loop.h / loop.ts))
    valve = HeldSamples(RevisedValve(loop.start / loop.gain, fs, fd), samples_per_step)
    return simulate(valve, loop)


def cycle(trace, signal="PV", settle=0.5):
    """Period and amplitude (half the peak-to-peak) of `signal` over the last part of the run.

    The period is the mean spacing of upward crossings of the middle of its range; None when
    there are fewer than three or the swing is below 0.05 % (no cycle worth the name).
    """
    t, v = trace["time"], trace[signal]
    keep = t >= t[-1] * settle
    t, v = t[keep], v[keep]
    amplitude = (v.max() - v.min()) / 2
    centre = (v.max() + v.min()) / 2
    up = np.where((v[:-1] < centre) & (v[1:] >= centre))[0]
    sustained = len(up) >= 3 and amplitude >= 0.05
    period = float(np.mean(np.diff(t[up]))) if sustained else None
    return period, float(amplitude)


def stick_slip_estimate(fs, fd, amplitude, loop=Loop()):
    """The period a stick-slip cycle should have, from the valve's parameters alone.

    While the valve sticks the process settles and the error is about the PV amplitude a, so
    the PI output ramps at Kc a / Ti; to reverse the valve it must travel S = fs + fd (from fd
    ahead of the stem to fs behind it). Twice that is the period: T = 2 S Ti / (Kc a). It leaves
    out the time spent moving and the process lag, so it is a lower estimate.
    """
    return 2 * (fs + fd) * loop.ti / (loop.kc * amplitude)
