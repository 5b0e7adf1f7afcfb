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
use crate::slave::Slave;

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
    /// LOGGED: the instance logs step events (a formatter per event, out of line); the
    /// other step calls nothing per sample.
    #[derive(Clone, Copy)]
    struct Step<const LOGGED: bool> {
        t: f64,
        h: f64,
        event_handling_needed: *mut fmi3Boolean,
        terminate_simulation: *mut fmi3Boolean,
        early_return: *mut fmi3Boolean,
        last_successful_time: *mut fmi3Float64,
    }
    /// The out-arguments, as the master passes them (NULL or writable).
    type Outputs<'a> = (&'a mut bool, &'a mut bool, &'a mut bool, &'a mut f64);
    impl<const LOGGED: bool> Step<LOGGED> {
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
    }
    /// A step done: no event, no early return, and the time it reached.
    #[inline(always)]
    fn report((event, terminate, early, last): Outputs<'_>, time: f64) {
        *event = false;
        *terminate = false;
        *early = false;
        *last = time;
    }
    impl<const LOGGED: bool> HotBody for Step<LOGGED> {
        #[inline(always)]
        fn run(self, component: &mut Component) -> ValveResult<()> {
            let Some(outputs) = self.outputs() else {
                return Err(Refusal::NullArgument {
                    what: "eventHandlingNeeded, terminateSimulation, earlyReturn or \
                           lastSuccessfulTime",
                });
            };
            if LOGGED {
                let logger = &component.logger;
                component
                    .slave
                    .do_step(self.t, self.h, |e| log_step_event(logger, e))?;
            } else {
                component.slave.do_step(self.t, self.h, |_| {})?;
            }
            report(outputs, component.slave.time());
            Ok(())
        }

        /// The logged step has no usual case (it needs the logger): it declines.
        #[inline(always)]
        fn run_usual(self, slave: &mut Slave) -> bool {
            if LOGGED {
                return false;
            }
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
    let plain = Step::<false> {
        t: current_communication_point,
        h: communication_step_size,
        event_handling_needed,
        terminate_simulation,
        early_return,
        last_successful_time,
    };
    let logged = Step::<true> {
        t: plain.t,
        h: plain.h,
        event_handling_needed,
        terminate_simulation,
        early_return,
        last_successful_time,
    };
    unless_logging_events(instance, plain, logged)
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
