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

/// The floor valve (fs = 4, fd = 3, at rest at 50 %) behind its three functions.
pub fn floor(fmu_library: &Path, h: f64) -> SampleLoop {
    let path = floor_library(fmu_library);
    // SAFETY: the floor library exports floor_new with this signature; the valve it makes is
    // what its three functions take.
    unsafe {
        let lib = libloading::Library::new(&path).unwrap_or_else(|e| {
            panic!(
                "{}: {e}; build it with `cargo build --release -p valve-floor`",
                path.display()
            )
        });
        let new = *lib.get::<FloorNew>(b"floor_new").expect("floor_new");
        let component = new(4.0, 3.0, 50.0);
        SampleLoop::new(&path, FLOOR_NAMES, component, (0, 0, h))
    }
}
