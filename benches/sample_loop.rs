//! One valve sample as a master makes it: fmi2SetReal(OP), fmi2DoStep(t, h), fmi2GetReal(MV),
//! through raw function pointers taken from the loaded library, for the FMU and for the floor
//! (`benches/floor`, the revised model alone behind the same three signatures). Shared by the
//! criterion bench and the instruction-count harness.
#![allow(dead_code)]

use std::ffi::c_void;
use std::path::Path;

pub type SetReal = unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64) -> u32;
pub type DoStep = unsafe extern "C" fn(*mut c_void, f64, f64, i32) -> u32;
pub type GetReal = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64) -> u32;

/// The three entry points and the instance they act on.
pub struct SampleLoop {
    pub set_real: SetReal,
    pub do_step: DoStep,
    pub get_real: GetReal,
    pub component: *mut c_void,
    pub op_vr: u32,
    pub mv_vr: u32,
    pub h: f64,
    // Keeps the library loaded while the pointers are in use.
    _library: libloading::Library,
}

impl SampleLoop {
    /// # Safety
    /// `library` exports `names` with the signatures above; `component` is an instance of it.
    pub unsafe fn new(
        library: &Path,
        names: [&str; 3],
        component: *mut c_void,
        (op_vr, mv_vr, h): (u32, u32, f64),
    ) -> Self {
        // SAFETY: as promised by the caller.
        unsafe {
            let lib = libloading::Library::new(library).expect("the library loads");
            let set_real = *lib.get::<SetReal>(names[0].as_bytes()).expect("set");
            let do_step = *lib.get::<DoStep>(names[1].as_bytes()).expect("step");
            let get_real = *lib.get::<GetReal>(names[2].as_bytes()).expect("get");
            Self {
                set_real,
                do_step,
                get_real,
                component,
                op_vr,
                mv_vr,
                h,
                _library: lib,
            }
        }
    }

    /// Sample `k`: OP in, one step, MV out.
    #[inline(always)]
    pub fn sample(&self, k: u64, op: f64) -> f64 {
        let mut mv = 0.0;
        // SAFETY: a live instance, one reference and one value per call.
        unsafe {
            (self.set_real)(self.component, &self.op_vr, 1, &op);
            (self.do_step)(self.component, k as f64 * self.h, self.h, 1);
            (self.get_real)(self.component, &self.mv_vr, 1, &mut mv);
        }
        mv
    }
}

/// A loop that takes one sample per call: the FMI 2.0 or FMI 3.0 calls (or the floor's).
pub trait Sampler {
    fn sample(&self, k: u64, op: f64) -> f64;
}

impl Sampler for SampleLoop {
    #[inline(always)]
    fn sample(&self, k: u64, op: f64) -> f64 {
        SampleLoop::sample(self, k, op)
    }
}

pub type SetFloat64 =
    unsafe extern "C" fn(*mut c_void, *const u32, usize, *const f64, usize) -> u32;
pub type DoStep3 = unsafe extern "C" fn(
    *mut c_void,
    f64,
    f64,
    bool,
    *mut bool,
    *mut bool,
    *mut bool,
    *mut f64,
) -> u32;
pub type GetFloat64 = unsafe extern "C" fn(*mut c_void, *const u32, usize, *mut f64, usize) -> u32;

/// The same sample through the FMI 3.0 calls: fmi3SetFloat64(OP), fmi3DoStep(t, h) with its
/// four out-arguments, fmi3GetFloat64(MV).
pub struct Sample3Loop {
    set: SetFloat64,
    step: DoStep3,
    get: GetFloat64,
    pub instance: *mut c_void,
    h: f64,
    _library: libloading::Library,
}

impl Sample3Loop {
    /// # Safety
    /// `library` is the FMU's; `instance` an FMI 3.0 Co-Simulation instance of it.
    pub unsafe fn new(library: &Path, instance: *mut c_void, h: f64) -> Self {
        // SAFETY: as promised by the caller.
        unsafe {
            let lib = libloading::Library::new(library).expect("the library loads");
            Self {
                set: *lib.get::<SetFloat64>(b"fmi3SetFloat64").expect("set"),
                step: *lib.get::<DoStep3>(b"fmi3DoStep").expect("step"),
                get: *lib.get::<GetFloat64>(b"fmi3GetFloat64").expect("get"),
                instance,
                h,
                _library: lib,
            }
        }
    }
}

impl Sampler for Sample3Loop {
    #[inline(always)]
    fn sample(&self, k: u64, op: f64) -> f64 {
        let (mut mv, mut event, mut terminate, mut early, mut last) =
            (0.0, false, false, false, 0.0);
        let (op_vr, mv_vr) = (1u32, 2u32);
        // SAFETY: a live instance, one reference and one value per call, writable outputs.
        unsafe {
            (self.set)(self.instance, &op_vr, 1, &op, 1);
            (self.step)(
                self.instance,
                k as f64 * self.h,
                self.h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            );
            (self.get)(self.instance, &mv_vr, 1, &mut mv, 1);
        }
        mv
    }
}

pub type SetTime = unsafe extern "C" fn(*mut c_void, f64) -> u32;
pub type ModeChange = unsafe extern "C" fn(*mut c_void) -> u32;
pub type NewDiscreteStates =
    unsafe extern "C" fn(*mut c_void, *mut fmi_sys::fmi2::fmi2EventInfo) -> u32;

/// One Model Exchange time event as a Modelica tool makes it, from Continuous-Time Mode:
/// fmi2SetTime(n Ts), fmi2SetReal(OP), fmi2EnterEventMode, fmi2NewDiscreteStates,
/// fmi2GetReal(MV), fmi2EnterContinuousTimeMode (no continuous states: nothing in between).
pub struct EventLoop {
    set_time: SetTime,
    set_real: SetReal,
    enter_event_mode: ModeChange,
    new_discrete_states: NewDiscreteStates,
    get_real: GetReal,
    enter_continuous_time_mode: ModeChange,
    pub component: *mut c_void,
    ts: f64,
    _library: libloading::Library,
}

impl EventLoop {
    /// # Safety
    /// `library` is the FMU's; `component` a Model Exchange instance of it in Continuous-Time
    /// Mode at t = 0 with sample period `ts`.
    pub unsafe fn new(library: &Path, component: *mut c_void, ts: f64) -> Self {
        // SAFETY: as promised by the caller.
        unsafe {
            let lib = libloading::Library::new(library).expect("the library loads");
            Self {
                set_time: *lib.get::<SetTime>(b"fmi2SetTime").expect("set time"),
                set_real: *lib.get::<SetReal>(b"fmi2SetReal").expect("set"),
                enter_event_mode: *lib.get::<ModeChange>(b"fmi2EnterEventMode").expect("event"),
                new_discrete_states: *lib
                    .get::<NewDiscreteStates>(b"fmi2NewDiscreteStates")
                    .expect("new discrete states"),
                get_real: *lib.get::<GetReal>(b"fmi2GetReal").expect("get"),
                enter_continuous_time_mode: *lib
                    .get::<ModeChange>(b"fmi2EnterContinuousTimeMode")
                    .expect("continuous"),
                component,
                ts,
                _library: lib,
            }
        }
    }
}

impl Sampler for EventLoop {
    #[inline(always)]
    fn sample(&self, k: u64, op: f64) -> f64 {
        let (mut mv, mut info) = (0.0, fmi_sys::fmi2::fmi2EventInfo::default());
        let (op_vr, mv_vr) = (1u32, 2u32);
        // SAFETY: a live instance in Continuous-Time Mode; one reference and one value.
        unsafe {
            (self.set_time)(self.component, (k + 1) as f64 * self.ts);
            (self.set_real)(self.component, &op_vr, 1, &op);
            (self.enter_event_mode)(self.component);
            (self.new_discrete_states)(self.component, &mut info);
            (self.get_real)(self.component, &mv_vr, 1, &mut mv);
            (self.enter_continuous_time_mode)(self.component);
        }
        mv
    }
}

/// One period of OP, a slow sine the valve sticks and slips on, read from a table so that both
/// loops pay the same few instructions for their input.
pub fn op_table() -> Vec<f64> {
    (0..2000)
        .map(|k| 50.0 + 40.0 * (k as f64 * std::f64::consts::TAU / 2000.0).sin())
        .collect()
}

/// The FMU library as shipped: the packager's cdylib-only build for this machine (in
/// target/<triple>/release/, what goes into binaries/linux64/), not the cdylib built beside the
/// rlib in target/release/, whose Rust functions stay exported and are called through the GOT.
pub fn shipped_library(cargo_library: &Path) -> std::path::PathBuf {
    let release = cargo_library.parent().expect("target/release");
    let target = release.parent().expect("target");
    let triple = format!("{}-unknown-linux-gnu", std::env::consts::ARCH);
    let path = target
        .join(triple)
        .join("release")
        .join(cargo_library.file_name().expect("file"));
    assert!(
        path.exists(),
        "{} is missing: run `cargo run --release -p packaging` first (scripts/bench.sh does)",
        path.display()
    );
    path
}

/// The floor's shared library, in target/release/ (`cargo build --release -p valve-floor`).
pub fn floor_library(cargo_library: &Path) -> std::path::PathBuf {
    cargo_library.with_file_name(format!(
        "{}valve_floor{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ))
}

pub const FMU_NAMES: [&str; 3] = ["fmi2SetReal", "fmi2DoStep", "fmi2GetReal"];
pub const FLOOR_NAMES: [&str; 3] = ["floor_set_real", "floor_do_step", "floor_get_real"];
pub type FloorNew = unsafe extern "C" fn(f64, f64, f64) -> *mut c_void;
pub const CHECKED_FLOOR_NAMES: [&str; 3] = [
    "checked_floor_set_real",
    "checked_floor_do_step",
    "checked_floor_get_real",
];
pub type CheckedFloorNew = unsafe extern "C" fn(f64, f64, f64, f64) -> *mut c_void;

/// The floor's library (its path, and the library loaded), and its constructor `name`: the
/// floor's valves are made by it and stepped by functions of the same library.
///
/// # Safety
/// The library exports `name` with the signature `F`, a function pointer, valid while the
/// library returned is loaded.
unsafe fn floor_constructor<F: Copy>(
    fmu_library: &Path,
    name: &str,
) -> (std::path::PathBuf, libloading::Library, F) {
    let path = floor_library(fmu_library);
    // SAFETY: as promised.
    unsafe {
        let lib = libloading::Library::new(&path).unwrap_or_else(|e| {
            panic!(
                "{}: {e}; build it with `cargo build --release -p valve-floor`",
                path.display()
            )
        });
        let new = *lib.get::<F>(name.as_bytes()).expect(name);
        (path, lib, new)
    }
}

/// The floor valve (fs = 4, fd = 3, at rest at 50 %) behind its three functions.
pub fn floor(fmu_library: &Path, h: f64) -> SampleLoop {
    // SAFETY: floor_new has this signature; its valve is what the three functions take.
    unsafe {
        let (path, _lib, new) = floor_constructor::<FloorNew>(fmu_library, "floor_new");
        SampleLoop::new(&path, FLOOR_NAMES, new(4.0, 3.0, 50.0), (0, 0, h))
    }
}

/// The checked floor (`benches/floor/src/checked.rs`: the floor's valve with the checks the FMU
/// keeps and nothing else), the same valve at sample period `ts`, stepped by h = 0.01.
pub fn checked_floor(fmu_library: &Path, ts: f64) -> SampleLoop {
    // SAFETY: checked_floor_new has this signature; its valve is what the three functions take.
    unsafe {
        let (path, _lib, new) =
            floor_constructor::<CheckedFloorNew>(fmu_library, "checked_floor_new");
        SampleLoop::new(
            &path,
            CHECKED_FLOOR_NAMES,
            new(4.0, 3.0, 50.0, ts),
            (1, 2, 0.01),
        )
    }
}
