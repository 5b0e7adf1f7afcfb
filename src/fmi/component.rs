//! The instance behind an `fmi2Component`, the object behind an `fmi2FMUstate`, and the guard
//! every entry point runs through: pointer check, panic catch, status and log message.

use std::panic::{AssertUnwindSafe, catch_unwind};

use fmi_sys::fmi2::{
    fmi2Component, fmi2FMUstate, fmi2Status, fmi2Status_fmi2Error, fmi2Status_fmi2Fatal,
    fmi2Status_fmi2OK,
};

use super::logger::Logger;
use crate::slave::{FmiResult, Slave};
use crate::state_machine::Call;

/// Marks live instances, so a stale or foreign pointer is refused instead of used.
const COMPONENT_MAGIC: u64 = 0x5354_4943_5449_4f4e; // "STICTION"
const STATE_MAGIC: u64 = 0x5356_5354_4154_4531; // "SVSTATE1"

#[repr(C)]
pub struct Component {
    magic: u64,
    pub slave: Slave,
    pub logger: Logger,
}

#[repr(C)]
pub struct SavedState {
    magic: u64,
    pub slave: Slave,
}

impl Component {
    pub fn into_raw(slave: Slave, logger: Logger) -> fmi2Component {
        Box::into_raw(Box::new(Component {
            magic: COMPONENT_MAGIC,
            slave,
            logger,
        })) as fmi2Component
    }

    /// The instance behind `c`, or `None` for NULL or something that is not a live instance.
    ///
    /// # Safety
    /// `c` must be NULL or point to readable memory of at least 8 bytes.
    pub unsafe fn from_raw<'a>(c: fmi2Component) -> Option<&'a mut Component> {
        let component = c as *mut Component;
        // SAFETY: non-null, and the caller promises readable memory; the magic is checked
        // before anything else is read.
        unsafe {
            if component.is_null() || (*component).magic != COMPONENT_MAGIC {
                None
            } else {
                Some(&mut *component)
            }
        }
    }

    /// Frees an instance made by [`Component::into_raw`].
    ///
    /// # Safety
    /// `c` must be a live instance returned by `into_raw` and not used afterwards.
    pub unsafe fn free(c: fmi2Component) {
        // SAFETY: as promised by the caller; the magic is cleared so a second free is refused.
        unsafe {
            let component = c as *mut Component;
            (*component).magic = 0;
            drop(Box::from_raw(component));
        }
    }

    /// Logs the outcome of a call and turns it into a status.
    pub fn status(&mut self, result: FmiResult<()>) -> fmi2Status {
        match result {
            Ok(()) => fmi2Status_fmi2OK,
            Err(e) => self.fail(&e.0),
        }
    }

    /// Logs `message` as an error, moves the instance to the Error state (FMI 2.0: after
    /// fmi2Error only diagnosis, fmi2SetFMUstate, fmi2Reset or fmi2FreeInstance) and returns
    /// fmi2Error. The valve's state itself is untouched.
    pub fn fail(&mut self, message: &str) -> fmi2Status {
        self.slave.set_error();
        self.logger.error(message);
        fmi2Status_fmi2Error
    }
}

impl SavedState {
    pub fn into_raw(slave: Slave) -> fmi2FMUstate {
        Box::into_raw(Box::new(SavedState {
            magic: STATE_MAGIC,
            slave,
        })) as fmi2FMUstate
    }

    /// # Safety
    /// `s` must be NULL or point to readable memory of at least 8 bytes.
    pub unsafe fn from_raw<'a>(s: fmi2FMUstate) -> Option<&'a mut SavedState> {
        let state = s as *mut SavedState;
        // SAFETY: as for `Component::from_raw`.
        unsafe {
            if state.is_null() || (*state).magic != STATE_MAGIC {
                None
            } else {
                Some(&mut *state)
            }
        }
    }

    /// # Safety
    /// `s` must be a live state returned by `into_raw` and not used afterwards.
    pub unsafe fn free(s: fmi2FMUstate) {
        // SAFETY: as promised by the caller.
        unsafe {
            let state = s as *mut SavedState;
            (*state).magic = 0;
            drop(Box::from_raw(state));
        }
    }
}

/// Runs an entry point's body on a checked instance; a panic becomes fmi2Fatal and leaves the
/// instance in the Fatal state, where only fmi2FreeInstance is allowed.
pub fn guard(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Component) -> fmi2Status,
) -> fmi2Status {
    // SAFETY: an fmi2Component from the master is NULL or one this FMU returned.
    let Some(component) = (unsafe { Component::from_raw(c) }) else {
        return fmi2Status_fmi2Error;
    };
    match catch_unwind(AssertUnwindSafe(|| body(&mut *component))) {
        Ok(status) => status,
        Err(_) => {
            component.slave.set_fatal();
            component.logger.fatal(&format!(
                "{}: internal error (a bug in StictionValve); the instance can only be freed",
                call.name()
            ));
            fmi2Status_fmi2Fatal
        }
    }
}

/// A slice from a C array: empty when `n` is 0, `None` for a NULL pointer or an impossible size.
///
/// # Safety
/// A non-null `ptr` must point to `n` valid elements.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() || n > isize::MAX as usize / size_of::<T>().max(1) {
        None
    } else {
        // SAFETY: non-null, and the caller promises n valid elements.
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// A non-null `ptr` must point to `n` writable elements.
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() || n > isize::MAX as usize / size_of::<T>().max(1) {
        None
    } else {
        // SAFETY: non-null, and the caller promises n writable elements.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}
