"""Random sticky closed loops for the loop-fit study (issue 12): plain Python, apart from the
Rust code. A PI controller tuned by SIMC, the revised valve (`reference.RevisedValve`) and a
first-order-plus-dead-time process sampled every ts = 1 s, with load noise on PV and a set-point
step. Each loop's record is OP and PV; the truth is S and J."""

from dataclasses import dataclass

import numpy as np

from .reference import RevisedValve


@dataclass(frozen=True)
class StickyLoop:
    s: float
    j: float
    gain: float
    time_constant: float
    dead_time: int
    load_sd: float

    @property
    def fs(self):
        return (self.s + self.j) / 2

    @property
    def fd(self):
        return (self.s - self.j) / 2


def draw(rng):
    """S in 1-10 %, J/S in 0.2-1, K in 0.5-2, tau in 5-50 s, theta in 1-10 s, load noise."""
    s = rng.uniform(1.0, 10.0)
    return StickyLoop(s=s, j=s * rng.uniform(0.2, 1.0), gain=rng.uniform(0.5, 2.0),
                      time_constant=rng.uniform(5.0, 50.0), dead_time=int(rng.integers(1, 11)),
                      load_sd=rng.uniform(0.01, 0.1))


def simulate(loop, rng, samples=3000, ts=1.0, measurement_sd=0.0, integrating=False):
    """(op, pv) of the loop: SIMC PI (tc = theta), a set-point step 40 -> 50 % at 100 s; with
    white measurement noise of `measurement_sd` on the PV the controller and the record see;
    `integrating`: PV[k + 1] = PV[k] + K ts / tau (MV[k - theta] - 40) (a level; K / tau per
    second, balanced at MV = 40 %)."""
    tc = loop.dead_time * ts
    if integrating:
        slope = loop.gain / loop.time_constant
        kc = 1.0 / (slope * (tc + loop.dead_time * ts))
        ti = 4 * (tc + loop.dead_time * ts)
        balance = 40.0
    else:
        kc = loop.time_constant / (loop.gain * (tc + loop.dead_time * ts))
        ti = min(loop.time_constant, 4 * (tc + loop.dead_time * ts))
        balance = 40.0 / loop.gain
    a = np.exp(-ts / loop.time_constant)
    valve = RevisedValve(balance, loop.fs, loop.fd)
    pv = 40.0
    mv_history = [valve.x] * (loop.dead_time + 1)
    integral = balance
    load = 0.0
    ops, pvs = [], []
    for k in range(samples):
        sp = 40.0 if k < 100 else 50.0
        measured = pv + (rng.normal(0.0, measurement_sd) if measurement_sd else 0.0)
        error = sp - measured
        op = kc * error + integral
        if 0.0 < op < 100.0:  # anti-windup: integrate only while OP is not saturated
            integral += kc * ts / ti * error
        op = min(max(op, 0.0), 100.0)
        mv = valve.sample(op)
        ops.append(op)
        pvs.append(measured)
        mv_history.append(mv)
        load = 0.95 * load + rng.normal(0.0, loop.load_sd)
        moved = mv_history[-1 - loop.dead_time]
        if integrating:
            pv = pv + slope * ts * (moved - balance) + load
        else:
            pv = a * pv + loop.gain * (1 - a) * moved + load
    return np.array(ops), np.array(pvs)


def oscillates(loop, samples=3000):
    """Whether the loop cycles without its load noise (PV still moving over the last third):
    the stick-slip limit cycle the fit looks for."""
    quiet = StickyLoop(loop.s, loop.j, loop.gain, loop.time_constant, loop.dead_time, 0.0)
    _, pv = simulate(quiet, np.random.default_rng(0), samples=samples)
    return float(np.ptp(pv[-samples // 3:])) > 0.1


def study(count=50, seed=1):
    """[(loop, oscillates, fit)] for `count` random loops (each fitted by fit_loop)."""
    from stictionvalve.loop import fit_loop

    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        loop = draw(rng)
        op, pv = simulate(loop, rng)
        out.append((loop, oscillates(loop), fit_loop(op, pv, 1.0, grid=17, zooms=4)))
    return out
