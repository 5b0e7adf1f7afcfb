"""The ISA test suite of SPEC section 3: valves, OP signals on the communication grid."""

from dataclasses import dataclass

import numpy as np

from .reference import NAMES

STEP = 0.01  # communication step h, s


@dataclass(frozen=True)
class Valve:
    name: str
    fs: float
    fd: float


VALVES = (
    Valve("vendor", 0.835, 0.835),
    Valve("nominal", 32.22, 26.72),
    Valve("rough", 50.42, 41.82),
)

VALVE_BY_NAME = {v.name: v for v in VALVES}


def grid(duration):
    """Times 0, h, 2h, ... duration as n*h, exactly the times fmpy steps at."""
    n = int(round(duration / STEP))
    return np.arange(n + 1) * STEP


def staircase(t, start, levels_at):
    """OP that is `start` until the first switch; `levels_at` is a list of (time, level)."""
    op = np.full_like(t, start, dtype=float)
    for switch_time, level in levels_at:
        # Steps happen exactly at whole seconds: at t = n the new level applies.
        op[t >= switch_time - STEP / 2] = level
    return op


def dynamic():
    t = grid(10.0)
    return t, np.interp(t, [0, 4, 5, 9, 10], [0, 100, 100, 0, 0])


def ramp_pause():
    """+20 % in 1 s, hold 1 s, up to 100 at t = 10; then -20 % in 1 s, hold 1 s, to 0 at t = 20."""
    t = grid(20.0)
    times, levels = [0.0], [0.0]
    for k in range(5):
        times += [2 * k + 1, 2 * k + 2]
        levels += [20 * (k + 1)] * 2
    for k in range(5):
        times += [10 + 2 * k + 1, 10 + 2 * k + 2]
        levels += [100 - 20 * (k + 1)] * 2
    return t, np.interp(t, times, levels)


def baseline():
    """From 50: +2 % every second up to 90 (t = 20), then -2 % per second back to 50 (t = 40)."""
    t = grid(40.0)
    steps = [(n, 50 + 2 * n) for n in range(1, 21)]
    steps += [(20 + n, 90 - 2 * n) for n in range(1, 21)]
    return t, staircase(t, 50.0, steps)


def small_step():
    """From 50: +0.1 % a second to 51.7 (t = 17), back to 50 (t = 34); the cycle twice (68 s)."""
    t = grid(68.0)
    steps = []
    for cycle in range(2):
        t0 = 34 * cycle
        steps += [(t0 + n, 50 + 0.1 * n) for n in range(1, 18)]
        steps += [(t0 + 17 + n, 51.7 - 0.1 * n) for n in range(1, 18)]
    return t, staircase(t, 50.0, steps)


RESPONSE_STEPS = (0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50)


def response_time():
    """From 50: at t = 3, 6, ..., 27 s a further step of 0.1 ... 50 % (to 138.8); 30 s."""
    t = grid(30.0)
    levels = 50 + np.cumsum(RESPONSE_STEPS)
    return t, staircase(t, 50.0, [(3 * (k + 1), lv) for k, lv in enumerate(levels)])


def reversal():
    """Li 2015 Fig. 5: OP ramps 0 -> 40 over 0-2 s, then drops to 0 at once and holds (4 s)."""
    t = grid(4.0)
    op = np.where(t <= 2.0 + STEP / 2, 20.0 * t, 0.0)
    return t, op


TESTS = {
    "dynamic": dynamic,
    "rampPause": ramp_pause,
    "baseline": baseline,
    "smallStep": small_step,
    "responseTime": response_time,
}

REVERSAL_VALVE = Valve("fig5", 30.0, 15.0)

MODELS = NAMES  # code -> name, from the one table in reference.py


def cases():
    """The 15 ISA cases as (test name, valve)."""
    return [(test, valve) for test in TESTS for valve in VALVES]
