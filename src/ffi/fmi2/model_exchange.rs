//! The 10 functions of FMI 2.0 Model Exchange. The valve has no continuous states and no event
//! indicators: it is a sampled-data block whose only events are the time events at n·Ts.

use fmi_sys::fmi2::{
    fmi2Boolean, fmi2Component, fmi2EventInfo, fmi2Real, fmi2Status, fmi2Status_fmi2OK,
};

use super::calls;
use crate::ffi::guard::guard;
use crate::ffi::lifecycle::{self, no_states};
use crate::ffi::step;

/// # Safety
/// `c` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    lifecycle::enter_event_mode(c, &calls::ENTER_EVENT_MODE)
}

/// # Safety
/// `event_info` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    event_info: *mut fmi2EventInfo,
) -> fmi2Status {
    guard(c, &calls::NEW_DISCRETE_STATES, |component| {
        // SAFETY: the master passes NULL or a writable fmi2EventInfo.
        let Some(info) = (unsafe { event_info.as_mut() }) else {
            return component.fail("fmi2eventInfo is a NULL pointer");
        };
        match step::new_discrete_states(component) {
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
    lifecycle::enter_continuous_time_mode(c, &calls::ENTER_CONTINUOUS_TIME_MODE)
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
    guard(c, &calls::COMPLETED_INTEGRATOR_STEP, |component| {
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
    lifecycle::set_time(c, &calls::SET_TIME, time)
}

// The functions on continuous states and event indicators.

no_states!(
    fmi2SetContinuousStates,
    calls::SET_CONTINUOUS_STATES,
    *const fmi2Real
);
no_states!(fmi2GetDerivatives, calls::GET_DERIVATIVES, *mut fmi2Real);
no_states!(
    fmi2GetEventIndicators,
    calls::GET_EVENT_INDICATORS,
    *mut fmi2Real
);
no_states!(
    fmi2GetContinuousStates,
    calls::GET_CONTINUOUS_STATES,
    *mut fmi2Real
);
no_states!(
    fmi2GetNominalsOfContinuousStates,
    calls::GET_NOMINALS_OF_CONTINUOUS_STATES,
    *mut fmi2Real
);
