//! The FMI 3.0 Co-Simulation functions. The valve has no Co-Simulation Event Mode and never
//! returns early: a step takes the samples n·Ts in (t, t + h] with OP held at its value for t
//! (FMI 3.0 has no input derivatives; it replaced them by Intermediate Update Mode, which this
//! FMU does not provide), and reports no event.

use fmi_sys::fmi3::{
    fmi3Boolean, fmi3Float64, fmi3Instance, fmi3Int32, fmi3Status, fmi3ValueReference,
};

use crate::fmi::component::{Component, HotBody, unless_logging_events, unsupported_call};
use crate::fmi::exports::log_step_event;
use crate::refusal::{Refusal, ValveResult};
use crate::slave::{Slave, StepEvent};

/// # Safety
/// `instance` is NULL or an instance of this FMU; the out-pointers are writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    #[derive(Clone, Copy)]
    struct Step {
        t: f64,
        h: f64,
        event_handling_needed: *mut fmi3Boolean,
        terminate_simulation: *mut fmi3Boolean,
        early_return: *mut fmi3Boolean,
        last_successful_time: *mut fmi3Float64,
    }
    /// The out-arguments, as the master passes them (NULL or writable).
    type Outputs<'a> = (&'a mut bool, &'a mut bool, &'a mut bool, &'a mut f64);
    impl Step {
        /// The out-arguments, checked before the step, so that a refusal changes nothing.
        #[inline(always)]
        fn outputs<'a>(self) -> Option<Outputs<'a>> {
            // SAFETY: NULL or writable, as the master passes them.
            let (Some(event), Some(terminate), Some(early), Some(last)) = (unsafe {
                (
                    self.event_handling_needed.as_mut(),
                    self.terminate_simulation.as_mut(),
                    self.early_return.as_mut(),
                    self.last_successful_time.as_mut(),
                )
            }) else {
                return None;
            };
            Some((event, terminate, early, last))
        }

        /// The step in full, `on_event` hearing of its events.
        #[inline(always)]
        fn run_with(self, slave: &mut Slave, on_event: impl FnMut(StepEvent)) -> ValveResult<()> {
            let Some(outputs) = self.outputs() else {
                return Err(Refusal::NullArgument {
                    what: "eventHandlingNeeded, terminateSimulation, earlyReturn or \
                           lastSuccessfulTime",
                });
            };
            slave.do_step(self.t, self.h, on_event)?;
            report(outputs, slave.time());
            Ok(())
        }
    }
    /// A step done: no event, no early return, and the time it reached.
    #[inline(always)]
    fn report((event, terminate, early, last): Outputs<'_>, time: f64) {
        *event = false;
        *terminate = false;
        *early = false;
        *last = time;
    }
    impl HotBody for Step {
        /// The step without event logging: it calls nothing per sample.
        #[inline(always)]
        fn run(self, component: &mut Component) -> ValveResult<()> {
            self.run_with(&mut component.slave, |_| {})
        }

        #[inline(always)]
        fn run_usual(self, slave: &mut Slave) -> bool {
            let Some(outputs) = self.outputs() else {
                return false;
            };
            if !slave.usual_step(self.t, self.h) {
                return false;
            }
            report(outputs, slave.time());
            true
        }
    }
    /// The step that logs its events: no usual case (it needs the logger), so always in full.
    #[derive(Clone, Copy)]
    struct LoggedStep(Step);
    impl HotBody for LoggedStep {
        #[inline(always)]
        fn run(self, component: &mut Component) -> ValveResult<()> {
            let logger = &component.logger;
            self.0
                .run_with(&mut component.slave, |event| log_step_event(logger, event))
        }
    }
    let step = Step {
        t: current_communication_point,
        h: communication_step_size,
        event_handling_needed,
        terminate_simulation,
        early_return,
        last_successful_time,
    };
    unless_logging_events(instance, step, LoggedStep(step))
}

/// Step Mode is entered from Co-Simulation Event Mode, which this FMU does not have (after
/// fmi3ExitInitializationMode it is in Step Mode already).
///
/// # Safety
/// `instance` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    unsupported_call(
        instance,
        "fmi3EnterStepMode",
        "this FMU has no Co-Simulation Event Mode (hasEventMode = false): it is in Step Mode \
         from fmi3ExitInitializationMode on",
    )
}

/// # Safety
/// `instance` is NULL or an instance of this FMU; the arrays are not touched.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _n_values: usize,
) -> fmi3Status {
    unsupported_call(
        instance,
        "fmi3GetOutputDerivatives",
        "maxOutputDerivativeOrder is 0 (MV is piecewise constant)",
    )
}
