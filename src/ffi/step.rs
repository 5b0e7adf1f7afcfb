//! The samples of either FMI version, a Co-Simulation step or a Model Exchange event
//! iteration, with their events logged when the master asked for them.

use crate::ffi::guard::Component;
use crate::ffi::logger::Logger;
use crate::instance::refusal::CallResult;
use crate::instance::{EventInfo, StepEvent};

/// The step (t, t + h] of either version, its events logged when the master asked for them.
pub fn step(component: &mut Component, t: f64, h: f64) -> CallResult<()> {
    let logger = &component.logger;
    if logger.events_enabled() {
        component
            .instance
            .do_step(t, h, |event| log_step_event(logger, event))
    } else {
        component.instance.do_step(t, h, |_| {})
    }
}

/// The event iteration of either version (the samples up to the master's time).
pub fn new_discrete_states(component: &mut Component) -> CallResult<EventInfo> {
    let logger = &component.logger;
    if logger.events_enabled() {
        component
            .instance
            .new_discrete_states(|event| log_step_event(logger, event))
    } else {
        component.instance.new_discrete_states(|_| {})
    }
}

/// Logs a step event.
fn log_step_event(logger: &Logger, event: StepEvent) {
    logger.event(&describe(event));
}

/// A step event as a log line.
fn describe(event: StepEvent) -> String {
    match event {
        StepEvent::Changed {
            time,
            before,
            after,
        } => {
            let what = if after.stuck { "sticks" } else { "breaks away" };
            format!(
                "t = {time}: the valve {what}: MV {} -> {} %",
                before.mv, after.mv
            )
        }
        StepEvent::FixedPoint { time, skipped } => format!(
            "t = {time}: OP is held and the valve at rest, so the {skipped} samples left in \
             this step change nothing: skipped"
        ),
    }
}
