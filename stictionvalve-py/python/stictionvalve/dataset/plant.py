"""Synthetic records that look like plant historian exports: the sweep's loops (`distribution`)
with what real records carry, each artefact a labelled, documented option.

A plant record of loop i (seed s) starts from `distribution.draw(s, i, ...)`, so the valve,
process, controller, load and noise are the sweep's; what is added is drawn from its own
generator, SeedSequence([s, i, 1]), so the sweep's own loops and bytes do not change. The loop
is simulated at the sweep's 1 s by the Rust core, then read as a historian would:

- `every`: the historian keeps one sample in `every` (1-60 s sampling of a 1 s loop);
- `compression`: a dead-band (boxcar) compression: a new value is stored only when it differs
  from the last stored one by more than `compression` times PV's standard deviation (OP by the
  same share of its own), and the export holds the last stored value, so samples repeat;
- `quantum`: PV rounded to multiples of `quantum` (PV units): a coarse transmitter or A/D;
- `sp_steps=False`: the set point stays where the loop starts (the sweep steps it 1-3 times in
  the first half): a loop recorded in steady operation;
- `cascade`: the set point is a secondary's, moving on every sample (an AR(1) walk of the
  primary's output, 2 % of the PV scale), instead of the sweep's few steps;
- `external`: an oscillating load from outside the loop, (amplitude in % of travel, period in s;
  a period of None is drawn uniform in 12-120 samples of the record), added to the sweep's load
  at the process input: the case a detector must not call stiction; `external_shape` is its
  wave (`external_load`): "sine", "triangle" (a load that ramps up and down, an upstream level)
  or "square" (an upstream sticky valve's slips, through a lag of a tenth of the period: the
  look-alike that OP and PV alone cannot always tell from stiction);
- `lag`: a first-order lag of `lag` seconds between the process and PV (a transmitter's damping,
  a thermowell, a second tank), inside the loop, so the controller sees it too: plant loops
  are seldom first order, and a second lag rounds PV's square wave towards a sine. The PI is
  tuned for the loop it has (`tuned_for_lag`), as its own step test would tune it: tuned for
  the first-order process alone, most such loops were unstable and cycled between OP's limits;
- `fault`: `"dead"` (PV constant at a tiny value from the start, a failed transmitter) or
  `"frozen"` (PV holds its value from the middle of the record on).

`friction=(S, J)` sets the valve's bands (a benchmark's sticky loops that cycle);
`stiction=False` makes the valve linear (S = J = 0) whatever the draw said, so a benchmark can
choose its share of negatives; `stiction=True` keeps the drawn friction, or draws one from the
sweep's range when the draw had none.
"""

from dataclasses import dataclass, replace
import math

import numpy as np
from scipy.signal import lfilter

from .._native import simulate_loop
from .distribution import TS, draw, simc


@dataclass(frozen=True)
class Artefacts:
    every: int = 1
    compression: float = 0.0
    quantum: float = 0.0
    cascade: bool = False
    external: tuple = None  # (amplitude % of travel, period s)
    external_shape: str = "sine"  # or "triangle", "square" (`external_load`)
    fault: str = None  # "dead" or "frozen"
    sp_steps: bool = True  # the sweep's set-point steps; False: SP constant at PV's start
    lag: float = 0.0  # s, the measurement's lag (0: none)


@dataclass(frozen=True)
class PlantRecord:
    """A record as a historian would export it, and its truth."""

    time: np.ndarray  # s
    op: np.ndarray
    pv: np.ndarray
    sp: np.ndarray
    pv_true: np.ndarray  # PV at the historian's sampling before compression, rounding, faults
    ts: float
    spec: object  # the LoopSpec (S, J, process, ...)
    artefacts: Artefacts
    mv: np.ndarray = None  # the valve's stem position, at the historian's sampling
    stuck: np.ndarray = None

    @property
    def sticky(self):
        return self.spec.S > 0


EXTERNAL_SHAPES = ("sine", "triangle", "square")
# The outside load's period, samples of the record, when none is given: uniform between these.
EXTERNAL_PERIOD_SAMPLES = (12.0, 120.0)


def external_load(amplitude, period, phase, shape, samples, ts=1.0):
    """The outside load of `shape`, amplitude `amplitude`, over `samples` samples `ts` s apart:
    sin(2 pi t / period + phase), the triangle through the same turns, or the square wave of
    the same sign through a first-order lag of time constant period / 10."""
    angle = 2 * math.pi * np.arange(samples) * ts / period + phase
    if shape == "sine":
        return amplitude * np.sin(angle)
    if shape == "triangle":
        return amplitude * (2 / math.pi) * np.arcsin(np.sin(angle))
    if shape == "square":
        pole = math.exp(-ts / (period / 10))
        # Started at its level, as if it had been running before the record.
        square = np.sign(np.sin(angle))
        return amplitude * lfilter([1 - pole], [1, -pole], square,
                                   zi=[pole * square[0]])[0]
    raise ValueError(f"external shape {shape!r} is not one of {', '.join(EXTERNAL_SHAPES)}")


def _extra_generator(seed, index):
    return np.random.default_rng(np.random.SeedSequence([seed, index, 1]))


def plant_record(seed, index, samples=751, artefacts=Artefacts(), stiction=None,
                 friction=None, controller_gain=1.0):
    """Loop `index` of sweep `seed` as a plant record of `samples` samples; `friction`
    (S, J) replaces the drawn valve's; `controller_gain` multiplies the PI controller's gain
    (its integral time kept): above 1 the loop is tuned aggressively, and near its gain
    margin (`gain_margin`) it rings on its own noise, the oscillation that is not stiction
    and that Horch's test was made to tell apart."""
    every = int(artefacts.every)
    if every < 1:
        raise ValueError(f"every = {every} must be >= 1")
    fine = samples * every
    spec, drive = draw(seed, index, fine)
    rng = _extra_generator(seed, index)
    if stiction is False:
        spec = replace(spec, S=0.0, J=0.0)
    elif stiction is True and spec.S == 0:
        s = math.exp(rng.uniform(math.log(0.2), math.log(10.0)))
        spec = replace(spec, S=s, J=s * float(rng.uniform(0.0, 1.0)))
    if friction is not None:
        spec = replace(spec, S=float(friction[0]), J=float(friction[1]))
    load = drive.load
    if artefacts.external is not None:
        amplitude, period = artefacts.external
        if period is None:
            period = float(rng.uniform(*EXTERNAL_PERIOD_SAMPLES)) * every * TS
        phase = float(rng.uniform(0, 2 * math.pi))
        load = load + external_load(amplitude, period, phase, artefacts.external_shape, fine,
                                    TS)
    sp = drive.sp if artefacts.sp_steps else np.full(fine, spec.pv0)
    if artefacts.cascade:
        scale = 0.02 * max(abs(spec.pv0), 1.0)
        walk = np.cumsum(rng.normal(0.0, scale * 0.05, fine))
        sp = sp + walk - walk[0]
    if not (artefacts.lag >= 0 and math.isfinite(artefacts.lag)):
        raise ValueError(f"lag = {artefacts.lag} s must be a finite number >= 0")
    spec = tuned_for_lag(spec, artefacts.lag)
    pole, gain, offset = spec.difference_equation()
    kc, ki = (controller_gain * gain for gain in spec.controller())
    op, pv, mv, stuck = simulate_loop(sp, load, drive.noise, model=spec.model, fs=spec.fs,
                                 fd=spec.fd, pole=pole, gain=gain, offset=offset,
                                 delay=spec.dead_time, kc=kc, ki=ki, op0=spec.op0, y0=spec.pv0,
                                 lag=lag_pole(artefacts.lag))
    op, pv, sp, mv, stuck = op[::every], pv[::every], sp[::every], mv[::every], stuck[::every]
    pv_true = pv
    if artefacts.compression > 0:
        pv = dead_band(pv, artefacts.compression * np.std(pv))
        op = dead_band(op, artefacts.compression * np.std(op))
    if artefacts.quantum > 0:
        pv = np.round(pv / artefacts.quantum) * artefacts.quantum
    if artefacts.fault == "dead":
        pv = np.full_like(pv, 3.5e-44)
    elif artefacts.fault == "frozen":
        pv = pv.copy()
        pv[len(pv) // 2:] = pv[len(pv) // 2]
    elif artefacts.fault is not None:
        raise ValueError(f"fault {artefacts.fault!r} is not a fault: 'dead' or 'frozen'")
    time = np.arange(samples) * TS * every
    return PlantRecord(time=time, op=op, pv=pv, sp=sp, pv_true=pv_true, ts=TS * every, spec=spec,
                       artefacts=artefacts, mv=mv, stuck=stuck)


def lag_pole(lag):
    """The pole, per 1 s sample, of a first-order lag of `lag` seconds (0 for none)."""
    return math.exp(-TS / lag) if lag > 0 else 0.0


def tuned_for_lag(spec, lag):
    """`spec` with its PI tuned for the process measured through a lag of `lag` s: SIMC
    (Skogestad, J. Process Control 13, 2003, 291-309) on the half rule's first-order model,
    the lag adding half of itself to the dead time and half to the time constant (all of it to
    the dead time behind an integrator), and the closed-loop time constant tc kept in its
    ratio to the dead time (the sweep's is 1-15 s). `spec` itself without a lag."""
    if lag <= 0:
        return spec
    dead_time = spec.dead_time * TS
    integrating = spec.process == "integrating"
    effective = dead_time + (lag if integrating else lag / 2)
    time_constant = spec.time_constant + lag / 2  # nan behind an integrator, and unused
    tc = spec.tc * effective / dead_time
    kc, ti = simc(integrating, spec.gain, time_constant, effective, tc)
    return replace(spec, tc=tc, kc=kc, ti=ti)


def gain_margin(spec, lag=0.0):
    """The factor on the controller's gain at which the loop (linear valve) would be at the
    edge of stability: 1 / |L| where the phase of L = C G M reaches -180 degrees, for the
    discrete PI C(z) = kc + ki / (1 - 1/z), process G(z) = gain z^-(delay + 1) / (1 - pole
    / z) and measurement M(z) = (1 - m) / (1 - m / z), m = lag_pole(lag), on a fine grid of
    frequencies."""
    pole, gain, _ = spec.difference_equation()
    kc, ki = spec.controller()
    m = lag_pole(lag)
    omega = np.linspace(1e-4, math.pi, 200_000)
    z = np.exp(1j * omega)
    loop = ((kc + ki / (1 - 1 / z)) * gain * z ** (-(spec.dead_time + 1)) / (1 - pole / z)
            * (1 - m) / (1 - m / z))
    phase = np.unwrap(np.angle(loop))
    crossing = np.flatnonzero(phase <= -math.pi)
    if crossing.size == 0:
        return math.inf
    return float(1.0 / abs(loop[crossing[0]]))


def dead_band(values, band):
    """Boxcar compression: the stored value moves only when the signal leaves the band around
    it; every sample reads the last stored value."""
    out = np.empty_like(values)
    stored = values[0]
    for k, value in enumerate(values):
        if abs(value - stored) > band:
            stored = value
        out[k] = stored
    return out


__all__ = ["Artefacts", "PlantRecord", "dead_band", "gain_margin", "plant_record"]
