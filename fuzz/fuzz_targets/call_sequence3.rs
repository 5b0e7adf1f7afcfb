//! Random FMI 3.0 call sequences through the library's own fmi3 entry points, in process. The
//! first byte picks Co-Simulation or Model Exchange; each further byte picks a call of either
//! interface (or of a feature the valve does not have); the bytes after it give its arguments.
//! No call may panic, crash or return a status other than OK or Error, and right after a step
//! or an event has succeeded MV must be finite.
#![no_main]

use std::ffi::c_void;
use std::ptr;

use fmi_sys::fmi3::*;
use libfuzzer_sys::fuzz_target;
// Links the crate whose `#[unsafe(no_mangle)]` FMI functions the declarations below name.
use stiction_valve as _;

unsafe extern "C" {
    fn fmi3InstantiateCoSimulation(
        name: fmi3String,
        token: fmi3String,
        resources: fmi3String,
        visible: bool,
        logging_on: bool,
        event_mode_used: bool,
        early_return_allowed: bool,
        required: *const u32,
        n_required: usize,
        environment: *mut c_void,
        log: fmi3LogMessageCallback,
        intermediate: fmi3IntermediateUpdateCallback,
    ) -> fmi3Instance;
    fn fmi3InstantiateModelExchange(
        name: fmi3String,
        token: fmi3String,
        resources: fmi3String,
        visible: bool,
        logging_on: bool,
        environment: *mut c_void,
        log: fmi3LogMessageCallback,
    ) -> fmi3Instance;
    fn fmi3FreeInstance(c: fmi3Instance);
    fn fmi3EnterInitializationMode(
        c: fmi3Instance,
        tolerance_defined: bool,
        tolerance: f64,
        start: f64,
        stop_defined: bool,
        stop: f64,
    ) -> fmi3Status;
    fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status;
    fn fmi3Terminate(c: fmi3Instance) -> fmi3Status;
    fn fmi3Reset(c: fmi3Instance) -> fmi3Status;
    fn fmi3SetFloat64(c: fmi3Instance, vr: *const u32, n: usize, v: *const f64, nv: usize)
    -> fmi3Status;
    fn fmi3GetFloat64(c: fmi3Instance, vr: *const u32, n: usize, v: *mut f64, nv: usize)
    -> fmi3Status;
    fn fmi3SetInt32(c: fmi3Instance, vr: *const u32, n: usize, v: *const i32, nv: usize)
    -> fmi3Status;
    fn fmi3GetBoolean(c: fmi3Instance, vr: *const u32, n: usize, v: *mut bool, nv: usize)
    -> fmi3Status;
    fn fmi3GetUInt64(c: fmi3Instance, vr: *const u32, n: usize, v: *mut u64, nv: usize)
    -> fmi3Status;
    #[allow(clippy::too_many_arguments)]
    fn fmi3DoStep(
        c: fmi3Instance,
        t: f64,
        h: f64,
        no_prior: bool,
        event: *mut bool,
        terminate: *mut bool,
        early: *mut bool,
        last: *mut f64,
    ) -> fmi3Status;
    fn fmi3GetFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status;
    fn fmi3SetFMUState(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status;
    fn fmi3FreeFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status;
    fn fmi3DeserializeFMUState(
        c: fmi3Instance,
        bytes: *const u8,
        n: usize,
        s: *mut fmi3FMUState,
    ) -> fmi3Status;
    fn fmi3SetTime(c: fmi3Instance, t: f64) -> fmi3Status;
    fn fmi3EnterEventMode(c: fmi3Instance) -> fmi3Status;
    fn fmi3EnterContinuousTimeMode(c: fmi3Instance) -> fmi3Status;
    fn fmi3UpdateDiscreteStates(
        c: fmi3Instance,
        again: *mut bool,
        terminate: *mut bool,
        nominals: *mut bool,
        values: *mut bool,
        defined: *mut bool,
        next: *mut f64,
    ) -> fmi3Status;
    fn fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3Status;
    fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3Status;
}

/// The fuzzer's bytes as arguments.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn byte(&mut self) -> Option<u8> {
        let (&first, rest) = self.0.split_first()?;
        self.0 = rest;
        Some(first)
    }
    fn real(&mut self) -> f64 {
        match self.byte().unwrap_or(0) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => -1.0,
            3 => 1e300,
            b => f64::from(b) - 60.0,
        }
    }
    fn vr(&mut self) -> u32 {
        u32::from(self.byte().unwrap_or(0) % 10)
    }
}

fuzz_target!(|data: &[u8]| {
    let mut bytes = Bytes(data);
    let model_exchange = bytes.byte().unwrap_or(0) % 2 == 1;
    let token = std::ffi::CString::new(stiction_valve::interface::variables::guid()).expect("no NUL");
    // SAFETY: valid strings; no logger; the instance is freed at the end.
    let c = unsafe {
        if model_exchange {
            fmi3InstantiateModelExchange(
                c"fuzz".as_ptr(),
                token.as_ptr(),
                ptr::null(),
                false,
                false,
                ptr::null_mut(),
                None,
            )
        } else {
            fmi3InstantiateCoSimulation(
                c"fuzz".as_ptr(),
                token.as_ptr(),
                ptr::null(),
                false,
                false,
                false,
                false,
                ptr::null(),
                0,
                ptr::null_mut(),
                None,
                None,
            )
        }
    };
    assert!(!c.is_null());
    let mut states: Vec<fmi3FMUState> = Vec::new();
    let mut time = 0.0;
    while let Some(call) = bytes.byte() {
        let mut ran = false;
        // SAFETY: a live instance; arrays of at least the sizes given.
        let status = unsafe {
            match call % 18 {
                0 => fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
                1 => fmi3ExitInitializationMode(c),
                2 | 3 => {
                    let (vr, v) = (bytes.vr(), [bytes.real(), 0.0]);
                    let n = usize::from(bytes.byte().unwrap_or(1) % 3);
                    fmi3SetFloat64(c, &vr, 1, v.as_ptr(), n)
                }
                4 => {
                    let (vr, v) = (bytes.vr(), i32::from(bytes.byte().unwrap_or(1) % 8) - 1);
                    fmi3SetInt32(c, &vr, 1, &v, 1)
                }
                5 => {
                    let (vr, mut v) = (bytes.vr(), [0.0; 2]);
                    fmi3GetFloat64(c, &vr, 1, v.as_mut_ptr(), 1)
                }
                6 => {
                    let (vr, mut v) = (bytes.vr(), false);
                    fmi3GetBoolean(c, &vr, 1, &mut v, 1)
                }
                7 => {
                    let (vr, mut v) = (bytes.vr(), 0u64);
                    fmi3GetUInt64(c, &vr, usize::from(bytes.byte().unwrap_or(0) % 2), &mut v, 1)
                }
                8 | 9 => {
                    let h = if bytes.byte().unwrap_or(0) < 200 { 0.01 } else { bytes.real() };
                    let (mut e, mut t, mut r, mut last) = (false, false, false, 0.0);
                    let status = fmi3DoStep(c, time, h, true, &mut e, &mut t, &mut r, &mut last);
                    if status == fmi3Status_fmi3OK {
                        time = last;
                        ran = true;
                    }
                    status
                }
                10 => {
                    time = 0.0;
                    fmi3Reset(c)
                }
                11 => {
                    let mut s = ptr::null_mut();
                    let status = fmi3GetFMUState(c, &mut s);
                    if status == fmi3Status_fmi3OK {
                        states.push(s);
                    }
                    status
                }
                12 => match states.last() {
                    Some(&s) => fmi3SetFMUState(c, s),
                    None => fmi3Terminate(c),
                },
                13 => {
                    let n = usize::from(bytes.byte().unwrap_or(0)).min(bytes.0.len());
                    let mut s = ptr::null_mut();
                    let status = fmi3DeserializeFMUState(c, bytes.0.as_ptr(), n, &mut s);
                    bytes.0 = &bytes.0[n..];
                    if !s.is_null() {
                        states.push(s);
                    }
                    status
                }
                14 => fmi3SetTime(c, time + 0.01 * f64::from(bytes.byte().unwrap_or(1))),
                15 => {
                    fmi3EnterEventMode(c);
                    let (mut a, mut b, mut x, mut d, mut defined, mut next) =
                        (false, false, false, false, false, 0.0);
                    let status =
                        fmi3UpdateDiscreteStates(c, &mut a, &mut b, &mut x, &mut d, &mut defined, &mut next);
                    if status == fmi3Status_fmi3OK {
                        ran = true;
                    }
                    status
                }
                16 => fmi3EnterContinuousTimeMode(c),
                _ => {
                    if bytes.byte().unwrap_or(0) % 2 == 0 {
                        fmi3EnterConfigurationMode(c)
                    } else {
                        fmi3EnterStepMode(c)
                    }
                }
            }
        };
        assert!(
            status == fmi3Status_fmi3OK || status == fmi3Status_fmi3Error,
            "status {status}"
        );
        if ran {
            let (vr, mut mv) = (2u32, f64::NAN);
            // SAFETY: one reference, one value.
            if unsafe { fmi3GetFloat64(c, &vr, 1, &mut mv, 1) } == fmi3Status_fmi3OK {
                assert!(mv.is_finite(), "MV {mv}");
            }
        }
    }
    for mut s in states {
        // SAFETY: states of this instance.
        unsafe { fmi3FreeFMUState(c, &mut s) };
    }
    // SAFETY: a live instance, not used afterwards.
    unsafe { fmi3FreeInstance(c) };
});
