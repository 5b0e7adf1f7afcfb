//! The samples of a Co-Simulation step: the instants n·Ts in (t, t + h], the OP each takes,
//! and the initialised valve they go through.

use super::{Instance, time_tolerance};
use crate::instance::refusal::{CallResult, Refusal};
use crate::instance::sampling::MAX_VARYING_SAMPLES_PER_STEP;
use crate::model::{Friction, Output, Valve};

/// The valve once initialised: validated friction, the chosen model's state, and that state's
/// output (kept beside it, so that reading MV or stuck asks nothing of the model).
#[derive(Clone, Debug, PartialEq)]
pub struct InitialisedValve {
    pub friction: Friction,
    valve: Valve,
    output: Output,
}

impl InitialisedValve {
    pub fn new(friction: Friction, valve: Valve) -> Self {
        let output = valve.output();
        Self {
            friction,
            valve,
            output,
        }
    }

    pub fn valve(&self) -> &Valve {
        &self.valve
    }

    pub fn output(&self) -> Output {
        self.output
    }

    /// One sample of OP = `u` at `time`; a break-away or sticking is reported to `on_event`.
    #[inline]
    fn sample_at(&mut self, time: f64, u: f64, on_event: &mut impl FnMut(StepEvent)) {
        let before = self.output;
        self.output = self.valve.sample(&self.friction, u);
        if before.stuck != self.output.stuck {
            on_event(StepEvent::Changed {
                time,
                before,
                after: self.output,
            });
        }
    }
}

/// What happened inside a step, for event logging.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepEvent {
    /// The valve broke away or stuck at the sample for `time`.
    Changed {
        time: f64,
        before: Output,
        after: Output,
    },
    /// OP was held and the sample at `time` left the valve as it was, so the `skipped` samples
    /// after it in this step would too: they were not computed.
    FixedPoint { time: f64, skipped: i64 },
}

/// The sample instants n·Ts of one step or event, and the OP to sample at each: `op` at time
/// `t`, extrapolated with `slope` (Ts = 0: one sample of `op`).
pub(super) struct Instants {
    pub(super) samples: std::ops::Range<i64>,
    pub(super) ts: f64,
    pub(super) t: f64,
    pub(super) op: f64,
    pub(super) slope: f64,
}

impl Instants {
    /// The time of sample `n` and the OP it samples (Ts = 0: the one sample, at t).
    #[inline]
    fn at(&self, n: i64) -> (f64, f64) {
        if self.ts == 0.0 {
            return (self.t, self.op);
        }
        let time = n as f64 * self.ts;
        if self.slope == 0.0 {
            // Held: the OP itself (as the usual step takes it), not OP + 0.
            return (time, self.op);
        }
        (time, self.op + self.slope * (time - self.t))
    }

    #[inline]
    pub(super) fn sample(
        self,
        running: &mut InitialisedValve,
        on_event: &mut impl FnMut(StepEvent),
    ) {
        // Once per step at its start (Ts = 0), or the one instant a step of Ts holds: no
        // fixed point to look for.
        let single = if self.ts == 0.0 {
            Some(self.at(0))
        } else if self.samples.end - self.samples.start == 1 {
            Some(self.at(self.samples.start))
        } else {
            None
        };
        if let Some((time, u)) = single {
            running.sample_at(time, u, on_event);
            return;
        }
        let end = self.samples.end;
        for n in self.samples.clone() {
            let (time, u) = self.at(n);
            // Only worth knowing when samples are left in this step to skip.
            let held = self.slope == 0.0 && n + 1 < end;
            let previous = held.then(|| running.valve.clone());
            running.sample_at(time, u, on_event);
            // The same input into the same state gives the same state: nothing more to do.
            if previous.as_ref() == Some(&running.valve) {
                on_event(StepEvent::FixedPoint {
                    time,
                    skipped: end - n - 1,
                });
                break;
            }
        }
    }
}

impl Instance {
    /// The step (t, t + h]. With Ts = 0 it samples the OP that was set for `t`; with Ts > 0 it
    /// takes the samples at the multiples of Ts in (t, t + h] (from the FMU's time, which t
    /// matches within the time tolerance), OP held at its value for `t` or
    /// extrapolated with the input derivative. From then on MV and stuck report the last sample.
    /// `on_event` hears of break-aways, sticking and skipped fixed-point samples.
    #[inline]
    pub fn do_step(
        &mut self,
        t: f64,
        h: f64,
        mut on_event: impl FnMut(StepEvent),
    ) -> CallResult<()> {
        self.check_step(t, h)?;
        let samples = if self.state.ts > 0.0 {
            // From the FMU's own time, which t matches: a step takes the instants the last
            // one left, so none is lost or taken twice when the master's t is a rounding
            // error off.
            match self.samples.samples(self.state.time, t + h, self.state.ts) {
                Some(samples) => samples,
                None => {
                    return Err(Refusal::StepTooFarForInstants {
                        t,
                        end: t + h,
                        ts: self.state.ts,
                    });
                }
            }
        } else {
            0..1
        };
        self.check_extrapolation(h, samples.end - samples.start)?;
        let instants = self.instants(t, samples);
        let Some(running) = self.state.running.as_mut() else {
            return Err(Refusal::NotInitialised);
        };
        instants.sample(running, &mut on_event);
        self.end_step(t + h);
        Ok(())
    }

    /// The checks of a step before its samples are known (see [`Self::do_step`]).
    #[inline]
    fn check_step(&self, t: f64, h: f64) -> CallResult<()> {
        self.check_step_arguments(t, h)
    }

    /// The checks of a step that depend on its arguments (see [`Self::check_step`]).
    #[inline]
    fn check_step_arguments(&self, t: f64, h: f64) -> CallResult<()> {
        self.check_step_timing(t, h)?;
        self.check_step_end(t, h)?;
        self.check_op(t)
    }

    /// A step of h > 0 from the FMU's time (see [`Self::check_step`]).
    #[inline]
    fn check_step_timing(&self, t: f64, h: f64) -> CallResult<()> {
        // A NaN h or t fails both tests.
        let positive = h > 0.0;
        if !positive {
            return Err(Refusal::StepSize { h });
        }
        let on_time = (t - self.state.time).abs() <= time_tolerance(self.state.time);
        if !on_time {
            return Err(Refusal::OffTime {
                t,
                time: self.state.time,
            });
        }
        Ok(())
    }

    /// A finite end no later than the stop time, once [`Self::check_step_timing`] has passed,
    /// by one compare ([`StopTime::admits`]). Without a stop time nothing else bounds the end:
    /// an infinite time would make every later communication point match.
    #[inline]
    fn check_step_end(&self, t: f64, h: f64) -> CallResult<()> {
        let end = t + h;
        if !self.state.stop_time.admits(end) {
            return Err(match self.state.stop_time.get() {
                Some(stop) if end < f64::INFINITY => Refusal::PastStopTime { end, stop },
                // t is finite (it matches the FMU's time) and h > 0, so the end is +inf.
                _ if h.is_finite() => Refusal::StepEndNotFinite { t, h },
                _ => Refusal::StepSize { h },
            });
        }
        Ok(())
    }

    /// A finite OP for the step from t (see [`Self::check_step`]).
    #[inline]
    fn check_op(&self, t: f64) -> CallResult<()> {
        if !self.state.op.is_finite() {
            return Err(Refusal::OpNotFinite {
                op: self.state.op,
                t,
            });
        }
        Ok(())
    }

    /// The checks of an extrapolated OP (an input derivative with Ts > 0) over `samples`
    /// samples of a step of `h`.
    #[inline]
    fn check_extrapolation(&self, h: f64, samples: i64) -> CallResult<()> {
        let (op, slope, ts) = (self.state.op, self.state.op_slope, self.state.ts);
        if slope != 0.0 && ts > 0.0 {
            if !(op + slope * h).is_finite() {
                return Err(Refusal::ExtrapolationNotFinite { op, slope, h });
            }
            if samples > MAX_VARYING_SAMPLES_PER_STEP {
                return Err(Refusal::TooManyVaryingSamples { h, samples, ts });
            }
        }
        Ok(())
    }

    /// The instants `samples` of a step from `t`, with the OP each samples.
    #[inline]
    fn instants(&self, t: f64, samples: std::ops::Range<i64>) -> Instants {
        Instants {
            samples,
            ts: self.state.ts,
            t,
            op: self.state.op,
            slope: self.state.op_slope,
        }
    }

    /// A step's end: the new time, and the input derivative used up. `sampled_until` is left
    /// to Model Exchange: a step's instants are counted by the sample cache.
    #[inline]
    fn end_step(&mut self, end: f64) {
        self.state.time = end;
        self.state.op_slope = 0.0;
    }
}
