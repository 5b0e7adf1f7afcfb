//! The FMI 3.0 Model Exchange functions. As in FMI 2.0 the valve has no continuous states and
//! no event indicators: its only events are the time events n·Ts, announced by
//! fmi3UpdateDiscreteStates through nextEventTime.

use fmi_sys::fmi3::{fmi3Boolean, fmi3Float64, fmi3Instance, fmi3Status, fmi3Status_fmi3OK};

use super::calls;
use crate::ffi::guard::{guard, outside_the_table};
use crate::ffi::lifecycle::{self, no_states};
use crate::ffi::step;
use crate::instance::refusal::Refusal;

/// # Safety
/// The out-pointers are NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_of_continuous_states_changed: *mut fmi3Boolean,
    values_of_continuous_states_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    guard(instance, &calls::UPDATE_DISCRETE_STATES, |component| {
        // SAFETY: NULL or writable, as the master passes them.
        let outputs = unsafe {
            (
                discrete_states_need_update.as_mut(),
                terminate_simulation.as_mut(),
                nominals_of_continuous_states_changed.as_mut(),
                values_of_continuous_states_changed.as_mut(),
                next_event_time_defined.as_mut(),
                next_event_time.as_mut(),
            )
        };
        let (Some(again), Some(terminate), Some(nominals), Some(values), Some(defined), Some(next)) =
            outputs
        else {
            return component.refused(Refusal::NullArgument {
                what: "one of the out-arguments",
            });
        };
        match step::new_discrete_states(component) {
            Ok(events) => {
                *again = false;
                *terminate = false;
                *nominals = false;
                *values = false;
                *defined = true;
                *next = events.next_event_time;
                fmi3Status_fmi3OK
            }
            Err(refusal) => component.refused(refusal),
        }
    })
}

/// # Safety
/// `instance` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    lifecycle::enter_continuous_time_mode(instance, &calls::ENTER_CONTINUOUS_TIME_MODE)
}

/// # Safety
/// The two out-pointers are NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    enter_event_mode: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
) -> fmi3Status {
    guard(instance, &calls::COMPLETED_INTEGRATOR_STEP, |component| {
        // SAFETY: NULL or writable, as the master passes them.
        let (Some(enter), Some(terminate)) = (unsafe { enter_event_mode.as_mut() }, unsafe {
            terminate_simulation.as_mut()
        }) else {
            return component.refused(Refusal::NullArgument {
                what: "enterEventMode or terminateSimulation",
            });
        };
        // No state events: the time events are announced through nextEventTime.
        *enter = false;
        *terminate = false;
        fmi3Status_fmi3OK
    })
}

/// # Safety
/// `instance` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    lifecycle::set_time(instance, &calls::SET_TIME, time)
}

// The functions on continuous states and event indicators: the valve has none, so each
// accepts only zero elements (and never reads or writes the array).
no_states!(
    fmi3SetContinuousStates,
    calls::SET_CONTINUOUS_STATES,
    *const fmi3Float64
);
no_states!(
    fmi3GetContinuousStateDerivatives,
    calls::GET_CONTINUOUS_STATE_DERIVATIVES,
    *mut fmi3Float64
);
no_states!(
    fmi3GetEventIndicators,
    calls::GET_EVENT_INDICATORS,
    *mut fmi3Float64
);
no_states!(
    fmi3GetContinuousStates,
    calls::GET_CONTINUOUS_STATES,
    *mut fmi3Float64
);
no_states!(
    fmi3GetNominalsOfContinuousStates,
    calls::GET_NOMINALS_OF_CONTINUOUS_STATES,
    *mut fmi3Float64
);

/// Generates the two counts, both 0: questions about the model itself, so any state will do.
macro_rules! count_is_zero {
    ($name:ident, $what:literal) => {
        /// # Safety
        /// `instance` is NULL or an instance of this FMU; the count is NULL or writable.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(instance: fmi3Instance, count: *mut usize) -> fmi3Status {
            outside_the_table(instance, stringify!($name), |_| {
                // SAFETY: NULL or writable, as the master passes it.
                match unsafe { count.as_mut() } {
                    Some(count) => {
                        *count = 0;
                        Ok(fmi3Status_fmi3OK)
                    }
                    None => Err(Refusal::NullArgument { what: $what }),
                }
            })
        }
    };
}

count_is_zero!(fmi3GetNumberOfEventIndicators, "nEventIndicators");
count_is_zero!(fmi3GetNumberOfContinuousStates, "nContinuousStates");
