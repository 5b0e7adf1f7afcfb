"""A plant record made fit to analyse, and what was found in it on the way (`quality`).

Historian exports are not simulations: their time stamps repeat or skip, their samples are
compressed (the last stored value repeats until the signal leaves a dead band), their PV is
quantised, a transmitter can be dead or glitch (a sample or two far outside the range), OP can
be in another range than 0-100 % (or a fraction of travel, 0-1). Each of these is found,
written into `quality` as a Finding, and either mended (compression: linear interpolation
between the stored points, as Thornhill, Choudhury and Shah, Control Eng. Practice 2004,
recommend for compressed data, with each turn put within the store's band, unless the repeats
are a quantised PV's, which is kept as recorded; irregular stamps: resampled; short gaps and
spikes: interpolated) or reported as the reason the record cannot tell. `UnusableRecord` (a
ValueError) is raised only for input that is not a record at all (wrong shapes, no sample
period).
"""

from dataclasses import dataclass, field

import numpy as np

COMPRESSED_SHARE = 0.3  # repeats above this share are read as historian compression
QUANTISED_LEVELS = 0.1  # fewer distinct values than this share of the samples
# Quantised values lie on a grid: every step between two levels is a whole number of the
# smallest, to within this share of it (a compressed signal holds arbitrary values).
QUANTUM_TOLERANCE = 0.05
# The findings whose mending leaves signals without their noise (`Record.noise_hidden`).
NOISE_HIDING = ("compression", "quantisation")
MOVING_SP_SHARE = 0.3  # a set point that changes on more samples than this moves
MAX_GAP_SHARE = 0.2
MIN_SAMPLES = 100
OP_RANGE_TOLERANCE = 1.0  # % of travel beyond 0-100 still read as percent
# OP at a limit of travel (0 or 100 %, or beyond) on more than SATURATED_SHARE of the samples:
# the controller saturates, and the limits clip its cycle, a nonlinearity of their own that the
# Hammerstein test and the shape figures read as a valve's (loops made unstable by a second
# lag, which cycle between the limits, were called sticky: python/bench/lagged_benchmark.py).
# No sticky cycle of the development seeds' first-order records saturates so.
SATURATED_SHARE = 0.1
# A spike: one or two samples in a row far outside the signal's range (beyond the quartiles by
# SPIKE_FENCE times their spread, past Tukey's far-out fences at 3), and the samples around
# them inside and in agreement: a transmitter's or a link's glitch to its range's end. A slip
# jump or a quantum's flicker stays within the range. More than MAX_SPIKE_SHARE of the samples
# so is not glitches.
SPIKE_FENCE = 5.0
SPIKE_RETURN = 0.1  # the samples around a spike differ by at most this share of its height
MAX_SPIKE_RUN = 2
MAX_SPIKE_SHARE = 0.03


class UnusableRecord(ValueError):
    """Input that is not a record: the message says what and where."""


@dataclass(frozen=True)
class Finding:
    kind: str
    note: str
    value: float = float("nan")

    def as_dict(self):
        return {"kind": self.kind, "note": self.note, "value": self.value}


@dataclass
class Record:
    op: np.ndarray  # % of travel (scaled from op_range when given)
    pv: np.ndarray
    sp: np.ndarray  # None without a set point
    ts: float
    op_in_percent: bool
    quality: list = field(default_factory=list)
    cannot_tell: str = None  # the reason, when the record cannot answer

    @property
    def noise_hidden(self):
        """Whether the mending hid the signals' noise: compression's straight lines between
        stored points, a quantised PV's steps (and the OP the controller made of them)."""
        return any(finding.kind in NOISE_HIDING for finding in self.quality)


def _array(values, name):
    try:
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise UnusableRecord(f"{name} is not numeric: {error}") from None
    if array.ndim != 1:
        raise UnusableRecord(f"{name} must be one-dimensional, not of shape {array.shape}")
    return array


# No measurement is larger; beyond it the spectra's squares overflow (a PV of 1e301 read as "no
# oscillation", with numpy's overflow warnings).
LARGEST_VALUE = 1e100


def _signal(values, name):
    """A signal as `_array`, refused by sample when a value is beyond LARGEST_VALUE."""
    values = _array(values, name)
    beyond = np.flatnonzero(np.isfinite(values) & (np.abs(values) > LARGEST_VALUE))
    if beyond.size:
        k = int(beyond[0])
        raise UnusableRecord(f"{name}[{k}] = {values[k]:.3g} is beyond any measurement (values "
                             f"up to {LARGEST_VALUE:.0e} in size are read)")
    return values


def seconds_of(time):
    """Time stamps (datetime64) as seconds from the first; numbers as they are (seconds)."""
    time = np.asarray(time)
    if np.issubdtype(time.dtype, np.datetime64):
        return (time - time[0]).astype("timedelta64[ns]").astype(np.float64) / 1e9
    return _array(time, "time")


def regular_grid(time, signals, quality):
    """Signals on a regular grid of the median step: repeated stamps dropped (the first kept),
    irregular ones resampled linearly. Refuses stamps that go backwards."""
    steps = np.diff(time)
    if not np.all(np.isfinite(time)):
        bad = int(np.flatnonzero(~np.isfinite(time))[0])
        raise UnusableRecord(f"time[{bad}] = {time[bad]} is not a time")
    backwards = np.flatnonzero(steps < 0)
    if backwards.size:
        k = int(backwards[0]) + 1
        # A local clock set back an hour when daylight saving ends.
        hint = (": a local clock set back for daylight saving? Export the stamps in UTC or "
                "with their offsets" if abs(abs(steps[k - 1]) - 3600.0) <= 60.0 else "")
        raise UnusableRecord(f"time goes backwards at sample {k} ({time[k - 1]} -> {time[k]} s)"
                             f"{hint}")
    repeated = steps == 0
    if repeated.any():
        quality.append(Finding("repeated_stamps", f"{int(repeated.sum())} repeated time stamps "
                               "(the first sample of each kept)", float(repeated.sum())))
        keep = np.r_[True, ~repeated]
        time, signals = time[keep], [None if s is None else s[keep] for s in signals]
        steps = np.diff(time)
    if len(time) < 2:
        raise UnusableRecord("the time column holds fewer than two distinct stamps")
    ts = float(np.median(steps))
    if np.max(np.abs(steps - ts)) > 0.01 * ts:
        skipped = int(np.sum(steps > 1.5 * ts))
        quality.append(Finding("irregular_stamps", f"irregular time stamps ({skipped} skipped, "
                               f"steps {steps.min():g}-{steps.max():g} s): resampled every "
                               f"{ts:g} s", float(skipped)))
        grid = np.arange(time[0], time[-1] + 0.5 * ts, ts)
        signals = [None if s is None else np.interp(grid, time, s) for s in signals]
    return ts, signals


def _fill_gaps(values, name, gaps, quality):
    bad = ~np.isfinite(values)
    if not bad.any():
        return values
    first = int(np.flatnonzero(bad)[0])
    if gaps == "refuse":
        raise UnusableRecord(f"{name}[{first}] = {values[first]} is not a finite number "
                             "(gaps='interpolate' fills short gaps)")
    if bad.mean() > MAX_GAP_SHARE:
        raise UnusableRecord(f"{name} is missing on {bad.mean():.0%} of the samples (first at "
                             f"sample {first}): too many gaps to analyse")
    good = np.flatnonzero(~bad)
    filled = np.interp(np.arange(len(values)), good, values[good])
    missing = int(bad.sum())
    samples = "sample" if missing == 1 else "samples"
    infinite = int(np.isinf(values).sum())
    # An inf is no reading either, but not an empty cell: said apart.
    among = f", {infinite} of them infinite" if infinite else ""
    quality.append(Finding("gaps", f"{name} had {missing} missing {samples}{among} (first at "
                           f"sample {first}, counted from 0), interpolated", float(missing)))
    return filled


def spikes(values):
    """Indices of the runs of at most MAX_SPIKE_RUN samples beyond the far-out fences, with a
    sample inside them before and after."""
    low, high = np.percentile(values, [25, 75])
    spread = high - low
    if not spread > 0:
        return np.array([], dtype=int)
    outside = (values < low - SPIKE_FENCE * spread) | (values > high + SPIKE_FENCE * spread)
    edges = np.diff(np.r_[0, outside.astype(int), 0])
    found = []
    for start, stop in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
        if start == 0 or stop == len(values) or stop - start > MAX_SPIKE_RUN:
            continue
        # Back at once: the samples around agree, against how far the run went.
        went = np.max(np.abs(values[start:stop] - values[start - 1]))
        if abs(values[stop] - values[start - 1]) <= SPIKE_RETURN * went:
            found.extend(range(start, stop))
    return np.array(found, dtype=int)


def _despiked(values, name, quality):
    found = spikes(values)
    if found.size == 0:
        return values
    if found.size > MAX_SPIKE_SHARE * len(values):
        quality.append(Finding("spikes", f"{name} leaves its range and comes back at once on "
                               f"{found.size} samples, too many to be glitches: left as they "
                               "are", float(found.size)))
        return values
    inside = np.ones(len(values), dtype=bool)
    inside[found] = False
    mended = values.copy()
    mended[found] = np.interp(found, np.flatnonzero(inside), values[inside])
    shown = ", ".join(str(int(k)) for k in found[:5]) + (" ..." if found.size > 5 else "")
    counted = "1 spike" if found.size == 1 else f"{found.size} spikes"
    quality.append(Finding("spikes", f"{name} had {counted} (one or two samples far outside its "
                           f"range, at sample {shown}): interpolated between the samples around",
                           float(found.size)))
    return mended


def repeated_share(values):
    return float(np.mean(values[1:] == values[:-1])) if len(values) > 1 else 0.0


def interpolate_held(values, band=0.0):
    """Linear interpolation between the samples where a held (compressed) signal changes: the
    historian stored those, the repeats are its filling. Where the stored values turn (up then
    down, or down then up), the signal turned while held, within the store's `band` beyond
    the held value (it left the band only on the way back): the turn is put half a band beyond,
    halfway through the hold. Joined as stored, the turn falls on the held value at the hold's
    start: a triangle's apex is blunted and moved early."""
    stored = np.r_[0, np.flatnonzero(values[1:] != values[:-1]) + 1]
    times, levels = stored.astype(float), values[stored].astype(float)
    if band > 0 and len(stored) > 2:
        rise = np.sign(np.diff(levels))
        turns = np.flatnonzero(rise[:-1] * rise[1:] < 0) + 1  # levels[i] a peak or a trough
        middles = (times[turns] + times[turns + 1]) / 2
        beyond = levels[turns] + rise[turns - 1] * band / 2
        order = np.argsort(np.r_[times, middles], kind="stable")
        times, levels = np.r_[times, middles][order], np.r_[levels, beyond][order]
    if times[-1] != len(values) - 1:  # held to the end: flat from the last stored value
        times, levels = np.r_[times, len(values) - 1], np.r_[levels, values[-1]]
    return np.interp(np.arange(len(values)), times, levels)


def stored_band(values):
    """The least move between two stored values of a held (compressed) signal: a boxcar store
    writes a value only when the signal has left the band around the last one, so no two
    stored values lie closer than the band (a scheme that stores closer points gives less,
    never more)."""
    moves = np.abs(np.diff(values))
    moves = moves[moves > 0]
    return float(moves.min()) if moves.size else 0.0


def _compression(values, name, quality):
    share = repeated_share(values)
    if share <= COMPRESSED_SHARE:  # too few repeats to be compression
        return values
    band = stored_band(values)
    quality.append(Finding("compression", f"{share:.0%} of {name}'s samples repeat the one "
                           "before (historian compression, no stored move under "
                           f"{band:.3g}): interpolated between the stored points, each turn "
                           "half that beyond its held value", share))
    return interpolate_held(values, band)


def quantum_of(values):
    """The step of a quantised signal (few distinct values, all on one grid), or None."""
    return _grid_step(np.unique(values), len(values))


def _grid_step(levels, samples):
    """The step of the grid the sorted distinct `levels` of `samples` values lie on, or
    None."""
    if not 1 < len(levels) < QUANTISED_LEVELS * samples:
        return None
    steps = np.diff(levels)
    quantum = float(np.min(steps))
    multiples = steps / quantum
    if np.max(np.abs(multiples - np.round(multiples))) > QUANTUM_TOLERANCE:
        return None
    return quantum


def _quantisation(values, name, quality):
    """Whether `values` are quantised (said in `quality`). Their repeats are then the
    quantisation's: interpolating between the level changes, as for compression, would move
    each change to the start of a ramp and shift the cycle by up to a step's dwell (on the
    development records, sticky quantised loops whose cycle the test then missed)."""
    levels = np.unique(values)
    quantum = _grid_step(levels, len(values))
    if quantum is None:
        return False
    # Said only where compression's mending would have taken the repeats (`_compression`).
    kept = (", kept as recorded (its repeats are the steps', not compression)"
            if repeated_share(values) > COMPRESSED_SHARE else "")
    quality.append(Finding("quantisation", f"{name} takes {len(levels)} distinct values (steps "
                           f"of {quantum:.3g}): quantised{kept}", quantum))
    return True


def _dead(values, name):
    """Why `values` says nothing (constant, or all but zero), or None."""
    span = float(np.ptp(values))
    scale = float(np.max(np.abs(values)))
    if span == 0 or scale < 1e-30 or span <= 1e-12 * scale:
        return f"{name} is constant ({values[0]:.3g}): the transmitter looks dead"
    return None


def _longest_run(values):
    same = np.r_[False, values[1:] == values[:-1]]
    best = run = 0
    for flag in same:
        run = run + 1 if flag else 0
        best = max(best, run)
    return best + 1 if best else 0


def prepare(op, pv, ts=None, *, time=None, sp=None, op_range=None, gaps="interpolate"):
    """The Record of OP and PV (and SP) sampled every `ts` s or at the stamps `time`."""
    if gaps not in ("interpolate", "refuse"):
        raise UnusableRecord(f"gaps = {gaps!r} must be 'interpolate' or 'refuse'")
    op, pv = _signal(op, "op"), _signal(pv, "pv")
    sp = None if sp is None else _signal(sp, "sp")
    for name, values in (("pv", pv), ("sp", sp)):
        if values is not None and len(values) != len(op):
            raise UnusableRecord(f"op has {len(op)} samples and {name} {len(values)}: a record "
                                 "has one length")
    quality = []
    if time is not None:
        seconds = seconds_of(time)
        if len(seconds) != len(op):
            raise UnusableRecord(f"time has {len(seconds)} rows and op {len(op)}")
        given = ts
        ts, (op, pv, sp) = regular_grid(seconds, [op, pv, sp], quality)
        if given is not None and abs(given - ts) > 0.01 * ts:
            quality.append(Finding("sample_period", f"ts = {given:g} s was given but the time "
                                   f"column steps by {ts:g} s: the time column is used", ts))
    elif ts is None:
        raise UnusableRecord("give the sample period (ts) or the time column")
    if not (np.isfinite(ts) and ts > 0):
        raise UnusableRecord(f"ts = {ts} must be a finite number > 0")
    if len(op) < MIN_SAMPLES:
        raise UnusableRecord(f"the record has {len(op)} samples: at least {MIN_SAMPLES} are "
                             "needed to see an oscillation")
    op = _fill_gaps(op, "op", gaps, quality)
    pv = _fill_gaps(pv, "pv", gaps, quality)
    if sp is not None:
        sp = _fill_gaps(sp, "sp", gaps, quality)
    record = Record(op=op, pv=pv, sp=sp, ts=float(ts), op_in_percent=True, quality=quality)
    dead = _dead(pv, "PV")
    if dead:
        quality.append(Finding("dead_pv", dead, float(pv[0])))
        record.cannot_tell = dead
        return record
    if np.ptp(op) == 0:
        record.cannot_tell = (f"OP never moves ({op[0]:.3g}): the loop is in manual or OP is "
                              "saturated, so the record says nothing about the valve")
        quality.append(Finding("frozen_op", record.cannot_tell, float(op[0])))
        return record
    pv = _despiked(pv, "PV", quality)
    op = _despiked(op, "OP", quality)
    run = _longest_run(pv)
    if run > 0.3 * len(pv) and repeated_share(pv) < 0.95:
        quality.append(Finding("frozen_pv", f"PV holds one value for {run} samples in a row "
                               f"({run / len(pv):.0%} of the record): a frozen transmitter or "
                               "a stopped historian tag?", float(run)))
    if not _quantisation(pv, "PV", quality):
        pv = _compression(pv, "PV", quality)
    op = _compression(op, "OP", quality)
    if op_range is not None:
        low, high = (float(v) for v in op_range)
        if not (np.isfinite(low) and np.isfinite(high) and high > low):
            raise UnusableRecord(f"op_range = ({low:g}, {high:g}) must be two numbers, low < "
                                 "high")
        op = 100.0 * (op - low) / (high - low)
        quality.append(Finding("op_range", f"OP scaled from {low:g}-{high:g} to 0-100 %"))
    low, high = float(np.min(op)), float(np.max(op))
    if low < -OP_RANGE_TOLERANCE or high > 100 + OP_RANGE_TOLERANCE:
        record.op_in_percent = False
        quality.append(Finding("op_outside_range", f"OP runs {low:.4g} to {high:.4g}, not in "
                               "0-100 %: give its range (op_range / --op-range) for S and J in "
                               "% of travel; nothing was clipped", high))
    elif op_range is None and 0.0 <= low and high <= 1.0 and high > low:
        # A controller that cycles within one percent of travel near the closed seat is rare;
        # an OP stored as a fraction of travel is not, and its S would read 100 times small.
        quality.append(Finding("op_fraction", f"OP stays within 0-1 ({low:.4g} to {high:.4g}): "
                               "if it is a fraction of travel, give op_range = (0, 1) "
                               "(--op-range 0 1); S and J are in OP's units read as %", high))
    saturated = float(np.mean((op <= 0.0) | (op >= 100.0)))
    if record.op_in_percent and saturated > SATURATED_SHARE:
        record.cannot_tell = (f"OP is at a limit of travel (0 or 100 %) on {saturated:.0%} of "
                              "the samples: the controller saturates (out of its range, or an "
                              "unstable loop), and a cycle clipped by the limits says nothing "
                              "about the valve's friction")
        quality.append(Finding("saturated_op", record.cannot_tell, saturated))
    if sp is not None:
        moving = float(np.mean(sp[1:] != sp[:-1]))
        if moving > MOVING_SP_SHARE:
            quality.append(Finding("moving_sp", f"the set point moves on {moving:.0%} of the "
                                   "samples (a cascade secondary?): PV is analysed, not the "
                                   "control error (the verdict was trained on PV)", moving))
    record.op, record.pv, record.sp = op, pv, sp
    return record
