//! The two instances the differential script plays on, in process: the FMI 2.0 and FMI 3.0
//! functions of the linked `stiction_valve` crate, declared here and called as a master calls
//! them (shared by `tests/differential.rs` and the cargo fuzz target `differential`).

use std::ffi::{CString, c_void};
use std::ptr;

use fmi_sys::fmi2::*;
use fmi_sys::fmi3::{fmi3FMUState, fmi3Float64, fmi3Instance, fmi3Int32, fmi3String};
// Links the crate whose `#[unsafe(no_mangle)]` FMI functions the declarations below name.
use stiction_valve as _;

use super::script::Version;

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
        td: fmi2Boolean,
        tol: f64,
        start: f64,
        sd: fmi2Boolean,
        stop: f64,
    ) -> fmi2Status;
    fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status;
    fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status;
    fn fmi2Terminate(c: fmi2Component) -> fmi2Status;
    fn fmi2Reset(c: fmi2Component) -> fmi2Status;
    fn fmi2SetReal(c: fmi2Component, vr: *const u32, n: usize, v: *const f64) -> fmi2Status;
    fn fmi2GetReal(c: fmi2Component, vr: *const u32, n: usize, v: *mut f64) -> fmi2Status;
    fn fmi2SetInteger(c: fmi2Component, vr: *const u32, n: usize, v: *const i32) -> fmi2Status;
    fn fmi2GetBoolean(c: fmi2Component, vr: *const u32, n: usize, v: *mut i32) -> fmi2Status;
    fn fmi2DoStep(c: fmi2Component, t: f64, h: f64, no_prior: fmi2Boolean) -> fmi2Status;
    fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status;
    fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status;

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
        log: Option<unsafe extern "C" fn()>,
        intermediate: Option<unsafe extern "C" fn()>,
    ) -> fmi3Instance;
    fn fmi3FreeInstance(i: fmi3Instance);
    fn fmi3EnterInitializationMode(
        i: fmi3Instance,
        td: bool,
        tol: f64,
        start: f64,
        sd: bool,
        stop: f64,
    ) -> u32;
    fn fmi3ExitInitializationMode(i: fmi3Instance) -> u32;
    fn fmi3Terminate(i: fmi3Instance) -> u32;
    fn fmi3Reset(i: fmi3Instance) -> u32;
    fn fmi3SetFloat64(
        i: fmi3Instance,
        vr: *const u32,
        n: usize,
        v: *const fmi3Float64,
        nv: usize,
    ) -> u32;
    fn fmi3GetFloat64(
        i: fmi3Instance,
        vr: *const u32,
        n: usize,
        v: *mut fmi3Float64,
        nv: usize,
    ) -> u32;
    fn fmi3SetInt32(
        i: fmi3Instance,
        vr: *const u32,
        n: usize,
        v: *const fmi3Int32,
        nv: usize,
    ) -> u32;
    fn fmi3GetBoolean(i: fmi3Instance, vr: *const u32, n: usize, v: *mut bool, nv: usize) -> u32;
    fn fmi3DoStep(
        i: fmi3Instance,
        t: f64,
        h: f64,
        no_prior: bool,
        event: *mut bool,
        terminate: *mut bool,
        early: *mut bool,
        last: *mut f64,
    ) -> u32;
    fn fmi3GetFMUState(i: fmi3Instance, s: *mut fmi3FMUState) -> u32;
    fn fmi3SetFMUState(i: fmi3Instance, s: fmi3FMUState) -> u32;
}

pub struct Fmi2(fmi2Component, fmi2FMUstate);
pub struct Fmi3(fmi3Instance, fmi3FMUState);

// SAFETY (every call below): a live instance made in the target, arrays of the lengths given,
// writable out-arguments, and states that are NULL or the instance's own.
impl Version for Fmi2 {
    fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> u32 {
        unsafe {
            let s = fmi2SetupExperiment(
                self.0,
                0,
                0.0,
                start,
                i32::from(stop.is_some()),
                stop.unwrap_or(0.0),
            );
            if s != 0 {
                s as u32
            } else {
                fmi2EnterInitializationMode(self.0) as u32
            }
        }
    }
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> u32 {
        unsafe { fmi2SetReal(self.0, vrs.as_ptr(), vrs.len(), values.as_ptr()) as u32 }
    }
    fn set_model(&mut self, model: i32) -> u32 {
        unsafe { fmi2SetInteger(self.0, &6, 1, &model) as u32 }
    }
    fn exit_initialization(&mut self) -> u32 {
        unsafe { fmi2ExitInitializationMode(self.0) as u32 }
    }
    fn step(&mut self, t: f64, h: f64) -> u32 {
        unsafe { fmi2DoStep(self.0, t, h, 1) as u32 }
    }
    fn get_real(&mut self, vr: u32) -> (u32, u64) {
        let mut v = 0.0;
        let s = unsafe { fmi2GetReal(self.0, &vr, 1, &mut v) } as u32;
        (s, if s == 0 { v.to_bits() } else { 0 })
    }
    fn get_stuck(&mut self) -> (u32, bool) {
        let mut v = 0;
        let s = unsafe { fmi2GetBoolean(self.0, &3, 1, &mut v) } as u32;
        (s, s == 0 && v != 0)
    }
    fn terminate(&mut self) -> u32 {
        unsafe { fmi2Terminate(self.0) as u32 }
    }
    fn reset(&mut self) -> u32 {
        unsafe { fmi2Reset(self.0) as u32 }
    }
    fn save(&mut self) -> u32 {
        unsafe { fmi2GetFMUstate(self.0, &mut self.1) as u32 }
    }
    fn restore(&mut self) -> u32 {
        unsafe { fmi2SetFMUstate(self.0, self.1) as u32 }
    }
}

impl Version for Fmi3 {
    fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> u32 {
        unsafe {
            fmi3EnterInitializationMode(
                self.0,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        }
    }
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> u32 {
        unsafe {
            fmi3SetFloat64(
                self.0,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }
    fn set_model(&mut self, model: i32) -> u32 {
        unsafe { fmi3SetInt32(self.0, &6, 1, &model, 1) }
    }
    fn exit_initialization(&mut self) -> u32 {
        unsafe { fmi3ExitInitializationMode(self.0) }
    }
    fn step(&mut self, t: f64, h: f64) -> u32 {
        let (mut e, mut term, mut early, mut last) = (false, false, false, 0.0);
        unsafe { fmi3DoStep(self.0, t, h, true, &mut e, &mut term, &mut early, &mut last) }
    }
    fn get_real(&mut self, vr: u32) -> (u32, u64) {
        let mut v = 0.0;
        let s = unsafe { fmi3GetFloat64(self.0, &vr, 1, &mut v, 1) };
        (s, if s == 0 { v.to_bits() } else { 0 })
    }
    fn get_stuck(&mut self) -> (u32, bool) {
        let mut v = false;
        let s = unsafe { fmi3GetBoolean(self.0, &3, 1, &mut v, 1) };
        (s, s == 0 && v)
    }
    fn terminate(&mut self) -> u32 {
        unsafe { fmi3Terminate(self.0) }
    }
    fn reset(&mut self) -> u32 {
        unsafe { fmi3Reset(self.0) }
    }
    fn save(&mut self) -> u32 {
        unsafe { fmi3GetFMUState(self.0, &mut self.1) }
    }
    fn restore(&mut self) -> u32 {
        unsafe { fmi3SetFMUState(self.0, self.1) }
    }
}

/// A fresh FMI 2.0 and FMI 3.0 Co-Simulation instance of the valve, freed on drop.
pub fn instances() -> (Fmi2, Fmi3) {
    let guid = CString::new(stiction_valve::interface::variables::guid()).unwrap_or_default();
    let callbacks = fmi2CallbackFunctions {
        logger: Some(fmi_sys::fmi2::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut::<c_void>(),
    };
    // SAFETY: valid strings and callbacks (copied by the FMU); the instances are freed on drop.
    let (c2, c3) = unsafe {
        (
            fmi2Instantiate(
                c"differential".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                &callbacks,
                0,
                0,
            ),
            fmi3InstantiateCoSimulation(
                c"differential".as_ptr(),
                guid.as_ptr(),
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
            ),
        )
    };
    assert!(!c2.is_null() && !c3.is_null(), "both versions instantiate");
    (Fmi2(c2, ptr::null_mut()), Fmi3(c3, ptr::null_mut()))
}

impl Drop for Fmi2 {
    fn drop(&mut self) {
        // SAFETY: the instance made by `instances` (its states are freed with it).
        unsafe { fmi2FreeInstance(self.0) }
    }
}

impl Drop for Fmi3 {
    fn drop(&mut self) {
        // SAFETY: the instance made by `instances` (its states are freed with it).
        unsafe { fmi3FreeInstance(self.0) }
    }
}
