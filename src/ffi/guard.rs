//! The instance behind an `fmi2Component`, the object behind an `fmi2FMUstate`, and the guard
//! every entry point runs through: pointer check, panic catch, status and log message.

use std::panic::{AssertUnwindSafe, catch_unwind};

use fmi_sys::fmi2::{
    fmi2Component, fmi2FMUstate, fmi2Status, fmi2Status_fmi2Error, fmi2Status_fmi2Fatal,
    fmi2Status_fmi2OK,
};

use super::calls::Function;
use super::logger::Logger;
use crate::instance::refusal::{CallResult, Refusal};
use crate::instance::{Instance, State};

/// Marks live instances, so a stale or foreign pointer is refused instead of used. Its upper
/// half is zero so that x86-64 compares all 64 bits with one instruction (an immediate is 32
/// bits, sign-extended): every call checks it.
const COMPONENT_MAGIC: u64 = u64::from_le_bytes(*b"STIC\0\0\0\0");
const _: () = assert!(COMPONENT_MAGIC as i32 as u64 == COMPONENT_MAGIC);

#[repr(C)]
pub struct Component {
    magic: u64,
    pub instance: Instance,
    pub logger: Logger,
    /// The function being served: its name goes in front of every message.
    function: &'static Function,
    /// The FMU states this instance made and has not freed. A state pointer is looked up here
    /// before it is touched, so a stale, foreign or misplaced pointer (fmusim 0.0.39 passes the
    /// state itself to fmi2FreeFMUstate, not its address) is refused without being read.
    states: Vec<fmi2FMUstate>,
}

/// What an `fmi2FMUstate` points to.
pub struct SavedState {
    pub state: State,
}

impl Component {
    /// `instantiate` is the version's instantiate row: it names the instance's version until
    /// the first call.
    pub fn into_raw(
        instance: Instance,
        logger: Logger,
        instantiate: &'static Function,
    ) -> fmi2Component {
        Box::into_raw(Box::new(Component {
            magic: COMPONENT_MAGIC,
            instance,
            logger,
            function: instantiate,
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
    #[inline]
    pub fn status(&mut self, result: CallResult<()>) -> fmi2Status {
        match result {
            Ok(()) => fmi2Status_fmi2OK,
            Err(refusal) => self.refused(refusal),
        }
    }

    /// A refusal's message, written here and only here: out of line, so that the entry points
    /// carry no formatting.
    #[cold]
    #[inline(never)]
    pub fn refused(&mut self, refusal: Refusal) -> fmi2Status {
        self.fail(&refusal.to_string())
    }

    /// [`Self::fail`] for a function that has no place in the core's call table (the FMI 3.0
    /// features the valve does not have: clocks, configuration mode, scheduled execution...).
    #[cold]
    #[inline(never)]
    pub fn fail_as(&mut self, function: &str, message: &str) -> fmi2Status {
        self.instance.set_error();
        self.logger.error(&format!("{function}: {message}"));
        fmi2Status_fmi2Error
    }

    /// Logs `message` as an error, moves the instance to the Error state (FMI 2.0: after
    /// fmi2Error only diagnosis, fmi2SetFMUstate, fmi2Reset or fmi2FreeInstance) and returns
    /// fmi2Error. The valve's state itself is untouched.
    #[cold]
    #[inline(never)]
    pub fn fail(&mut self, message: &str) -> fmi2Status {
        self.instance.set_error();
        self.logger
            .error(&format!("{}: {message}", self.function.name));
        fmi2Status_fmi2Error
    }
}

impl Component {
    /// A new FMU state owned by this instance.
    pub fn new_state(&mut self, state: State) -> fmi2FMUstate {
        let saved = Box::into_raw(Box::new(SavedState { state })) as fmi2FMUstate;
        self.states.push(saved);
        saved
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
    pub fn overwrite_state(&mut self, s: fmi2FMUstate, state: State) -> bool {
        if !self.owns_state(s) {
            return false;
        }
        // SAFETY: a live state of this instance; no other reference to it is held.
        unsafe { (*(s as *mut SavedState)).state = state };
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

/// Every entry point's one path: NULL or foreign pointers are refused, the call is checked
/// against its row of the version's table first (so no body runs out of sequence and the
/// instance's methods never check it again), the body runs under the panic guard, and
/// anything but a plain success (a refusal, a panic, messages to deliver) ends in [`finish`],
/// out of line, which writes the message under the function's name. A panic becomes
/// fmi2Fatal and leaves the instance in the Fatal state, where only fmi2FreeInstance is
/// allowed.
pub fn guarded(
    c: fmi2Component,
    function: &'static Function,
    body: impl FnOnce(&mut Component) -> CallResult<fmi2Status>,
) -> fmi2Status {
    // SAFETY: an fmi2Component from the master is NULL or one this FMU returned.
    let Some(component) = (unsafe { Component::from_raw(c) }) else {
        return fmi2Status_fmi2Error;
    };
    component.function = function;
    let (interface, mode) = (component.instance.interface(), component.instance.mode());
    let outcome = match function.check(interface, mode) {
        Ok(()) => catch_unwind(AssertUnwindSafe(|| body(&mut *component))),
        Err(refusal) => Ok(Err(refusal)),
    };
    match outcome {
        Ok(Ok(status)) if !component.logger.has_queued() => status,
        outcome => finish(component, outcome),
    }
}

/// [`guarded`] for a body that answers with a status itself (and logs its own refusals).
pub fn guard(
    c: fmi2Component,
    function: &'static Function,
    body: impl FnOnce(&mut Component) -> fmi2Status,
) -> fmi2Status {
    guarded(c, function, |component| Ok(body(component)))
}

/// An FMI 3.0 function that has no place in the core's call table (the types the valve has no
/// variables of; the features it does not have: clocks, configuration mode, scheduled
/// execution): the instance is checked, `body` runs under the panic guard, and its refusal is
/// logged under `function`'s name.
pub fn outside_the_table(
    c: fmi2Component,
    function: &'static str,
    body: impl FnOnce(&mut Component) -> CallResult<fmi2Status>,
) -> fmi2Status {
    // SAFETY: an instance pointer from the master is NULL or one this FMU returned.
    let Some(component) = (unsafe { Component::from_raw(c) }) else {
        return fmi2Status_fmi2Error;
    };
    let status = catch_unwind(AssertUnwindSafe(|| match body(&mut *component) {
        Ok(status) => status,
        Err(refusal) => component.fail_as(function, &refusal.to_string()),
    }))
    .unwrap_or(fmi2Status_fmi2Fatal);
    finish(component, Ok(Ok(status)))
}

/// A function the valve does not support: fmi3Error and a message that names it and says why
/// (the instance goes to the Error state, as after any error).
pub fn unsupported_call(c: fmi2Component, function: &'static str, why: &'static str) -> fmi2Status {
    outside_the_table(c, function, |component| {
        Ok(component.fail_as(function, &format!("not supported: {why}")))
    })
}

/// The end of a call that refused, panicked or logged: the message is written, the instance
/// moves to Error or Fatal, and the queued messages go to the master's logger once the call
/// is done with the instance (so a logger that calls back into the FMU finds it free).
#[cold]
#[inline(never)]
fn finish(
    component: &mut Component,
    outcome: std::thread::Result<CallResult<fmi2Status>>,
) -> fmi2Status {
    // Writing a message must not unwind into the master either.
    catch_unwind(AssertUnwindSafe(|| {
        let status = match outcome {
            Ok(Ok(status)) => status,
            Ok(Err(refusal)) => component.refused(refusal),
            Err(_) => {
                component.instance.set_fatal();
                component.logger.fatal(&format!(
                    "{}: internal error (a bug in StictionValve); the instance can only be freed",
                    component.function.name
                ));
                fmi2Status_fmi2Fatal
            }
        };
        // After the call is done with the instance: a logger may call back into it.
        if let Some(outbox) = component.logger.outbox() {
            outbox.deliver();
        }
        status
    }))
    .unwrap_or(fmi2Status_fmi2Fatal)
}

/// A NULL pointer where the call needs an argument.
#[cold]
#[inline(never)]
pub fn null_argument(component: &mut Component, what: &'static str) -> fmi2Status {
    component.refused(Refusal::NullArgument { what })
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
