//! The FMI 2.0 Co-Simulation functions: the step, and the status queries of an asynchronous
//! step this FMU never takes.

use fmi_sys::fmi2::{
    fmi2Boolean, fmi2Component, fmi2Integer, fmi2Real, fmi2Status, fmi2Status_fmi2Discard,
    fmi2Status_fmi2OK, fmi2StatusKind, fmi2StatusKind_fmi2LastSuccessfulTime,
    fmi2StatusKind_fmi2Terminated, fmi2String, fmi2ValueReference,
};

use super::calls;
use super::common::unsupported;
use crate::ffi::guard::{Component, guard, guarded, null_argument, slice};
use crate::ffi::step::step;

/// # Safety
/// `c` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    guard(c, &calls::SET_REAL_INPUT_DERIVATIVES, |component| {
        // SAFETY: the master passes arrays of nvr elements.
        let (Some(vrs), Some(orders), Some(values)) = (
            unsafe { slice(vr, nvr) },
            unsafe { slice(order, nvr) },
            unsafe { slice(value, nvr) },
        ) else {
            return null_argument(component, "vr, order or value");
        };
        let result = component
            .instance
            .set_input_derivatives(vrs, orders, values);
        component.status(result)
    })
}

/// # Safety
/// `c` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    guard(c, &calls::GET_REAL_OUTPUT_DERIVATIVES, |component| {
        unsupported(component, "maxOutputDerivativeOrder is 0")
    })
}

/// # Safety
/// `c` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    let (t, h) = (current_communication_point, communication_step_size);
    guarded(c, &calls::DO_STEP, |component| {
        step(component, t, h)?;
        Ok(fmi2Status_fmi2OK)
    })
}

/// # Safety
/// `c` is NULL or an instance of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    guard(c, &calls::CANCEL_STEP, |component| {
        component.fail("there is no step to cancel; fmi2DoStep never returns fmi2Pending")
    })
}

/// Checks the state and the output pointer of a status query, then answers it.
fn status_query<T>(
    component: &mut Component,
    value: *mut T,
    answer: impl FnOnce(&Component) -> Option<T>,
) -> fmi2Status {
    // SAFETY: the master passes NULL or a writable pointer.
    let Some(out) = (unsafe { value.as_mut() }) else {
        return null_argument(component, "value");
    };
    match answer(component) {
        Some(v) => {
            *out = v;
            fmi2Status_fmi2OK
        }
        // The standard's answer for information the instance cannot give: steps are synchronous.
        None => fmi2Status_fmi2Discard,
    }
}

/// # Safety
/// `value` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    guard(c, &calls::GET_STATUS, |component| {
        // Test builds only: the tests check that the guard catches a panic on every platform.
        if cfg!(feature = "panic-probe") {
            panic!("panic probe: a test build's deliberate panic");
        }
        status_query(component, value, |_| None)
    })
}

/// # Safety
/// `value` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    guard(c, &calls::GET_REAL_STATUS, |component| {
        status_query(component, value, |component| {
            (kind == fmi2StatusKind_fmi2LastSuccessfulTime).then(|| component.instance.time())
        })
    })
}

/// # Safety
/// `value` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    guard(c, &calls::GET_INTEGER_STATUS, |component| {
        status_query(component, value, |_| None)
    })
}

/// # Safety
/// `value` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    guard(c, &calls::GET_BOOLEAN_STATUS, |component| {
        // The FMU never asks the master to stop.
        status_query(component, value, |_| {
            (kind == fmi2StatusKind_fmi2Terminated).then_some(0)
        })
    })
}

/// # Safety
/// `value` is NULL or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    _kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    guard(c, &calls::GET_STRING_STATUS, |component| {
        status_query(component, value, |_| None)
    })
}
