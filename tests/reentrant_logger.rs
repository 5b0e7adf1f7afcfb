//! A master whose logger calls back into the FMU (some do, though no standard allows it): the
//! FMU hands its messages over only after the call is done with the instance, so the nested
//! calls meet an instance no other call is using. Run under valgrind by the leak check.

mod common;

use std::cell::{Cell, RefCell};
use std::ffi::{CStr, c_char, c_void};
use std::ptr;

use common::*;
use fmi_sys::fmi2::{
    Fmi2Binding, fmi2CallbackFunctions, fmi2Component, fmi2ComponentEnvironment, fmi2Status,
    fmi2String, fmi2Type_fmi2CoSimulation,
};

/// What the logger needs to call back: the library, the instance, and what it saw.
struct Master<'a> {
    fmu: &'a Fmi2Binding,
    component: Cell<fmi2Component>,
    depth: Cell<u32>,
    nested_mv: RefCell<Vec<(fmi2Status, f64)>>,
    messages: RefCell<Vec<String>>,
}

/// The logger, called by the FMU as `logger(env, name, status, category, "%s", message)`.
/// Declared with the message as a sixth fixed argument: on x86-64 and aarch64 Linux a variadic
/// call passes it in the same register, and defining a variadic function is not stable Rust.
unsafe extern "C" fn reentrant_logger(
    environment: fmi2ComponentEnvironment,
    _instance: fmi2String,
    _status: fmi2Status,
    _category: fmi2String,
    _format: fmi2String,
    message: *const c_char,
) {
    // SAFETY: the environment is the test's `Master`, alive for the whole test.
    let master = unsafe { &*(environment as *const Master) };
    // SAFETY: the FMU passes a NUL-terminated message.
    let text = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    master.messages.borrow_mut().push(text);
    if master.depth.get() >= 2 {
        return;
    }
    master.depth.set(master.depth.get() + 1);
    let c = master.component.get();
    let mut mv = f64::NAN;
    // SAFETY: the live instance; one reference, one value. A bad value makes the nested call
    // log too, so the logger is entered again (two levels deep at most).
    unsafe {
        let status = master.fmu.fmi2GetReal(c, &MV, 1, &mut mv);
        master.nested_mv.borrow_mut().push((status, mv));
        master.fmu.fmi2SetReal(c, &FS, 1, &-1.0);
        master.fmu.fmi2Reset(c);
    }
    master.depth.set(master.depth.get() - 1);
}

#[test]
fn a_logger_that_calls_the_fmu_meets_a_free_instance() {
    let fmu = load();
    let master = Master {
        fmu: &fmu,
        component: Cell::new(ptr::null_mut()),
        depth: Cell::new(0),
        nested_mv: RefCell::new(Vec::new()),
        messages: RefCell::new(Vec::new()),
    };
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        *const c_char,
    );
    type Variadic = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    );
    // SAFETY: the logger's real type differs only in being variadic (see above).
    let logger = unsafe { std::mem::transmute::<Fixed, Variadic>(reentrant_logger) };
    let callbacks = fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: &master as *const Master as *mut c_void,
    };
    let guid = guid();
    // SAFETY: valid strings; callbacks and environment outlive the instance.
    let c = unsafe {
        fmu.fmi2Instantiate(
            c"reentrant".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &callbacks,
            0,
            0,
        )
    };
    assert!(!c.is_null());
    master.component.set(c);
    // SAFETY: the live instance.
    unsafe {
        assert_eq!(fmu.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmu.fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmu.fmi2SetReal(c, &OP, 1, &40.0), OK);
        // A call out of sequence logs an error (the instance is now in the Error state); the
        // logger reads MV, sets a value (refused in Error: logged, logger entered again) and
        // resets the instance, all from inside the callback.
        assert_eq!(fmu.fmi2DoStep(c, 0.0, 0.01, 1), ERROR);
    }
    let nested = master.nested_mv.borrow();
    assert!(!nested.is_empty(), "the logger was called");
    assert_eq!(
        nested[0],
        (OK, 40.0),
        "the nested fmi2GetReal read the instance"
    );
    assert!(
        master
            .messages
            .borrow()
            .iter()
            .any(|m| m.contains("fmi2SetReal: not allowed in state Error")),
        "the nested call's message arrived: {:?}",
        master.messages.borrow()
    );
    // SAFETY: the live instance, freed once.
    unsafe { fmu.fmi2FreeInstance(c) };
}
