//! The differential test of the two FMI versions (`tests/differential/script.rs`): random
//! scripts of calls on an FMI 2.0 and an FMI 3.0 Co-Simulation instance of the built library,
//! every status and output compared after every call. `fuzz/fuzz_targets/differential.rs` plays
//! the same scripts from libFuzzer's bytes.

mod common;

#[path = "differential/script.rs"]
mod script;

use std::ptr;

use common::fmi3::{Instance3, Kind, load3};
use common::rng::Rng;
use common::*;
use fmi_sys::fmi2::fmi2FMUstate;
use fmi_sys::fmi3::fmi3FMUState;
use script::{Version, play};

struct Fmi2<'a> {
    valve: Instance<'a>,
    state: fmi2FMUstate,
}

impl Version for Fmi2<'_> {
    fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> u32 {
        let (fmu, c) = (self.valve.fmu, self.valve.c);
        // SAFETY: a live instance.
        unsafe {
            let status = fmu.fmi2SetupExperiment(
                c,
                0,
                0.0,
                start,
                i32::from(stop.is_some()),
                stop.unwrap_or(0.0),
            );
            if status != OK {
                return status;
            }
            fmu.fmi2EnterInitializationMode(c)
        }
    }
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> u32 {
        self.valve.set_reals(vrs, values)
    }
    fn set_model(&mut self, model: i32) -> u32 {
        self.valve.set_integers(&[MODEL], &[model])
    }
    fn exit_initialization(&mut self) -> u32 {
        // SAFETY: a live instance.
        unsafe { self.valve.fmu.fmi2ExitInitializationMode(self.valve.c) }
    }
    fn step(&mut self, t: f64, h: f64) -> u32 {
        self.valve.step(t, h)
    }
    fn get_real(&mut self, vr: u32) -> (u32, u64) {
        match self.valve.get_real(vr) {
            Ok(v) => (0, v.to_bits()),
            Err(status) => (status, 0),
        }
    }
    fn get_stuck(&mut self) -> (u32, bool) {
        match self.valve.get_bool(STUCK) {
            Ok(v) => (0, v),
            Err(status) => (status, false),
        }
    }
    fn terminate(&mut self) -> u32 {
        // SAFETY: a live instance.
        unsafe { self.valve.fmu.fmi2Terminate(self.valve.c) }
    }
    fn reset(&mut self) -> u32 {
        // SAFETY: a live instance.
        unsafe { self.valve.fmu.fmi2Reset(self.valve.c) }
    }
    fn save(&mut self) -> u32 {
        // SAFETY: a live instance; the state is NULL or one of its own (overwritten).
        unsafe {
            self.valve
                .fmu
                .fmi2GetFMUstate(self.valve.c, &mut self.state)
        }
    }
    fn restore(&mut self) -> u32 {
        // SAFETY: a live instance; the state is NULL (refused) or one of its own.
        unsafe { self.valve.fmu.fmi2SetFMUstate(self.valve.c, self.state) }
    }
}

struct Fmi3<'a> {
    valve: Instance3<'a>,
    state: fmi3FMUState,
}

impl Version for Fmi3<'_> {
    fn enter_initialization(&mut self, start: f64, stop: Option<f64>) -> u32 {
        // SAFETY: a live instance.
        unsafe {
            self.valve.fmu.fmi3EnterInitializationMode(
                self.valve.c,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        }
    }
    fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> u32 {
        self.valve.set(vrs, values)
    }
    fn set_model(&mut self, model: i32) -> u32 {
        // SAFETY: a live instance; one reference, one value.
        unsafe {
            self.valve
                .fmu
                .fmi3SetInt32(self.valve.c, &MODEL, 1, &model, 1)
        }
    }
    fn exit_initialization(&mut self) -> u32 {
        // SAFETY: a live instance.
        unsafe { self.valve.fmu.fmi3ExitInitializationMode(self.valve.c) }
    }
    fn step(&mut self, t: f64, h: f64) -> u32 {
        self.valve.step(t, h).0
    }
    fn get_real(&mut self, vr: u32) -> (u32, u64) {
        match self.valve.get(vr) {
            Ok(v) => (0, v.to_bits()),
            Err(status) => (status, 0),
        }
    }
    fn get_stuck(&mut self) -> (u32, bool) {
        let mut stuck = false;
        // SAFETY: a live instance; one reference, one value.
        let status = unsafe {
            self.valve
                .fmu
                .fmi3GetBoolean(self.valve.c, &STUCK, 1, &mut stuck, 1)
        };
        if status == 0 {
            (0, stuck)
        } else {
            (status, false)
        }
    }
    fn terminate(&mut self) -> u32 {
        // SAFETY: a live instance.
        unsafe { self.valve.fmu.fmi3Terminate(self.valve.c) }
    }
    fn reset(&mut self) -> u32 {
        // SAFETY: a live instance.
        unsafe { self.valve.fmu.fmi3Reset(self.valve.c) }
    }
    fn save(&mut self) -> u32 {
        // SAFETY: a live instance; the state is NULL or one of its own (overwritten).
        unsafe {
            self.valve
                .fmu
                .fmi3GetFMUState(self.valve.c, &mut self.state)
        }
    }
    fn restore(&mut self) -> u32 {
        // SAFETY: a live instance; the state is NULL (refused) or one of its own.
        unsafe { self.valve.fmu.fmi3SetFMUState(self.valve.c, self.state) }
    }
}

#[test]
fn fmi2_and_fmi3_answer_every_script_alike() {
    let fmu2 = load();
    let fmu3 = load3();
    let mut steps = 0;
    for seed in 1..=200u64 {
        let mut fmi2 = Fmi2 {
            valve: Instance::new(&fmu2, &format!("d2-{seed}")),
            state: ptr::null_mut(),
        };
        let mut fmi3 = Fmi3 {
            valve: Instance3::new(&fmu3, Kind::CoSimulation),
            state: ptr::null_mut(),
        };
        let mut rng = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
        match play(&mut || rng.next(), 400, &mut fmi2, &mut fmi3) {
            Ok(n) => steps += n,
            Err(difference) => panic!("seed {seed}: {difference}"),
        }
    }
    // The scripts reach the running valve, not only refusals before it.
    assert!(steps > 2_000, "only {steps} steps taken");
}
