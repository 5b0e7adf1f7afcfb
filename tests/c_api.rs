//! SPEC section 4 through the C API of the built library: every bad input gets fmi2Error (or
//! NULL) with a log message, and nothing is lost.

mod common;

use std::ffi::CString;
use std::ptr;

use common::*;
use fmi_sys::fmi2::{fmi2FMUstate, fmi2Type_fmi2CoSimulation, fmi2Type_fmi2ModelExchange};

#[test]
fn all_44_functions_are_exported() {
    let fmu = load();
    assert!(fmu.fmi2Instantiate.is_ok() && fmu.fmi2DoStep.is_ok());
    let missing: Vec<&str> = [
        ("fmi2GetTypesPlatform", fmu.fmi2GetTypesPlatform.is_ok()),
        ("fmi2GetVersion", fmu.fmi2GetVersion.is_ok()),
        ("fmi2SetDebugLogging", fmu.fmi2SetDebugLogging.is_ok()),
        ("fmi2Instantiate", fmu.fmi2Instantiate.is_ok()),
        ("fmi2FreeInstance", fmu.fmi2FreeInstance.is_ok()),
        ("fmi2SetupExperiment", fmu.fmi2SetupExperiment.is_ok()),
        (
            "fmi2EnterInitializationMode",
            fmu.fmi2EnterInitializationMode.is_ok(),
        ),
        (
            "fmi2ExitInitializationMode",
            fmu.fmi2ExitInitializationMode.is_ok(),
        ),
        ("fmi2Terminate", fmu.fmi2Terminate.is_ok()),
        ("fmi2Reset", fmu.fmi2Reset.is_ok()),
        ("fmi2GetReal", fmu.fmi2GetReal.is_ok()),
        ("fmi2GetInteger", fmu.fmi2GetInteger.is_ok()),
        ("fmi2GetBoolean", fmu.fmi2GetBoolean.is_ok()),
        ("fmi2GetString", fmu.fmi2GetString.is_ok()),
        ("fmi2SetReal", fmu.fmi2SetReal.is_ok()),
        ("fmi2SetInteger", fmu.fmi2SetInteger.is_ok()),
        ("fmi2SetBoolean", fmu.fmi2SetBoolean.is_ok()),
        ("fmi2SetString", fmu.fmi2SetString.is_ok()),
        ("fmi2GetFMUstate", fmu.fmi2GetFMUstate.is_ok()),
        ("fmi2SetFMUstate", fmu.fmi2SetFMUstate.is_ok()),
        ("fmi2FreeFMUstate", fmu.fmi2FreeFMUstate.is_ok()),
        (
            "fmi2SerializedFMUstateSize",
            fmu.fmi2SerializedFMUstateSize.is_ok(),
        ),
        ("fmi2SerializeFMUstate", fmu.fmi2SerializeFMUstate.is_ok()),
        (
            "fmi2DeSerializeFMUstate",
            fmu.fmi2DeSerializeFMUstate.is_ok(),
        ),
        (
            "fmi2GetDirectionalDerivative",
            fmu.fmi2GetDirectionalDerivative.is_ok(),
        ),
        (
            "fmi2SetRealInputDerivatives",
            fmu.fmi2SetRealInputDerivatives.is_ok(),
        ),
        (
            "fmi2GetRealOutputDerivatives",
            fmu.fmi2GetRealOutputDerivatives.is_ok(),
        ),
        ("fmi2DoStep", fmu.fmi2DoStep.is_ok()),
        ("fmi2CancelStep", fmu.fmi2CancelStep.is_ok()),
        ("fmi2GetStatus", fmu.fmi2GetStatus.is_ok()),
        ("fmi2GetRealStatus", fmu.fmi2GetRealStatus.is_ok()),
        ("fmi2GetIntegerStatus", fmu.fmi2GetIntegerStatus.is_ok()),
        ("fmi2GetBooleanStatus", fmu.fmi2GetBooleanStatus.is_ok()),
        ("fmi2GetStringStatus", fmu.fmi2GetStringStatus.is_ok()),
        ("fmi2EnterEventMode", fmu.fmi2EnterEventMode.is_ok()),
        ("fmi2NewDiscreteStates", fmu.fmi2NewDiscreteStates.is_ok()),
        (
            "fmi2EnterContinuousTimeMode",
            fmu.fmi2EnterContinuousTimeMode.is_ok(),
        ),
        (
            "fmi2CompletedIntegratorStep",
            fmu.fmi2CompletedIntegratorStep.is_ok(),
        ),
        ("fmi2SetTime", fmu.fmi2SetTime.is_ok()),
        (
            "fmi2SetContinuousStates",
            fmu.fmi2SetContinuousStates.is_ok(),
        ),
        ("fmi2GetDerivatives", fmu.fmi2GetDerivatives.is_ok()),
        ("fmi2GetEventIndicators", fmu.fmi2GetEventIndicators.is_ok()),
        (
            "fmi2GetContinuousStates",
            fmu.fmi2GetContinuousStates.is_ok(),
        ),
        (
            "fmi2GetNominalsOfContinuousStates",
            fmu.fmi2GetNominalsOfContinuousStates.is_ok(),
        ),
    ]
    .into_iter()
    .filter(|(_, ok)| !ok)
    .map(|(name, _)| name)
    .collect();
    assert!(missing.is_empty(), "missing: {missing:?}");
}

#[test]
fn instantiate_refuses_wrong_guid_type_and_null_arguments() {
    let fmu = load();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    assert!(
        Instance::try_new(&fmu, "wrong-guid", fmi2Type_fmi2CoSimulation, &wrong, false).is_none()
    );
    assert!(
        messages_of("wrong-guid")
            .iter()
            .any(|m| m.contains("does not match")),
        "{:?}",
        messages_of("wrong-guid")
    );
    assert!(
        Instance::try_new(&fmu, "me-type", fmi2Type_fmi2ModelExchange, &guid(), false).is_some(),
        "Model Exchange is accepted"
    );
    assert!(Instance::try_new(&fmu, "bad-type", 7, &guid(), false).is_none());
    assert!(
        messages_of("bad-type")
            .iter()
            .any(|m| m.contains("neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"))
    );
    let callbacks = callbacks();
    // SAFETY: NULL arguments are what is being tested.
    unsafe {
        let g = guid();
        assert!(
            fmu.fmi2Instantiate(
                ptr::null(),
                fmi2Type_fmi2CoSimulation,
                g.as_ptr(),
                ptr::null(),
                &callbacks,
                0,
                0
            )
            .is_null()
        );
        assert!(
            fmu.fmi2Instantiate(
                c"x".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                ptr::null(),
                ptr::null(),
                &callbacks,
                0,
                0
            )
            .is_null()
        );
        assert!(
            fmu.fmi2Instantiate(
                c"x".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                g.as_ptr(),
                ptr::null(),
                ptr::null(),
                0,
                0
            )
            .is_null()
        );
    }
}

#[test]
fn null_component_is_an_error_everywhere() {
    let fmu = load();
    let c = ptr::null_mut();
    let vr = [MV];
    let mut real = [0.0];
    // SAFETY: NULL components are what is being tested.
    unsafe {
        assert_eq!(fmu.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), ERROR);
        assert_eq!(fmu.fmi2EnterInitializationMode(c), ERROR);
        assert_eq!(fmu.fmi2ExitInitializationMode(c), ERROR);
        assert_eq!(fmu.fmi2DoStep(c, 0.0, 0.01, 0), ERROR);
        assert_eq!(fmu.fmi2GetReal(c, vr.as_ptr(), 1, real.as_mut_ptr()), ERROR);
        assert_eq!(fmu.fmi2SetReal(c, vr.as_ptr(), 1, real.as_ptr()), ERROR);
        assert_eq!(fmu.fmi2Terminate(c), ERROR);
        assert_eq!(fmu.fmi2Reset(c), ERROR);
        assert_eq!(fmu.fmi2SetDebugLogging(c, 1, 0, ptr::null()), ERROR);
        let mut state: fmi2FMUstate = ptr::null_mut();
        assert_eq!(fmu.fmi2GetFMUstate(c, &mut state), ERROR);
        assert!(state.is_null());
        fmu.fmi2FreeInstance(c);
    }
}

#[test]
fn null_arrays_and_unknown_references_are_errors() {
    let fmu = load();
    let valve = Instance::running(&fmu, "null-arrays", 32.22, 26.72, 1, 10.0);
    // SAFETY: NULL arrays with nvr > 0 are what is being tested.
    unsafe {
        assert_eq!(
            fmu.fmi2GetReal(valve.c, ptr::null(), 1, ptr::null_mut()),
            ERROR
        );
        assert_eq!(fmu.fmi2SetReal(valve.c, ptr::null(), 1, ptr::null()), ERROR);
        assert_eq!(
            fmu.fmi2GetReal(valve.c, ptr::null(), 0, ptr::null_mut()),
            OK
        );
    }
    assert!(valve.logged("NULL pointer"));
    assert_eq!(valve.get_real(999), Err(ERROR));
    assert!(valve.logged("unknown value reference 999"));
    assert_eq!(valve.set_reals(&[77], &[1.0]), ERROR);
    assert_eq!(valve.mv(), 10.0, "nothing was lost");
}

#[test]
fn bad_parameters_are_refused_with_the_variable_named() {
    let fmu = load();
    let cases: [(&str, u32, f64, &str); 4] = [
        ("fs-negative", FS, -1.0, "fs = -1"),
        ("fd-nan", FD, f64::NAN, "fd = NaN"),
        ("fs-inf", FS, f64::INFINITY, "fs = inf"),
        ("fs-nan", FS, f64::NAN, "fs = NaN"),
    ];
    for (name, vr, value, message) in cases {
        let valve = Instance::initialising(&fmu, name);
        assert_eq!(valve.set_reals(&[vr], &[value]), ERROR, "{name}");
        assert!(valve.logged(message), "{name}: {:?}", valve.messages());
        // Nothing was changed: the defaults are still there to read.
        assert_eq!(valve.get_real(FS), Ok(32.22));
        assert_eq!(valve.get_real(FD), Ok(26.72));
        assert_in_error_state(&valve);
    }
    let valve = Instance::initialising(&fmu, "model-9");
    assert_eq!(valve.set_integers(&[MODEL], &[9]), ERROR);
    assert!(valve.logged("model = 9"));
    assert_in_error_state(&valve);

    // |fd| > fs is a relation, checked when initialisation ends.
    let valve = Instance::initialising(&fmu, "fd-beyond-fs");
    assert_eq!(valve.set_reals(&[FS, FD], &[1.0, 2.0]), OK);
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmu.fmi2ExitInitializationMode(valve.c) }, ERROR);
    assert!(valve.logged("exceeds fs"));
    assert_in_error_state(&valve);
}

/// After fmi2Error the instance only allows diagnosis and recovery (FMI 2.0 section 2.1.3):
/// outputs are readable, a step is refused, and fmi2Reset starts again.
fn assert_in_error_state(valve: &Instance) {
    assert!(valve.get_real(MV).is_ok(), "outputs stay readable");
    assert_eq!(valve.step(0.0, 0.01), ERROR);
    assert!(
        valve.logged("not allowed in state Error"),
        "{:?}",
        valve.messages()
    );
    // SAFETY: a live instance.
    assert_eq!(unsafe { valve.fmu.fmi2Reset(valve.c) }, OK);
    assert_eq!(
        valve.set_reals(&[FS], &[10.0]),
        OK,
        "usable again after fmi2Reset"
    );
}

/// Saves the instance's state, for going on after an error as FMI 2.0 prescribes.
fn save(valve: &Instance) -> fmi2FMUstate {
    let mut state: fmi2FMUstate = ptr::null_mut();
    // SAFETY: a live instance and a NULL slot.
    assert_eq!(
        unsafe { valve.fmu.fmi2GetFMUstate(valve.c, &mut state) },
        OK
    );
    state
}

fn restore_and_free(valve: &Instance, mut state: fmi2FMUstate) {
    // SAFETY: a state of this instance.
    unsafe {
        assert_eq!(valve.fmu.fmi2SetFMUstate(valve.c, state), OK);
        assert_eq!(valve.fmu.fmi2FreeFMUstate(valve.c, &mut state), OK);
    }
}

#[test]
fn nan_op_fails_the_step_and_keeps_the_state() {
    let fmu = load();
    let valve = Instance::running(&fmu, "nan-op", 4.0, 3.0, 1, 50.0);
    assert_eq!(valve.sample(0.0, 0.01, 55.0), OK);
    assert_eq!(valve.mv(), 52.0);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let saved = save(&valve);
        assert_eq!(valve.sample(0.01, 0.01, bad), ERROR);
        assert_eq!(valve.mv(), 52.0, "the valve state is left as it was");
        assert_eq!(valve.get_bool(STUCK), Ok(false));
        restore_and_free(&valve, saved);
    }
    assert!(valve.logged("OP = NaN"));
    assert!(valve.logged("OP = inf"));
    // The valve goes on as if the bad samples never happened: still slipping, follows 3 behind.
    assert_eq!(valve.sample(0.01, 0.01, 56.0), OK);
    assert_eq!(valve.mv(), 53.0);
}

#[test]
fn step_size_time_and_fixed_parameters_are_checked() {
    let fmu = load();
    let valve = Instance::running(&fmu, "step-checks", 32.22, 26.72, 1, 0.0);
    let refused = |what: &dyn Fn() -> fmi_sys::fmi2::fmi2Status, message: &str| {
        let saved = save(&valve);
        assert_eq!(what(), ERROR, "{message}");
        assert!(valve.logged(message), "{message}: {:?}", valve.messages());
        restore_and_free(&valve, saved);
    };
    refused(
        &|| valve.step(0.0, 0.0),
        "communicationStepSize = 0 must be",
    );
    refused(&|| valve.step(0.0, -0.01), "communicationStepSize = -0.01");
    refused(&|| valve.step(0.0, f64::NAN), "communicationStepSize = NaN");
    refused(&|| valve.step(0.5, 0.01), "does not match the FMU's time 0");
    refused(
        &|| valve.set_reals(&[FS], &[1.0]),
        "fs is a fixed parameter",
    );
    refused(
        &|| valve.set_integers(&[MODEL], &[2]),
        "model is a fixed parameter",
    );
    refused(&|| valve.set_reals(&[MV], &[1.0]), "MV is an output");
    assert_eq!(valve.step(0.0, 0.01), OK);
    assert_eq!(valve.get_real(FS), Ok(32.22));
}

#[test]
fn stop_time_is_enforced() {
    let fmu = load();
    let valve = Instance::new(&fmu, "stop-time");
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmu.fmi2SetupExperiment(valve.c, 0, 0.0, 0.0, 1, 0.02), OK);
        assert_eq!(fmu.fmi2EnterInitializationMode(valve.c), OK);
        assert_eq!(fmu.fmi2ExitInitializationMode(valve.c), OK);
    }
    assert_eq!(valve.step(0.0, 0.01), OK);
    assert_eq!(valve.step(0.01, 0.01), OK);
    assert_eq!(valve.step(0.02, 0.01), ERROR);
    assert!(valve.logged("passes the stop time"));
}

#[test]
fn wrong_call_order_is_an_error_naming_function_and_state() {
    let fmu = load();
    let valve = Instance::new(&fmu, "call-order");
    // SAFETY: a live instance throughout.
    let reset = || assert_eq!(unsafe { fmu.fmi2Reset(valve.c) }, OK);
    assert_eq!(valve.step(0.0, 0.01), ERROR);
    assert!(valve.logged("fmi2DoStep: not allowed in state Instantiated"));
    reset();
    assert_eq!(valve.get_real(MV), Err(ERROR));
    assert!(valve.logged("fmi2GetReal: not allowed in state Instantiated"));
    reset();
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmu.fmi2ExitInitializationMode(valve.c), ERROR);
        reset();
        assert_eq!(fmu.fmi2Terminate(valve.c), ERROR);
        reset();
        assert_eq!(fmu.fmi2EnterInitializationMode(valve.c), OK);
        assert_eq!(fmu.fmi2EnterInitializationMode(valve.c), ERROR);
        assert!(
            valve.logged("fmi2EnterInitializationMode: not allowed in state InitializationMode")
        );
        reset();
        assert_eq!(fmu.fmi2EnterInitializationMode(valve.c), OK);
        assert_eq!(fmu.fmi2ExitInitializationMode(valve.c), OK);
        assert_eq!(fmu.fmi2Terminate(valve.c), OK);
        assert_eq!(fmu.fmi2DoStep(valve.c, 0.0, 0.01, 0), ERROR);
        assert!(valve.logged("fmi2DoStep: not allowed in state Terminated"));
        // In the Error state only diagnosis and recovery are allowed.
        assert_eq!(fmu.fmi2Terminate(valve.c), ERROR);
        assert!(valve.logged("fmi2Terminate: not allowed in state Error"));
        reset();
        assert_eq!(fmu.fmi2EnterInitializationMode(valve.c), OK);
    }
}

#[test]
fn log_messages_are_not_format_strings() {
    let fmu = load();
    let valve = Instance::new(&fmu, "percent");
    let name = CString::new("%s%n%x").unwrap();
    let names = [name.as_ptr()];
    // SAFETY: one valid category name.
    let status = unsafe { fmu.fmi2SetDebugLogging(valve.c, 1, 1, names.as_ptr()) };
    assert_eq!(status, ERROR);
    assert!(
        valve.logged("unknown log category \"%s%n%x\""),
        "{:?}",
        valve.messages()
    );
}

#[test]
fn events_are_logged_when_asked_for() {
    let fmu = load();
    let valve = Instance::try_new(&fmu, "events", fmi2Type_fmi2CoSimulation, &guid(), true)
        .expect("instantiates");
    // SAFETY: a live instance.
    unsafe {
        fmu.fmi2SetupExperiment(valve.c, 0, 0.0, 0.0, 0, 0.0);
        fmu.fmi2EnterInitializationMode(valve.c);
        fmu.fmi2ExitInitializationMode(valve.c);
    }
    assert_eq!(valve.sample(0.0, 0.01, 40.0), OK);
    assert!(valve.logged("breaks away"), "{:?}", valve.messages());
    let quiet = Instance::running(&fmu, "quiet", 32.22, 26.72, 1, 0.0);
    assert_eq!(quiet.sample(0.0, 0.01, 40.0), OK);
    assert!(
        quiet.messages().is_empty(),
        "events are off unless logging is on"
    );
}

/// Saves the state, runs on, restores, and checks that the replay is exact.
#[test]
fn fmu_state_restores_and_replays_exactly() {
    let fmu = load();
    for model in 1..=5 {
        let valve = Instance::running(&fmu, &format!("state-{model}"), 4.0, 3.0, model, 50.0);
        let ops = [55.0, 56.0, 56.0, 58.0, 51.0, 47.0, 47.5, 60.0];
        for (k, op) in ops[..3].iter().enumerate() {
            assert_eq!(valve.sample(k as f64 * 0.1, 0.1, *op), OK);
        }
        let mut state: fmi2FMUstate = ptr::null_mut();
        // SAFETY: a live instance and a NULL state slot.
        assert_eq!(unsafe { fmu.fmi2GetFMUstate(valve.c, &mut state) }, OK);
        let run_on = |valve: &Instance| -> Vec<f64> {
            ops[3..]
                .iter()
                .enumerate()
                .map(|(k, op)| {
                    assert_eq!(valve.sample((k + 3) as f64 * 0.1, 0.1, *op), OK);
                    valve.mv()
                })
                .collect()
        };
        let first = run_on(&valve);
        // SAFETY: the state from fmi2GetFMUstate.
        assert_eq!(unsafe { fmu.fmi2SetFMUstate(valve.c, state) }, OK);
        assert_eq!(run_on(&valve), first, "model {model}");

        // Serialised and read back, into a fresh instance: the same again.
        let mut size = 0usize;
        // SAFETY: the state and a size slot.
        assert_eq!(
            unsafe { fmu.fmi2SerializedFMUstateSize(valve.c, state, &mut size) },
            OK
        );
        let mut bytes = vec![0 as std::ffi::c_char; size];
        // SAFETY: a buffer of `size` bytes.
        assert_eq!(
            unsafe { fmu.fmi2SerializeFMUstate(valve.c, state, bytes.as_mut_ptr(), size) },
            OK
        );
        let other = Instance::new(&fmu, &format!("state-copy-{model}"));
        let mut copy: fmi2FMUstate = ptr::null_mut();
        // SAFETY: the serialised bytes.
        unsafe {
            assert_eq!(
                fmu.fmi2DeSerializeFMUstate(other.c, bytes.as_ptr(), size, &mut copy),
                OK
            );
            assert_eq!(fmu.fmi2SetFMUstate(other.c, copy), OK);
        }
        assert_eq!(run_on(&other), first, "model {model}, deserialised");
        // SAFETY: both states came from this FMU.
        unsafe {
            assert_eq!(fmu.fmi2FreeFMUstate(other.c, &mut copy), OK);
            assert_eq!(fmu.fmi2FreeFMUstate(valve.c, &mut state), OK);
        }
        assert!(state.is_null() && copy.is_null());
    }
}

#[test]
fn bad_state_bytes_are_rejected_and_change_nothing() {
    let fmu = load();
    let valve = Instance::running(&fmu, "bad-bytes", 4.0, 3.0, 1, 50.0);
    assert_eq!(valve.sample(0.0, 0.1, 55.0), OK);
    let mut state: fmi2FMUstate = ptr::null_mut();
    let mut size = 0usize;
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmu.fmi2GetFMUstate(valve.c, &mut state), OK);
        assert_eq!(
            fmu.fmi2SerializedFMUstateSize(valve.c, state, &mut size),
            OK
        );
    }
    let mut bytes = vec![0 as std::ffi::c_char; size];
    // SAFETY: a buffer of `size` bytes.
    unsafe { fmu.fmi2SerializeFMUstate(valve.c, state, bytes.as_mut_ptr(), size) };
    let mut corrupt = bytes.clone();
    corrupt[size / 2] ^= 1;
    let foreign: Vec<std::ffi::c_char> =
        b"<fmiModelDescription/>".iter().map(|&b| b as _).collect();
    for (what, input) in [
        ("truncated", &bytes[..size - 3]),
        ("corrupt", &corrupt[..]),
        ("foreign", &foreign[..]),
        ("empty", &bytes[..0]),
    ] {
        let mut out: fmi2FMUstate = ptr::null_mut();
        // SAFETY: `input` is a readable buffer of its length.
        let status =
            unsafe { fmu.fmi2DeSerializeFMUstate(valve.c, input.as_ptr(), input.len(), &mut out) };
        assert_eq!(status, ERROR, "{what}");
        assert!(out.is_null(), "{what}: no state was made");
        assert_eq!(valve.mv(), 52.0, "{what}: the instance keeps its state");
        // SAFETY: the state came from this FMU.
        assert_eq!(unsafe { fmu.fmi2SetFMUstate(valve.c, state) }, OK);
    }
    assert!(valve.logged("check sum"));
    assert!(valve.logged("not a StictionValve FMU state"));
    assert!(valve.logged("truncated") || valve.logged("body length"));
    // The valve stuck at 52 during the held first step (Ts = 0.01 s): 57 breaks away, to 57 - fd.
    assert_eq!(valve.sample(0.1, 0.1, 57.0), OK);
    assert_eq!(valve.mv(), 54.0);
    // SAFETY: the state came from this FMU.
    unsafe { fmu.fmi2FreeFMUstate(valve.c, &mut state) };
}

#[test]
fn unsupported_functions_say_so() {
    let fmu = load();
    let valve = Instance::running(&fmu, "unsupported", 1.0, 1.0, 1, 0.0);
    let saved = save(&valve);
    // SAFETY: a live instance; the unsupported calls read none of their arrays.
    unsafe {
        assert_eq!(fmu.fmi2CancelStep(valve.c), ERROR);
        assert_eq!(fmu.fmi2SetFMUstate(valve.c, saved), OK);
        assert_eq!(
            fmu.fmi2GetRealOutputDerivatives(valve.c, ptr::null(), 0, ptr::null(), ptr::null_mut()),
            ERROR
        );
        assert_eq!(fmu.fmi2SetFMUstate(valve.c, saved), OK);
        let mut terminated = 1;
        assert_eq!(
            fmu.fmi2GetBooleanStatus(
                valve.c,
                fmi_sys::fmi2::fmi2StatusKind_fmi2Terminated,
                &mut terminated
            ),
            OK
        );
        assert_eq!(terminated, 0);
        let mut status = OK;
        assert_eq!(
            fmu.fmi2GetStatus(
                valve.c,
                fmi_sys::fmi2::fmi2StatusKind_fmi2DoStepStatus,
                &mut status
            ),
            DISCARD
        );
    }
    assert!(valve.logged("fmi2CancelStep"));
    restore_and_free(&valve, saved);
}

#[test]
fn input_derivatives_and_sample_period_through_the_c_api() {
    let fmu = load();
    let name = "derivatives";
    let valve = Instance::initialising(&fmu, name);
    assert_eq!(
        valve.set_reals(&[FS, FD, TS, OP], &[3.0, 1.0, 0.01, 10.0]),
        OK
    );
    let (vr, slope) = (OP, 30.0);
    // SAFETY: a live instance; arrays of the lengths given, or NULL.
    unsafe {
        assert_eq!(fmu.fmi2ExitInitializationMode(valve.c), OK);
        assert_eq!(fmu.fmi2SetDebugLogging(valve.c, 1, 0, ptr::null()), OK);
        let saved = save(&valve);
        assert_eq!(
            fmu.fmi2SetRealInputDerivatives(valve.c, ptr::null(), 1, ptr::null(), ptr::null()),
            ERROR
        );
        assert!(valve.logged("NULL"));
        restore_and_free(&valve, saved);
        let saved = save(&valve);
        assert_eq!(
            fmu.fmi2SetRealInputDerivatives(valve.c, &vr, 1, &2, &slope),
            ERROR
        );
        assert!(valve.logged("order 2"));
        restore_and_free(&valve, saved);
        assert_eq!(
            fmu.fmi2SetRealInputDerivatives(valve.c, &vr, 1, &1, &slope),
            OK
        );
        // OP = 10 + 30 t over (0, 1]: breaks away at 0.11 s, ends fd = 1 behind 40.
        assert_eq!(fmu.fmi2DoStep(valve.c, 0.0, 1.0, 1), OK);
    }
    assert!((valve.mv() - 39.0).abs() < 1e-9, "MV = {}", valve.mv());
    // Held at 40 for an hour: sticks, then the rest of the hour is a fixed point.
    assert_eq!(valve.set_reals(&[OP], &[40.0]), OK);
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmu.fmi2DoStep(valve.c, 1.0, 3600.0, 1) }, OK);
    assert!((valve.mv() - 39.0).abs() < 1e-9);
    assert!(valve.logged("skipped"), "{:?}", messages_of(name));
}

#[test]
fn misplaced_stale_and_foreign_state_pointers_are_refused_without_being_read() {
    let fmu = load();
    let valve = Instance::running(&fmu, "state-pointers", 4.0, 3.0, 1, 50.0);
    let other = Instance::running(&fmu, "state-pointers-other", 4.0, 3.0, 1, 50.0);
    assert_eq!(valve.sample(0.0, 0.1, 55.0), OK);
    let mut state = save(&valve);
    // fmusim 0.0.39's mistake: the state itself where its address belongs. The FMU would read
    // the state's first bytes as a pointer and crash; it must refuse instead.
    // SAFETY: deliberately wrong, as that importer calls it.
    let by_value = unsafe { fmu.fmi2FreeFMUstate(valve.c, state as *mut fmi2FMUstate) };
    assert_eq!(by_value, ERROR);
    assert!(
        valve.logged("fmi2FreeFMUstate: FMUstate is an FMU state itself"),
        "{:?}",
        valve.messages()
    );
    // SAFETY: the same mistake on the other functions that take the address of a state.
    unsafe {
        assert_eq!(fmu.fmi2Reset(valve.c), OK);
        assert_eq!(
            fmu.fmi2GetFMUstate(valve.c, state as *mut fmi2FMUstate),
            ERROR
        );
        assert_eq!(fmu.fmi2Reset(valve.c), OK);
        let bytes = [0 as std::ffi::c_char; 8];
        let misplaced = state as *mut fmi2FMUstate;
        assert_eq!(
            fmu.fmi2DeSerializeFMUstate(valve.c, bytes.as_ptr(), 8, misplaced),
            ERROR
        );
        assert_eq!(fmu.fmi2Reset(valve.c), OK);
    }
    // Another instance's state, and a pointer that is no state at all, are not touched.
    let mut not_a_state: [u64; 4] = [0xdead_beef; 4];
    let foreign = not_a_state.as_mut_ptr() as fmi2FMUstate;
    // SAFETY: a live state of `valve` given to `other`; a stack array given as a state.
    unsafe {
        assert_eq!(fmu.fmi2SetFMUstate(other.c, state), ERROR);
        assert!(other.logged("not a live state of this instance"));
        assert_eq!(fmu.fmi2Reset(other.c), OK);
        assert_eq!(fmu.fmi2SetFMUstate(valve.c, foreign), ERROR);
        assert_eq!(fmu.fmi2Reset(valve.c), OK);
        let mut size = 0usize;
        assert_eq!(
            fmu.fmi2SerializedFMUstateSize(valve.c, foreign, &mut size),
            ERROR
        );
        assert_eq!(fmu.fmi2Reset(valve.c), OK);
    }
    assert_eq!(
        not_a_state, [0xdead_beef; 4],
        "the foreign memory is unchanged"
    );
    // Freed once, the state is stale: a second free is refused.
    let stale = state;
    // SAFETY: a live state, then the same pointer again after it was freed.
    unsafe {
        assert_eq!(fmu.fmi2FreeFMUstate(valve.c, &mut state), OK);
        assert!(state.is_null());
        let mut again = stale;
        assert_eq!(fmu.fmi2FreeFMUstate(valve.c, &mut again), ERROR);
        assert!(valve.logged("*FMUstate is not a live state of this instance"));
    }
}

#[test]
fn states_left_unfreed_go_with_their_instance() {
    // fmi2FreeInstance frees them (the leak check runs this file's neighbours under valgrind).
    let fmu = load();
    let valve = Instance::running(&fmu, "unfreed-states", 4.0, 3.0, 1, 50.0);
    for _ in 0..3 {
        let _ = save(&valve);
    }
}

#[test]
fn a_step_whose_end_is_not_finite_is_refused() {
    // Without a stop time, t + h can overflow to +inf; the FMU's time would become inf and
    // every later communication point would match it.
    let fmu = load();
    let valve = Instance::try_new(
        &fmu,
        "end-overflow",
        fmi2Type_fmi2CoSimulation,
        &guid(),
        false,
    )
    .expect("instantiates");
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmu.fmi2SetupExperiment(valve.c, 0, 0.0, 1e308, 0, 0.0), OK);
        assert_eq!(fmu.fmi2EnterInitializationMode(valve.c), OK);
    }
    // Ts = 0: one sample per step, so no sample-instant check stands in the way.
    assert_eq!(valve.set_reals(&[TS, OP], &[0.0, 50.0]), OK);
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmu.fmi2ExitInitializationMode(valve.c) }, OK);
    assert_eq!(valve.step(1e308, 1e308), ERROR);
    assert!(
        valve.logged("is not a finite time"),
        "{:?}",
        valve.messages()
    );
    let mut time = f64::NAN;
    // SAFETY: a live instance and a writable value.
    unsafe {
        fmu.fmi2GetRealStatus(
            valve.c,
            fmi_sys::fmi2::fmi2StatusKind_fmi2LastSuccessfulTime,
            &mut time,
        )
    };
    assert_eq!(time, 1e308, "the FMU's time is unchanged");
}
