//! The FMU-state entry points, the same in FMI 2.0 and FMI 3.0 (the types are the same C
//! pointers): save, restore, free, serialise. A state pointer is compared with the instance's
//! live states before it is used. Each version passes its own row of its table.

use fmi_sys::fmi2::{fmi2Component, fmi2FMUstate, fmi2Status, fmi2Status_fmi2OK};

use crate::ffi::calls::Function;
use crate::ffi::guard::null_argument;
use crate::ffi::guard::{Component, guard, slice, slice_mut};
use crate::instance::State;
use crate::instance::saved_state;

/// The master's `fmi2FMUstate` variable behind `state`, for the functions that take its address.
/// A state itself in its place (fmusim 0.0.39 calls `fmi2FreeFMUstate(c, state)`) is refused by
/// comparing the pointer, never reading it; so is NULL.
fn state_slot<'a>(
    component: &mut Component,
    state: *mut fmi2FMUstate,
) -> Result<&'a mut fmi2FMUstate, fmi2Status> {
    if component.owns_state(state as *const std::ffi::c_void) {
        return Err(component.fail(
            "FMUstate is an FMU state itself, not the address of the variable that holds it: \
             pass &state",
        ));
    }
    // SAFETY: not one of this instance's states, so the master's pointer to its variable.
    match unsafe { state.as_mut() } {
        Some(slot) => Ok(slot),
        None => Err(null_argument(component, "FMUstate")),
    }
}

/// `guard` for the functions that take the address of the master's variable: `body` runs with
/// that variable once `state_slot` has accepted it.
fn guard_slot(
    c: fmi2Component,
    function: &'static Function,
    state: *mut fmi2FMUstate,
    body: impl FnOnce(&mut Component, &mut fmi2FMUstate) -> fmi2Status,
) -> fmi2Status {
    guard(c, function, |component| {
        match state_slot(component, state) {
            Ok(slot) => body(component, slot),
            Err(refused) => refused,
        }
    })
}

/// Stores `state` into the master's variable: a new state for NULL, else the live state there.
fn store_state(component: &mut Component, slot: &mut fmi2FMUstate, state: State) -> fmi2Status {
    if slot.is_null() {
        *slot = component.new_state(state);
    } else if !component.overwrite_state(*slot, state) {
        return component.fail("*FMUstate is neither NULL nor a live state of this instance");
    }
    fmi2Status_fmi2OK
}

/// # Safety
/// `state` points to the master's `fmi2FMUstate` variable (NULL or a state of this instance).
pub unsafe fn get(
    c: fmi2Component,
    function: &'static Function,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    guard_slot(c, function, state, |component, slot| {
        let snapshot = component.instance.snapshot();
        store_state(component, slot, snapshot)
    })
}

/// # Safety
/// `state` is NULL or a state of this FMU.
pub unsafe fn set(
    c: fmi2Component,
    function: &'static Function,
    state: fmi2FMUstate,
) -> fmi2Status {
    guard(c, function, |component| {
        match component.state(state).map(|saved| saved.state.clone()) {
            Some(saved) => {
                let result = component.instance.restore(&saved);
                component.status(result)
            }
            None => component.fail("FMUstate is NULL or not a live state of this instance"),
        }
    })
}

/// # Safety
/// `state` points to the master's `fmi2FMUstate` variable (NULL or a state of this instance).
pub unsafe fn free(
    c: fmi2Component,
    function: &'static Function,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    guard_slot(c, function, state, |component, slot| {
        if slot.is_null() {
            return fmi2Status_fmi2OK;
        }
        if !component.free_state(*slot) {
            return component.fail("*FMUstate is not a live state of this instance");
        }
        *slot = std::ptr::null_mut();
        fmi2Status_fmi2OK
    })
}

/// # Safety
/// `state` is a state of this FMU; `size` is writable.
pub unsafe fn serialized_size(
    c: fmi2Component,
    function: &'static Function,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    guard(c, function, |component| {
        let length = component
            .state(state)
            .map(|saved| saved_state::to_bytes(&saved.state).len());
        // SAFETY: NULL or writable.
        let (Some(length), Some(size)) = (length, unsafe { size.as_mut() }) else {
            return component
                .fail("FMUstate is not a live state of this instance, or size is NULL");
        };
        *size = length;
        fmi2Status_fmi2OK
    })
}

/// # Safety
/// `state` is a state of this FMU; `bytes` has room for `size` bytes.
pub unsafe fn serialize(
    c: fmi2Component,
    function: &'static Function,
    state: fmi2FMUstate,
    bytes: *mut u8,
    size: usize,
) -> fmi2Status {
    guard(c, function, |component| {
        let Some(serialized) = component
            .state(state)
            .map(|saved| saved_state::to_bytes(&saved.state))
        else {
            return component.fail("FMUstate is not a live state of this instance");
        };
        if size < serialized.len() {
            return component.fail(&format!(
                "size {size} is less than the {} bytes needed",
                serialized.len()
            ));
        }
        // SAFETY: the master promises `size` writable bytes.
        let Some(out) = (unsafe { slice_mut(bytes, serialized.len()) }) else {
            return null_argument(component, "serializedState");
        };
        out.copy_from_slice(&serialized);
        fmi2Status_fmi2OK
    })
}

/// # Safety
/// `bytes` holds `size` readable bytes; `state` points to the master's `fmi2FMUstate` variable.
pub unsafe fn deserialize(
    c: fmi2Component,
    function: &'static Function,
    bytes: *const u8,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    guard_slot(c, function, state, |component, slot| {
        // SAFETY: the master passes `size` readable bytes.
        let Some(input) = (unsafe { slice(bytes, size) }) else {
            return null_argument(component, "serializedState");
        };
        match saved_state::from_bytes(input) {
            Ok(state) => store_state(component, slot, state),
            Err(e) => component.fail(&e),
        }
    })
}
