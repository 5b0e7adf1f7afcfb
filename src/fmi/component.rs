//! The instance behind an `fmi2Component`, the object behind an `fmi2FMUstate`, and the guard
//! every entry point runs through: pointer check, panic catch, status and log message.

use std::panic::{AssertUnwindSafe, catch_unwind};

use fmi_sys::fmi2::{
    fmi2Component, fmi2FMUstate, fmi2Status, fmi2Status_fmi2Error, fmi2Status_fmi2Fatal,
    fmi2Status_fmi2OK,
};

use super::logger::Logger;
use super::names::{FmiVersion, name};
use crate::refusal::{Refusal, ValveResult};
use crate::slave::Slave;
use crate::state_machine::{Call, Interface};

/// Marks live instances, so a stale or foreign pointer is refused instead of used. Its upper
/// half is zero so that x86-64 compares all 64 bits with one instruction (an immediate is 32
/// bits, sign-extended): every call checks it.
const COMPONENT_MAGIC: u64 = u64::from_le_bytes(*b"STIC\0\0\0\0");
const _: () = assert!(COMPONENT_MAGIC as i32 as u64 == COMPONENT_MAGIC);

#[repr(C)]
pub struct Component {
    magic: u64,
    pub slave: Slave,
    pub logger: Logger,
    /// The call being served: its name, in the instance's FMI version, goes in front of every
    /// message.
    call: Call,
    pub version: FmiVersion,
    /// The FMU states this instance made and has not freed. A state pointer is looked up here
    /// before it is touched, so a stale, foreign or misplaced pointer (fmusim 0.0.39 passes the
    /// state itself to fmi2FreeFMUstate, not its address) is refused without being read.
    states: Vec<fmi2FMUstate>,
}

pub struct SavedState {
    pub slave: Slave,
}

impl Component {
    pub fn into_raw(slave: Slave, logger: Logger, version: FmiVersion) -> fmi2Component {
        Box::into_raw(Box::new(Component {
            magic: COMPONENT_MAGIC,
            slave,
            logger,
            call: Call::Instantiate,
            version,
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

    /// Settles what the hot step may take as given until the next call that goes the full
    /// way: every such call ends here ([`guarded`], [`finish`]).
    fn settle(&mut self) {
        let logger = &self.logger;
        self.slave.settle_usual_step(|| logger.events_enabled());
    }

    /// Logs the outcome of a call and turns it into a status.
    #[inline]
    pub fn status(&mut self, result: ValveResult<()>) -> fmi2Status {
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
        self.slave.set_error();
        self.logger.error(&format!("{function}: {message}"));
        fmi2Status_fmi2Error
    }

    /// Logs `message` as an error, moves the instance to the Error state (FMI 2.0: after
    /// fmi2Error only diagnosis, fmi2SetFMUstate, fmi2Reset or fmi2FreeInstance) and returns
    /// fmi2Error. The valve's state itself is untouched.
    #[cold]
    #[inline(never)]
    pub fn fail(&mut self, message: &str) -> fmi2Status {
        self.slave.set_error();
        self.logger
            .error(&format!("{}: {message}", name(self.version, self.call)));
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
#[inline]
pub fn guard(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Component) -> fmi2Status,
) -> fmi2Status {
    guarded(c, call, |component| Ok(body(component)))
}

/// [`guard`] for a body that answers with a refusal or a status: the hot entry points (get,
/// set, step), whose successful path then makes no call at all. Everything else (messages,
/// panics, handing queued log messages over) happens in [`finish`], out of line.
#[inline]
pub fn guarded(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut Component) -> ValveResult<fmi2Status>,
) -> fmi2Status {
    // SAFETY: an fmi2Component from the master is NULL or one this FMU returned.
    let Some(component) = (unsafe { Component::from_raw(c) }) else {
        return fmi2Status_fmi2Error;
    };
    component.call = call;
    let outcome = match component.slave.require(call) {
        Ok(()) => catch_unwind(AssertUnwindSafe(|| {
            #[cfg(feature = "panic-probe")]
            if call == Call::GetStatus {
                panic!("panic probe: a test build's deliberate panic");
            }
            body(&mut *component)
        })),
        Err(refusal) => Ok(Err(refusal)),
    };
    match outcome {
        Ok(Ok(status)) if !component.logger.has_queued() => {
            // A Model Exchange call that succeeds was made on a Model Exchange instance, which
            // is never settled (and one made on a Co-Simulation instance is refused, and
            // settles in `finish`): nothing to do, and `call` is a constant here.
            if call.interface() != Some(Interface::ModelExchange) {
                component.settle();
            }
            status
        }
        outcome => finish(component, outcome),
    }
}

/// The body of a hot entry point: the call's arguments, and what to do with them. A trait with
/// always-inlined methods rather than a closure, so that [`hot_path`] and [`in_full`] each get
/// the body inlined, not a shared out-of-line copy.
pub trait HotBody: Copy {
    /// The call in full: done, or refused with why.
    fn run(self, component: &mut Component) -> ValveResult<()>;

    /// The usual case of the call, on the hot path: true when done as [`Self::run`] would
    /// have done it; false when it declines, having changed nothing, and `run` must be asked.
    /// It is given the valve alone, so nothing it does can log (and nothing is left to
    /// deliver after it). By default it declines.
    #[inline(always)]
    fn run_usual(self, _slave: &mut Slave) -> bool {
        false
    }
}

/// A hot body that needs the valve alone (get, set): its usual case is the call itself, its
/// refusal dropped (`run` says it again, out of line).
pub trait OnSlave: Copy {
    fn on(self, slave: &mut Slave) -> ValveResult<()>;
}

impl<B: OnSlave> HotBody for B {
    #[inline(always)]
    fn run(self, component: &mut Component) -> ValveResult<()> {
        self.on(&mut component.slave)
    }

    #[inline(always)]
    fn run_usual(self, slave: &mut Slave) -> bool {
        self.on(slave).is_ok()
    }
}

/// An FMI 3.0 function that has no place in the core's call table (the types the valve has no
/// variables of; the features it does not have: clocks, configuration mode, scheduled
/// execution): the instance is checked, `body` runs under the panic guard, and its refusal is
/// logged under `function`'s name.
pub fn outside_the_table(
    c: fmi2Component,
    function: &'static str,
    body: impl FnOnce(&mut Component) -> ValveResult<fmi2Status>,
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

/// A hot entry point (get, set, step): [`guarded`]'s checks and the body's usual case,
/// arranged so that the successful call makes no call of its own and every other way out is a
/// tail call. A declined or refused call has changed nothing (every check comes before the
/// first change), so the same body simply runs again in full through [`guarded`], out of line,
/// which does the rarer cases and writes the refusals' messages: one code path, and the hot one
/// never carries a refusal's payload.
#[inline(always)]
pub fn hot_path(c: fmi2Component, call: Call, body: impl HotBody) -> fmi2Status {
    hot_path_else(c, call, body, || in_full(c, call, body))
}

/// [`hot_path`] with the way out of line given: `in_full` runs the same body in full (a C
/// function that takes the call's own arguments, for the one-value calls: it cannot unwind and
/// needs nothing stored, so it is reached by a jump).
#[inline(always)]
pub fn hot_path_else(
    c: fmi2Component,
    call: Call,
    body: impl HotBody,
    in_full: impl FnOnce() -> fmi2Status,
) -> fmi2Status {
    // SAFETY: an fmi2Component from the master is NULL or one this FMU returned.
    if let Some(component) = unsafe { Component::from_raw(c) }
        && component.slave.require(call).is_ok()
        && let Some(status) = usual_case(component, call, body)
    {
        return status;
    }
    in_full()
}

/// The usual case of `body` under the panic guard: the status when it was done (or panicked),
/// `None` when it declined. The call's name is only for messages, so it is recorded on the way
/// that writes one; the usual case has the valve alone, so it cannot have queued a message.
#[inline(always)]
fn usual_case(component: &mut Component, call: Call, body: impl HotBody) -> Option<fmi2Status> {
    match catch_unwind(AssertUnwindSafe(|| body.run_usual(&mut component.slave))) {
        Ok(true) => Some(fmi2Status_fmi2OK),
        Ok(false) => None,
        Err(panic) => {
            component.call = call;
            Some(finish(component, Err(panic)))
        }
    }
}

/// A step: `plain`'s usual case on the hot path, else in full, out of line: `logged` when the
/// instance logs step events (the logging body calls a formatter per event and needs the
/// logger), `plain` otherwise. The usual step asks nothing of the call sequence or the logger:
/// the last full call settled both (`Slave::settle_usual_step`).
#[inline(always)]
pub fn unless_logging_events(
    c: fmi2Component,
    plain: impl HotBody,
    logged: impl HotBody,
) -> fmi2Status {
    // SAFETY: an fmi2Component from the master is NULL or one this FMU returned.
    if let Some(component) = unsafe { Component::from_raw(c) } {
        if let Some(status) = usual_case(component, Call::DoStep, plain) {
            return status;
        }
        if component.logger.events_enabled() {
            return step_in_full(c, logged);
        }
    }
    step_in_full(c, plain)
}

/// [`in_full`] for a step, as a C function: it cannot unwind (its panics are caught inside), so
/// the hot step reaches it by a jump and keeps no frame of its own.
#[inline(never)]
extern "C" fn step_in_full<B: HotBody>(c: fmi2Component, body: B) -> fmi2Status {
    in_full(c, Call::DoStep, body)
}

/// The call of [`hot_path`] that its usual case declined (or NULL, or out of sequence), run in
/// full: it does the rarer case or says why not.
#[inline(never)]
pub fn in_full(c: fmi2Component, call: Call, body: impl HotBody) -> fmi2Status {
    guarded(c, call, |component| {
        body.run(component)?;
        Ok(fmi2Status_fmi2OK)
    })
}

/// The end of a call that refused, panicked or logged: the message is written, the instance
/// moves to Error or Fatal, and the queued messages go to the master's logger once the call
/// is done with the instance (so a logger that calls back into the FMU finds it free).
#[cold]
#[inline(never)]
fn finish(
    component: &mut Component,
    outcome: std::thread::Result<ValveResult<fmi2Status>>,
) -> fmi2Status {
    // Writing a message must not unwind into the master either.
    catch_unwind(AssertUnwindSafe(|| {
        let status = match outcome {
            Ok(Ok(status)) => status,
            Ok(Err(refusal)) => component.refused(refusal),
            Err(_) => {
                component.slave.set_fatal();
                component.logger.fatal(&format!(
                    "{}: internal error (a bug in StictionValve); the instance can only be freed",
                    name(component.version, component.call)
                ));
                fmi2Status_fmi2Fatal
            }
        };
        // Before the messages go: a logger may call back into the instance.
        component.settle();
        if let Some(outbox) = component.logger.outbox() {
            outbox.deliver();
        }
        status
    }))
    .unwrap_or(fmi2Status_fmi2Fatal)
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

/// Whether two arrays of `n` elements may be made from these pointers: any when `n` is 0, else
/// neither NULL and `n` a possible size. One set of tests for both arrays, as every get and
/// set asks this.
#[inline(always)]
fn pair_possible<In, Out>(vrs: *const In, values: *const Out, n: usize) -> bool {
    let largest = size_of::<In>().max(size_of::<Out>()).max(1);
    n == 0 || !(vrs.is_null() || values.is_null() || n > isize::MAX as usize / largest)
}

/// The arrays of a set call; `None` for NULL pointers or an impossible size.
///
/// # Safety
/// Non-null pointers must point to `n` valid elements.
#[inline(always)]
pub unsafe fn arrays<'a, In, Out>(
    vrs: *const In,
    values: *const Out,
    n: usize,
) -> Option<(&'a [In], &'a [Out])> {
    if !pair_possible(vrs, values, n) {
        None
    } else if n == 0 {
        Some((&[], &[]))
    } else {
        // SAFETY: non-null, and the caller promises n valid elements each.
        Some(unsafe {
            (
                std::slice::from_raw_parts(vrs, n),
                std::slice::from_raw_parts(values, n),
            )
        })
    }
}

/// The arrays of a get call; `None` for NULL pointers or an impossible size.
///
/// # Safety
/// Non-null pointers must point to `n` valid elements, those of `values` writable.
#[inline(always)]
pub unsafe fn arrays_mut<'a, In, Out>(
    vrs: *const In,
    values: *mut Out,
    n: usize,
) -> Option<(&'a [In], &'a mut [Out])> {
    if !pair_possible(vrs, values, n) {
        None
    } else if n == 0 {
        Some((&[], &mut []))
    } else {
        // SAFETY: non-null, and the caller promises n valid (writable) elements each.
        Some(unsafe {
            (
                std::slice::from_raw_parts(vrs, n),
                std::slice::from_raw_parts_mut(values, n),
            )
        })
    }
}
