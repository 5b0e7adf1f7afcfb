//! The instance behind an `fmi2Component`, the object behind an `fmi2FMUstate`, and the guard
//! every entry point runs through: pointer check, panic catch, status and log message.

use std::panic::{AssertUnwindSafe, catch_unwind};

use fmi_sys::fmi2::{
    fmi2Component, fmi2FMUstate, fmi2Status, fmi2Status_fmi2Error, fmi2Status_fmi2Fatal,
    fmi2Status_fmi2OK,
};

use super::logger::Logger;
use super::names::fmi2_name;
use crate::slave::{Slave, ValveResult};
use crate::state_machine::Call;

/// Marks live instances, so a stale or foreign pointer is refused instead of used.
const COMPONENT_MAGIC: u64 = 0x5354_4943_5449_4f4e; // "STICTION"

#[repr(C)]
pub struct Component {
    magic: u64,
    pub slave: Slave,
    pub logger: Logger,
    /// The call being served: its FMI 2.0 name goes in front of every message.
    call: Call,
    /// The FMU states this instance made and has not freed. A state pointer is looked up here
    /// before it is touched, so a stale, foreign or misplaced pointer (fmusim 0.0.39 passes the
    /// state itself to fmi2FreeFMUstate, not its address) is refused without being read.
    states: Vec<fmi2FMUstate>,
}

pub struct SavedState {
    pub slave: Slave,
}

impl Component {
    pub fn into_raw(slave: Slave, logger: Logger) -> fmi2Component {
        Box::into_raw(Box::new(Component {
            magic: COMPONENT_MAGIC,
            slave,
            logger,
            call: Call::Instantiate,
            states: Vec::new(),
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
    pub fn status(&mut self, result: ValveResult<()>) -> fmi2Status {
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
        self.logger
            .error(&format!("{}: {message}", fmi2_name(self.call)));
        fmi2Status_fmi2Error
    }
}

impl Component {
    /// A new FMU state owned by this instance.
    pub fn new_state(&mut self, slave: Slave) -> fmi2FMUstate {
        let state = Box::into_raw(Box::new(SavedState { slave })) as fmi2FMUstate;
        self.states.push(state);
        state
    }

    /// Where `pointer` stands among this instance's live states (compared, never read).
    fn live_index(&self, pointer: *const std::ffi::c_void) -> Option<usize> {
        self.states.iter().position(|&s| std::ptr::eq(s, pointer))
    }

    /// Whether `pointer` is one of this instance's live states (compared, never read).
    pub fn owns_state(&self, pointer: *const std::ffi::c_void) -> bool {
        self.live_index(pointer).is_some()
    }

    /// The state behind `s` if it is one of this instance's live states.
    pub fn state(&self, s: fmi2FMUstate) -> Option<&SavedState> {
        // SAFETY: a live state of this instance, made by `new_state`, not yet freed.
        self.owns_state(s)
            .then(|| unsafe { &*(s as *const SavedState) })
    }

    /// Overwrites one of this instance's live states; false if `s` is not one.
    pub fn overwrite_state(&mut self, s: fmi2FMUstate, slave: Slave) -> bool {
        if !self.owns_state(s) {
            return false;
        }
        // SAFETY: a live state of this instance; no other reference to it is held.
        unsafe { (*(s as *mut SavedState)).slave = slave };
        true
    }

    /// Frees one of this instance's live states; false if `s` is not one.
    pub fn free_state(&mut self, s: fmi2FMUstate) -> bool {
        let Some(index) = self.live_index(s) else {
            return false;
        };
        self.states.swap_remove(index);
        // SAFETY: made by `new_state` and removed from the live list, so freed once.
        drop(unsafe { Box::from_raw(s as *mut SavedState) });
        true
    }
}

impl Drop for Component {
    /// fmi2FreeInstance frees the states the master did not free.
    fn drop(&mut self) {
        for state in std::mem::take(&mut self.states) {
            // SAFETY: each was made by `new_state` and is in the list once.
            drop(unsafe { Box::from_raw(state as *mut SavedState) });
        }
    }
}

/// Runs an entry point's body on a checked instance: NULL or foreign pointers are refused, the
/// call sequence is checked first (so no body runs out of sequence), every message the body
/// logs is prefixed with the function's name, and a panic becomes fmi2Fatal and leaves the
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
    component.call = call;
    let status = if let Err(refusal) = component.slave.require(call) {
        component.fail(&refusal.0)
    } else {
        match catch_unwind(AssertUnwindSafe(|| {
            #[cfg(feature = "panic-probe")]
            if call == Call::GetStatus {
                panic!("panic probe: a test build's deliberate panic");
            }
            body(&mut *component)
        })) {
            Ok(status) => status,
            Err(_) => {
                component.slave.set_fatal();
                component.logger.fatal(&format!(
                    "{}: internal error (a bug in StictionValve); the instance can only be freed",
                    fmi2_name(call)
                ));
                fmi2Status_fmi2Fatal
            }
        }
    };
    // The call is done with the instance: from here on `component` is not used, so a logger
    // that calls back into the FMU finds it free.
    if let Some(outbox) = component.logger.outbox() {
        outbox.deliver();
    }
    status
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
