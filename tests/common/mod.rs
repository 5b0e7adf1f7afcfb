//! Loads the built FMU library and drives it through its C API, as a master would.
// Shared by several test binaries; each uses only part of it.
#![allow(dead_code, unused_imports)]

use std::ffi::{CString, c_void};
use std::path::PathBuf;
use std::ptr;
use std::sync::{Mutex, Once};

use fmi_sys::fmi2::{
    Fmi2Binding, fmi2CallbackFunctions, fmi2Component, fmi2Status, fmi2Type,
    fmi2Type_fmi2CoSimulation, fmi2Type_fmi2ModelExchange,
};

pub use fmi_sys::fmi2::{
    fmi2Status_fmi2Discard as DISCARD, fmi2Status_fmi2Error as ERROR,
    fmi2Status_fmi2Fatal as FATAL, fmi2Status_fmi2OK as OK,
};

pub mod fmi3;
pub mod rng;
pub mod xml;

pub const OP: u32 = 1;
pub const MV: u32 = 2;
pub const STUCK: u32 = 3;
pub const FS: u32 = 4;
pub const FD: u32 = 5;
pub const MODEL: u32 = 6;
pub const TS: u32 = 7;

/// The cdylib cargo built next to this test binary (target/<profile>/).
pub fn library_path() -> PathBuf {
    let exe = std::env::current_exe().expect("test binary path");
    let profile_dir = exe
        .parent()
        .and_then(|deps| deps.parent())
        .expect("target/<profile>/deps");
    profile_dir.join(format!(
        "{}stiction_valve{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ))
}

pub fn load() -> Fmi2Binding {
    load_from(&library_path())
}

/// The FMU library at `path` (the benches load the packaged, cdylib-only build).
pub fn load_from(path: &std::path::Path) -> Fmi2Binding {
    assert!(
        path.exists(),
        "{} is missing: `cargo test` does not build the cdylib; run `cargo build` first \
         (scripts/test.sh does)",
        path.display()
    );
    // SAFETY: loading the FMU library built from this crate.
    unsafe { Fmi2Binding::new(path) }.expect("the FMU library loads")
}

/// Every message the FMUs logged, as (instance name, message).
static MESSAGES: Mutex<Vec<(String, String)>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, record: &log::Record) {
        if let Ok(mut messages) = MESSAGES.lock() {
            messages.push((record.target().to_string(), record.args().to_string()));
        }
    }
    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;
static INIT: Once = Once::new();

/// Callbacks whose logger goes through fmi-sys's C handler (a real variadic C function).
pub fn callbacks() -> fmi2CallbackFunctions {
    INIT.call_once(|| {
        let _ = log::set_logger(&CAPTURE);
        log::set_max_level(log::LevelFilter::Trace);
    });
    fmi2CallbackFunctions {
        logger: Some(fmi_sys::fmi2::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::null_mut::<c_void>(),
    }
}

/// What instance `name` has logged so far.
pub fn messages_of(name: &str) -> Vec<String> {
    MESSAGES
        .lock()
        .map(|m| {
            m.iter()
                .filter(|(n, _)| n == name)
                .map(|(_, msg)| msg.clone())
                .collect()
        })
        .unwrap_or_default()
}

pub fn guid() -> CString {
    CString::new(stiction_valve::interface::variables::guid()).expect("no NUL")
}

/// One instance of the FMU, freed on drop.
pub struct Instance<'a> {
    pub fmu: &'a Fmi2Binding,
    pub c: fmi2Component,
    pub name: String,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl<'a> Instance<'a> {
    pub fn try_new(
        fmu: &'a Fmi2Binding,
        name: &str,
        fmu_type: fmi2Type,
        guid: &CString,
        logging_on: bool,
    ) -> Option<Self> {
        let callbacks = Box::new(callbacks());
        let c_name = CString::new(name).expect("no NUL");
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            fmu.fmi2Instantiate(
                c_name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                c"file:///tmp".as_ptr(),
                &*callbacks,
                0,
                i32::from(logging_on),
            )
        };
        (!c.is_null()).then(|| Instance {
            fmu,
            c,
            name: name.to_string(),
            _callbacks: callbacks,
        })
    }

    pub fn new(fmu: &'a Fmi2Binding, name: &str) -> Self {
        Self::try_new(fmu, name, fmi2Type_fmi2CoSimulation, &guid(), false).expect("instantiates")
    }

    /// Instantiated, set up at t = 0 and in initialisation mode.
    pub fn initialising(fmu: &'a Fmi2Binding, name: &str) -> Self {
        Self::initialising_as(fmu, name, fmi2Type_fmi2CoSimulation)
    }

    fn initialising_as(fmu: &'a Fmi2Binding, name: &str, fmu_type: fmi2Type) -> Self {
        let instance = Self::try_new(fmu, name, fmu_type, &guid(), false).expect("instantiates");
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(fmu.fmi2SetupExperiment(instance.c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmu.fmi2EnterInitializationMode(instance.c), OK);
        }
        instance
    }

    /// Initialised at rest at `op` with the given valve and model.
    pub fn running(
        fmu: &'a Fmi2Binding,
        name: &str,
        fs: f64,
        fd: f64,
        model: i32,
        op: f64,
    ) -> Self {
        Self::initialising(fmu, name).initialised(fs, fd, model, op)
    }

    /// From initialisation mode to a valve at rest at `op`.
    fn initialised(self, fs: f64, fd: f64, model: i32, op: f64) -> Self {
        assert_eq!(self.set_reals(&[FS, FD, OP], &[fs, fd, op]), OK);
        assert_eq!(self.set_integers(&[MODEL], &[model]), OK);
        // SAFETY: a live instance.
        assert_eq!(unsafe { self.fmu.fmi2ExitInitializationMode(self.c) }, OK);
        self
    }

    /// A Model Exchange instance initialised at rest at `op`, in Event Mode at t = 0.
    pub fn model_exchange(
        fmu: &'a Fmi2Binding,
        name: &str,
        fs: f64,
        fd: f64,
        model: i32,
        op: f64,
    ) -> Self {
        Self::initialising_as(fmu, name, fmi2Type_fmi2ModelExchange).initialised(fs, fd, model, op)
    }

    /// Model Exchange: fmi2NewDiscreteStates; the next event time, or the failing status.
    pub fn new_discrete_states(&self) -> Result<f64, fmi2Status> {
        let mut info = fmi_sys::fmi2::fmi2EventInfo::default();
        // SAFETY: a live instance and a writable event info.
        let status = unsafe { self.fmu.fmi2NewDiscreteStates(self.c, &mut info) };
        if status != OK {
            return Err(status);
        }
        assert_eq!(
            info.newDiscreteStatesNeeded, 0,
            "one iteration settles the valve"
        );
        assert_ne!(info.nextEventTimeDefined, 0, "the next sample is announced");
        Ok(info.nextEventTime)
    }

    /// Model Exchange, from Continuous-Time Mode: to the event at `t` with `op`, and back.
    pub fn event(&self, t: f64, op: f64) -> Result<f64, fmi2Status> {
        // SAFETY: a live instance.
        unsafe {
            let status = self.fmu.fmi2SetTime(self.c, t);
            if status != OK {
                return Err(status);
            }
            assert_eq!(self.set_reals(&[OP], &[op]), OK);
            assert_eq!(self.fmu.fmi2EnterEventMode(self.c), OK);
        }
        let next = self.new_discrete_states()?;
        // SAFETY: a live instance.
        assert_eq!(unsafe { self.fmu.fmi2EnterContinuousTimeMode(self.c) }, OK);
        Ok(next)
    }

    pub fn set_reals(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of equal length.
        unsafe {
            self.fmu
                .fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }

    pub fn set_integers(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        // SAFETY: arrays of equal length.
        unsafe {
            self.fmu
                .fmi2SetInteger(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }

    pub fn get_real(&self, vr: u32) -> Result<f64, fmi2Status> {
        let mut value = f64::NAN;
        // SAFETY: one reference, one value.
        let status = unsafe { self.fmu.fmi2GetReal(self.c, &vr, 1, &mut value) };
        if status == OK { Ok(value) } else { Err(status) }
    }

    pub fn get_bool(&self, vr: u32) -> Result<bool, fmi2Status> {
        let mut value = -1;
        // SAFETY: one reference, one value.
        let status = unsafe { self.fmu.fmi2GetBoolean(self.c, &vr, 1, &mut value) };
        if status == OK {
            Ok(value != 0)
        } else {
            Err(status)
        }
    }

    pub fn mv(&self) -> f64 {
        self.get_real(MV).expect("MV is readable")
    }

    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { self.fmu.fmi2DoStep(self.c, t, h, 1) }
    }

    /// Sets OP and takes one step.
    pub fn sample(&self, t: f64, h: f64, op: f64) -> fmi2Status {
        let status = self.set_reals(&[OP], &[op]);
        if status != OK {
            return status;
        }
        self.step(t, h)
    }

    pub fn messages(&self) -> Vec<String> {
        messages_of(&self.name)
    }

    pub fn logged(&self, fragment: &str) -> bool {
        self.messages().iter().any(|m| m.contains(fragment))
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the instance is live and not used after this.
        unsafe { self.fmu.fmi2FreeInstance(self.c) };
    }
}
