"""The loops a sweep draws: one documented distribution, one loop per (seed, index).

Loop i of a sweep with seed s draws everything from numpy's generator seeded by
SeedSequence([s, i]), so a loop is the same whatever the partitioning, the worker or the order.
Ts = 1 s. Per loop:

- valve: one of the five models (equally likely); 15 % of the loops have no stiction
  (S = J = 0, the negatives a detector needs); otherwise S log-uniform in 0.2-10 % of travel and
  J / S uniform in 0-1 (fs = (S + J) / 2, fd = (S - J) / 2);
- process: 75 % first order plus dead time, gain K log-uniform 0.5-3, time constant log-uniform
  5-60 s; 25 % integrating, k' log-uniform 0.005-0.05 (PV %/s per % of travel); dead time
  1-15 s (whole samples) for both;
- controller: PI tuned by SIMC with the closed-loop time constant tc = theta x uniform 1-3
  (first order: kc = tau / (K (tc + theta)), Ti = min(tau, 4 (tc + theta)); integrating:
  kc = 1 / (k' (tc + theta)), Ti = 4 (tc + theta)), conditional integration against wind-up;
- load: an AR(1) disturbance at the process input (% of travel), standard deviation sigma_load
  log-uniform 0.05-5 %, time constant uniform 10-100 s, started in its stationary state;
- measurement noise on PV: white, standard deviation log-uniform 0.01-0.5 (PV units);
- operating point: OP0 uniform 30-70 %; the first-order process starts at rest at PV = K OP0,
  the integrating one at PV 50 with its balance at OP0;
- set point: 1-3 steps at times uniform in 5-45 % of the record, each +-2-8 % of travel in OP
  terms (K times that in PV for a first-order process, keeping the steady OP in 10-90 %;
  +-2-8 PV units for an integrating one). The second half of the record has a constant SP:
  the labels are read there.
"""

from dataclasses import asdict, dataclass
import math

import numpy as np

from .. import MODELS

TS = 1.0
NO_STICTION_SHARE = 0.15
INTEGRATING_SHARE = 0.25


def _log_uniform(rng, low, high):
    return float(math.exp(rng.uniform(math.log(low), math.log(high))))


@dataclass(frozen=True)
class LoopSpec:
    """One loop: its truth (the labels) and everything needed to simulate it."""

    loop: int
    model: str
    S: float
    J: float
    process: str  # "fopdt" or "integrating"
    gain: float  # K, or k' for an integrating process
    time_constant: float  # s (nan for an integrating process)
    dead_time: int  # samples
    tc: float
    kc: float
    ti: float
    sigma_load: float
    load_time_constant: float
    noise_sd: float
    op0: float
    pv0: float

    @property
    def fs(self):
        return (self.S + self.J) / 2

    @property
    def fd(self):
        return (self.S - self.J) / 2

    @property
    def J_over_sigma_load(self):
        return self.J / self.sigma_load

    def difference_equation(self):
        """(pole, gain, offset) of y_k+1 = pole y_k + gain u_(k-delay) + offset."""
        if self.process == "integrating":
            return 1.0, self.gain * TS, -self.gain * TS * self.op0
        pole = math.exp(-TS / self.time_constant)
        return pole, self.gain * (1.0 - pole), 0.0

    def controller(self):
        """(kc, ki): ki = kc Ts / Ti, the integral gain per sample."""
        return self.kc, self.kc * TS / self.ti

    def as_row(self):
        row = asdict(self)
        row.update(fs=self.fs, fd=self.fd, J_over_sigma_load=self.J_over_sigma_load)
        return row


@dataclass(frozen=True)
class Drive:
    """The per-sample signals: set point, load (at the process input) and measurement noise."""

    sp: np.ndarray
    load: np.ndarray
    noise: np.ndarray


def simc(integrating, gain, time_constant, dead_time, tc):
    """(kc, Ti) of the PI by SIMC (Skogestad, J. Process Control 13, 2003, 291-309) for a
    first-order process (gain K, time constant and dead time in s) or an integrating one (gain
    k'), with the closed-loop time constant tc."""
    if integrating:
        return 1.0 / (gain * (tc + dead_time)), 4.0 * (tc + dead_time)
    return time_constant / (gain * (tc + dead_time)), min(time_constant, 4.0 * (tc + dead_time))


def generator(seed, index):
    return np.random.default_rng(np.random.SeedSequence([seed, index]))


def draw(seed, index, samples):
    """Loop `index` of the sweep `seed`: (LoopSpec, Drive)."""
    rng = generator(seed, index)
    model = MODELS[int(rng.integers(len(MODELS)))]
    if rng.uniform() < NO_STICTION_SHARE:
        s = j = 0.0
    else:
        s = _log_uniform(rng, 0.2, 10.0)
        j = s * float(rng.uniform(0.0, 1.0))
    integrating = rng.uniform() < INTEGRATING_SHARE
    dead_time = int(rng.integers(1, 16))
    tc = dead_time * TS * float(rng.uniform(1.0, 3.0))
    op0 = float(rng.uniform(30.0, 70.0))
    if integrating:
        gain = _log_uniform(rng, 0.005, 0.05)
        time_constant = math.nan
        pv0 = 50.0
    else:
        gain = _log_uniform(rng, 0.5, 3.0)
        time_constant = _log_uniform(rng, 5.0, 60.0)
        pv0 = gain * op0
    kc, ti = simc(integrating, gain, time_constant, dead_time * TS, tc)
    sigma_load = _log_uniform(rng, 0.05, 5.0)
    load_time_constant = float(rng.uniform(10.0, 100.0))
    noise_sd = _log_uniform(rng, 0.01, 0.5)
    spec = LoopSpec(loop=index, model=model, S=s, J=j,
                    process="integrating" if integrating else "fopdt", gain=gain,
                    time_constant=time_constant, dead_time=dead_time, tc=tc, kc=kc, ti=ti,
                    sigma_load=sigma_load, load_time_constant=load_time_constant,
                    noise_sd=noise_sd, op0=op0, pv0=pv0)
    return spec, Drive(sp=_set_point(rng, spec, samples), load=_load(rng, spec, samples),
                       noise=rng.normal(0.0, noise_sd, samples))


def _set_point(rng, spec, samples):
    steps = int(rng.integers(1, 4))
    times = np.sort(rng.integers(int(0.05 * samples), int(0.45 * samples), steps))
    sp = np.full(samples, spec.pv0)
    op = spec.op0
    level = spec.pv0
    for time in times:
        size = float(rng.uniform(2.0, 8.0)) * (1.0 if rng.uniform() < 0.5 else -1.0)
        if spec.process == "integrating":
            level += size
        else:
            if not 10.0 <= op + size <= 90.0:
                size = -size
            op += size
            level = spec.gain * op
        sp[time:] = level
    return sp


def _load(rng, spec, samples):
    """AR(1) with the stationary standard deviation sigma_load, started from its stationary
    distribution."""
    pole = math.exp(-TS / spec.load_time_constant)
    innovation_sd = spec.sigma_load * math.sqrt(1.0 - pole * pole)
    shocks = rng.normal(0.0, innovation_sd, samples)
    from scipy.signal import lfilter

    start = float(rng.normal(0.0, spec.sigma_load))
    # load_k = pole load_k-1 + shock_k, from load_-1 = start.
    load, _ = lfilter([1.0], [1.0, -pole], shocks, zi=[pole * start])
    return load
