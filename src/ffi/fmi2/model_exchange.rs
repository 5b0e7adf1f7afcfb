//! The 10 functions of FMI 2.0 Model Exchange. The valve has no continuous states and no event
//! indicators: it is a sampled-data block whose only events are the time events at n·Ts.

use fmi_sys::fmi2::{
    fmi2Boolean, fmi2Component, fmi2EventInfo, fmi2Real, fmi2Status, fmi2Status_fmi2OK,
};

use crate::ffi::guard::guard;
use crate::ffi::step::log_step_event;
use crate::instance::modes::Call;

/// # Safety
/// `c` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    guard(c, Call::EnterEventMode, |component| {
        let result = component.instance.enter_event_mode();
        component.status(result)
    })
}

/// # Safety
/// `event_info` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    event_info: *mut fmi2EventInfo,
) -> fmi2Status {
    let call = Call::NewDiscreteStates;
    guard(c, call, |component| {
        // SAFETY: the master passes NULL or a writable fmi2EventInfo.
        let Some(info) = (unsafe { event_info.as_mut() }) else {
            return component.fail("fmi2eventInfo is a NULL pointer");
        };
        let logger = &component.logger;
        let log_events = logger.events_enabled();
        let result = component.instance.new_discrete_states(|event| {
            if log_events {
                log_step_event(logger, event);
            }
        });
        match result {
            Ok(events) => {
                *info = fmi2EventInfo {
                    newDiscreteStatesNeeded: 0,
                    terminateSimulation: 0,
                    nominalsOfContinuousStatesChanged: 0,
                    valuesOfContinuousStatesChanged: 0,
                    nextEventTimeDefined: 1,
                    nextEventTime: events.next_event_time,
                };
                fmi2Status_fmi2OK
            }
            Err(e) => component.status(Err(e)),
        }
    })
}

/// # Safety
/// `c` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    guard(c, Call::EnterContinuousTimeMode, |component| {
        let result = component.instance.enter_continuous_time_mode();
        component.status(result)
    })
}

/// # Safety
/// The two out-pointers are NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    let call = Call::CompletedIntegratorStep;
    guard(c, call, |component| {
        if let Err(e) = component.instance.completed_integrator_step() {
            return component.status(Err(e));
        }
        // SAFETY: NULL or writable, as the master passes them.
        let (Some(enter), Some(terminate)) = (unsafe { enter_event_mode.as_mut() }, unsafe {
            terminate_simulation.as_mut()
        }) else {
            return component.fail(
                "enterEventMode or terminateSimulation is a NULL \
                 pointer",
            );
        };
        // No state events: the time events are announced through nextEventTime.
        *enter = 0;
        *terminate = 0;
        fmi2Status_fmi2OK
    })
}

/// # Safety
/// `c` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    guard(c, Call::SetTime, |component| {
        let result = component.instance.set_time(time);
        component.status(result)
    })
}

/// Generates the ME entry points on continuous states and event indicators: the valve has
/// none, so each accepts only zero elements (and never reads or writes the array).
macro_rules! no_states {
    ($name:ident, $call:expr, $pointer:ty) => {
        /// # Safety
        /// `c` is NULL or an instance of this FMU; the array is not touched.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: ::fmi_sys::fmi2::fmi2Component,
            _values: $pointer,
            n: usize,
        ) -> ::fmi_sys::fmi2::fmi2Status {
            $crate::ffi::guard::guard(c, $call, |component| {
                let result = component.instance.no_continuous_states($call, n);
                component.status(result)
            })
        }
    };
}
/// FMI 3.0's functions on continuous states and event indicators are the same.
pub(crate) use no_states;

no_states!(
    fmi2SetContinuousStates,
    Call::SetContinuousStates,
    *const fmi2Real
);
no_states!(fmi2GetDerivatives, Call::GetDerivatives, *mut fmi2Real);
no_states!(
    fmi2GetEventIndicators,
    Call::GetEventIndicators,
    *mut fmi2Real
);
no_states!(
    fmi2GetContinuousStates,
    Call::GetContinuousStates,
    *mut fmi2Real
);
no_states!(
    fmi2GetNominalsOfContinuousStates,
    Call::GetNominalsOfContinuousStates,
    *mut fmi2Real
);
