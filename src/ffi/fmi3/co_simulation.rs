//! The FMI 3.0 Co-Simulation functions. The valve has no Co-Simulation Event Mode and never
//! returns early: a step takes the samples n·Ts in (t, t + h] with OP held at its value for t
//! (FMI 3.0 has no input derivatives; it replaced them by Intermediate Update Mode, which this
//! FMU does not provide), and reports no event.

use fmi_sys::fmi3::{
    fmi3Boolean, fmi3Float64, fmi3Instance, fmi3Int32, fmi3Status, fmi3Status_fmi3OK,
    fmi3ValueReference,
};

use super::calls;
use crate::ffi::guard::{guarded, unsupported_call};
use crate::ffi::step::step;
use crate::instance::refusal::Refusal;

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
    let (t, h) = (current_communication_point, communication_step_size);
    guarded(instance, &calls::DO_STEP, |component| {
        // SAFETY: NULL or writable, as the master passes them; checked before the step, so
        // that a refusal changes nothing.
        let (Some(event), Some(terminate), Some(early), Some(last)) = (unsafe {
            (
                event_handling_needed.as_mut(),
                terminate_simulation.as_mut(),
                early_return.as_mut(),
                last_successful_time.as_mut(),
            )
        }) else {
            return Err(Refusal::NullArgument {
                what: "eventHandlingNeeded, terminateSimulation, earlyReturn or \
                       lastSuccessfulTime",
            });
        };
        step(component, t, h)?;
        // A step done: no event, no early return, and the time it reached.
        (*event, *terminate, *early) = (false, false, false);
        *last = component.instance.time();
        Ok(fmi3Status_fmi3OK)
    })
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
