//! The valve's Model Exchange side: the master's time, the modes, and the event iteration that
//! takes the samples at the time events n·Ts.

use super::step::Instants;
use super::{Instance, StepEvent, time_tolerance};
use crate::instance::modes::Mode;
use crate::instance::refusal::{CallResult, Refusal};

/// What an event iteration reports: the valve has no continuous states and never asks to
/// iterate or stop, so only the next time event is news.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EventInfo {
    pub next_event_time: f64,
}

impl Instance {
    /// The master's time; never back before the last event.
    pub fn set_time(&mut self, time: f64) -> CallResult<()> {
        if !time.is_finite()
            || time < self.state.sampled_until - time_tolerance(self.state.sampled_until)
        {
            return Err(Refusal::TimeBeforeLastEvent {
                time,
                last: self.state.sampled_until,
            });
        }
        self.state.time = time;
        Ok(())
    }

    pub fn enter_event_mode(&mut self) {
        self.state.mode = Mode::EventMode;
    }

    pub fn enter_continuous_time_mode(&mut self) {
        self.state.mode = Mode::ContinuousTimeMode;
    }

    /// The ME functions on continuous states and event indicators, of which the valve has
    /// none: only zero elements.
    pub fn no_continuous_states(&self, n: usize) -> CallResult<()> {
        if n != 0 {
            return Err(Refusal::ContinuousStates { n });
        }
        Ok(())
    }

    /// Model Exchange's event iteration: takes the sample instants up to the current
    /// time with the OP set now (normally exactly one, the time event the master stopped at)
    /// and reports the next time event. A non-finite OP fails and changes nothing.
    pub fn new_discrete_states(
        &mut self,
        mut on_event: impl FnMut(StepEvent),
    ) -> CallResult<EventInfo> {
        let (from, to, ts, op) = (
            self.state.sampled_until,
            self.state.time,
            self.state.ts,
            self.state.op,
        );
        let Some(samples) = self.samples.samples(from, to, ts) else {
            return Err(Refusal::TimeTooFarForInstants { t: to, ts });
        };
        if !samples.is_empty() && !op.is_finite() {
            return Err(Refusal::OpNotFinite { op, t: to });
        }
        let Some(running) = self.state.running.as_mut() else {
            return Err(Refusal::NotInitialised);
        };
        let instants = Instants {
            samples,
            ts,
            t: to,
            op,
            slope: 0.0,
        };
        instants.sample(running, &mut on_event);
        self.state.sampled_until = to;
        Ok(EventInfo {
            next_event_time: self.samples.next_instant(),
        })
    }
}
