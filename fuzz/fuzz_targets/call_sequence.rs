//! Random FMI 2.0 call sequences through the library's own C entry points, in process (so the
//! fuzzer sees their coverage). The first byte picks Co-Simulation or Model Exchange; each
//! further byte picks a call of either interface; the bytes after it give its arguments. No call may panic, crash or return a status other than OK, Error or Discard, and
//! once initialisation or a step has succeeded MV must be finite (He's model has no input
//! clamp, so no range). During initialisation MV is clamp(OP), NaN while OP is set to NaN.
#![no_main]

use std::ffi::{CString, c_char, c_void};
use std::ptr;

use fmi_sys::fmi2::*;
use libfuzzer_sys::fuzz_target;
// Links the crate whose `#[unsafe(no_mangle)]` FMI functions the declarations below name.
use stiction_valve as _;

unsafe extern "C" {
    fn fmi2Instantiate(
        name: fmi2String,
        kind: fmi2Type,
        guid: fmi2String,
        resources: fmi2String,
        callbacks: *const fmi2CallbackFunctions,
        visible: fmi2Boolean,
        logging_on: fmi2Boolean,
    ) -> fmi2Component;
    fn fmi2FreeInstance(c: fmi2Component);
    fn fmi2SetupExperiment(
        c: fmi2Component,
        tolerance_defined: fmi2Boolean,
        tolerance: fmi2Real,
        start: fmi2Real,
        stop_defined: fmi2Boolean,
        stop: fmi2Real,
    ) -> fmi2Status;
    fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status;
    fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status;
    fn fmi2Terminate(c: fmi2Component) -> fmi2Status;
    fn fmi2Reset(c: fmi2Component) -> fmi2Status;
    fn fmi2SetReal(c: fmi2Component, vr: *const u32, n: usize, v: *const fmi2Real) -> fmi2Status;
    fn fmi2GetReal(c: fmi2Component, vr: *const u32, n: usize, v: *mut fmi2Real) -> fmi2Status;
    fn fmi2SetInteger(c: fmi2Component, vr: *const u32, n: usize, v: *const i32) -> fmi2Status;
    fn fmi2DoStep(c: fmi2Component, t: fmi2Real, h: fmi2Real, new_step: fmi2Boolean) -> fmi2Status;
    fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status;
    fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status;
    fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status;
    fn fmi2DeSerializeFMUstate(
        c: fmi2Component,
        bytes: *const c_char,
        n: usize,
        s: *mut fmi2FMUstate,
    ) -> fmi2Status;
    fn fmi2SetRealInputDerivatives(
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        order: *const i32,
        v: *const fmi2Real,
    ) -> fmi2Status;
    fn fmi2SetDebugLogging(
        c: fmi2Component,
        on: fmi2Boolean,
        n: usize,
        categories: *const fmi2String,
    ) -> fmi2Status;
    fn fmi2SetTime(c: fmi2Component, t: fmi2Real) -> fmi2Status;
    fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status;
    fn fmi2NewDiscreteStates(c: fmi2Component, info: *mut fmi2EventInfo) -> fmi2Status;
    fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status;
    fn fmi2CompletedIntegratorStep(
        c: fmi2Component,
        no_prior: fmi2Boolean,
        enter_event_mode: *mut fmi2Boolean,
        terminate: *mut fmi2Boolean,
    ) -> fmi2Status;
    fn fmi2GetDerivatives(c: fmi2Component, x: *mut fmi2Real, n: usize) -> fmi2Status;
}

struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn byte(&mut self) -> u8 {
        let (first, rest) = self.0.split_first().unwrap_or((&0, &[]));
        self.0 = rest;
        *first
    }
    fn real(&mut self) -> f64 {
        match self.byte() % 8 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => -1e300,
            3 => 100.0,
            _ => f64::from(self.byte()) - 60.0,
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let mut input = Bytes(data);
    let name = CString::new("fuzz").unwrap_or_default();
    let guid = CString::new(stiction_valve::interface::variables::guid()).unwrap_or_default();
    let callbacks = fmi2CallbackFunctions {
        // fmi-sys's variadic C logger; with no `log` backend installed it drops the messages.
        logger: Some(fmi_sys::fmi2::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut::<c_void>(),
    };
    let interface = if input.byte() % 2 == 0 {
        fmi2Type_fmi2CoSimulation
    } else {
        fmi2Type_fmi2ModelExchange
    };
    // SAFETY: valid strings and callbacks that outlive the instance.
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            interface,
            guid.as_ptr(),
            ptr::null(),
            &callbacks,
            0,
            1,
        )
    };
    assert!(!c.is_null());
    let mut states: Vec<fmi2FMUstate> = Vec::new();
    let mut time = 0.0;
    let mut valve_running = false;
    let mut next_event = 0.01;
    while !input.0.is_empty() {
        let vr = [1u32, 2, 3, 4, 5, 6, 7, 99][usize::from(input.byte() % 8)];
        // SAFETY: every call gets the live instance and arrays of the length it is told.
        let call = input.byte() % 21;
        let status = unsafe {
            match call {
                0 => {
                    fmi2SetupExperiment(c, 0, 0.0, time, i32::from(input.byte() % 2), input.real())
                }
                1 => fmi2EnterInitializationMode(c),
                2 => fmi2ExitInitializationMode(c),
                3 => fmi2SetReal(c, &vr, 1, &input.real()),
                4 => fmi2SetInteger(c, &vr, 1, &(i32::from(input.byte() % 8) - 1)),
                5 | 6 => {
                    let h = f64::from(input.byte()) / 100.0;
                    let t = if input.byte() % 8 == 0 {
                        input.real()
                    } else {
                        time
                    };
                    let status = fmi2DoStep(c, t, h, 1);
                    if status == fmi2Status_fmi2OK {
                        time = t + h;
                    }
                    status
                }
                7 => fmi2Terminate(c),
                8 => {
                    time = 0.0;
                    next_event = 0.01;
                    fmi2Reset(c)
                }
                9 => {
                    let mut s: fmi2FMUstate = ptr::null_mut();
                    let status = fmi2GetFMUstate(c, &mut s);
                    if !s.is_null() {
                        states.push(s);
                    }
                    status
                }
                10 => match states.last() {
                    Some(&s) => fmi2SetFMUstate(c, s),
                    None => fmi2SetFMUstate(c, ptr::null_mut()),
                },
                11 => match states.pop() {
                    Some(mut s) => fmi2FreeFMUstate(c, &mut s),
                    None => fmi2Status_fmi2OK,
                },
                12 => {
                    let n = usize::from(input.byte()).min(input.0.len());
                    let (bytes, rest) = input.0.split_at(n);
                    input.0 = rest;
                    let mut s: fmi2FMUstate = ptr::null_mut();
                    let status = fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), n, &mut s);
                    if !s.is_null() {
                        states.push(s);
                    }
                    status
                }
                13 => {
                    let (order, slope) = (i32::from(input.byte() % 3), input.real());
                    fmi2SetRealInputDerivatives(c, &vr, 1, &order, &slope)
                }
                15 => {
                    let t = if input.byte() % 4 == 0 {
                        input.real()
                    } else {
                        next_event
                    };
                    fmi2SetTime(c, t)
                }
                16 => fmi2EnterEventMode(c),
                17 => {
                    let mut info = fmi2EventInfo::default();
                    let status = fmi2NewDiscreteStates(c, &mut info);
                    if status == fmi2Status_fmi2OK {
                        assert!(info.nextEventTimeDefined != 0);
                        next_event = info.nextEventTime;
                    }
                    status
                }
                18 => fmi2EnterContinuousTimeMode(c),
                19 => {
                    let (mut enter, mut terminate) = (0, 0);
                    fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut terminate)
                }
                20 => {
                    let mut x = [0.0];
                    fmi2GetDerivatives(c, x.as_mut_ptr(), usize::from(input.byte() % 2))
                }
                _ => fmi2SetDebugLogging(c, i32::from(input.byte() % 2), 0, ptr::null()),
            }
        };
        assert!(
            [
                fmi2Status_fmi2OK,
                fmi2Status_fmi2Error,
                fmi2Status_fmi2Discard
            ]
            .contains(&status),
            "status {status}"
        );
        if status == fmi2Status_fmi2OK {
            valve_running = match call {
                2 | 5 | 6 | 17 => true,
                1 | 8 | 10 => false,
                _ => valve_running,
            };
        }
        let mut mv = 0.0;
        // SAFETY: one value reference, one value.
        if valve_running && unsafe { fmi2GetReal(c, &2, 1, &mut mv) } == fmi2Status_fmi2OK {
            assert!(mv.is_finite(), "MV = {mv}");
        }
    }
    for mut s in states {
        // SAFETY: each state came from this instance and is freed once.
        unsafe { fmi2FreeFMUstate(c, &mut s) };
    }
    // SAFETY: the instance is freed once, last.
    unsafe { fmi2FreeInstance(c) };
});
