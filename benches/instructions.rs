//! Instructions per sample, for callgrind: `instructions floor|fmu_ts_0|fmu_ts_default N` runs
//! N samples of that loop (`benches/sample_loop.rs`) and nothing else worth counting.
//! `scripts/bench.sh` runs it under `valgrind --tool=callgrind` for two N and takes the
//! difference over the difference of N, so that loading and set-up cancel out.

#[path = "../tests/common/mod.rs"]
mod common;
#[path = "sample_loop.rs"]
mod sample_loop;

use std::hint::black_box;

use common::*;
use sample_loop::{FMU_NAMES, SampleLoop, op_table};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(which), Some(n)) = (args.get(1), args.get(2).and_then(|n| n.parse::<u64>().ok()))
    else {
        eprintln!("usage: instructions floor|fmu_ts_0|fmu_ts_default N");
        std::process::exit(2);
    };
    let shipped = sample_loop::shipped_library(&library_path());
    let fmu = load_from(&shipped);
    let valve = Instance::initialising(&fmu, "instructions");
    let sample_loop = match which.as_str() {
        "floor" => sample_loop::floor(&library_path(), 0.01),
        "fmu_ts_0" | "fmu_ts_default" => {
            let ts = if which == "fmu_ts_0" { 0.0 } else { 0.01 };
            valve.set_reals(&[FS, FD, OP, TS], &[4.0, 3.0, 50.0, ts]);
            // SAFETY: a live instance in initialisation mode; the library exports the three.
            unsafe {
                fmu.fmi2ExitInitializationMode(valve.c);
                SampleLoop::new(
                    &sample_loop::shipped_library(&library_path()),
                    FMU_NAMES,
                    valve.c,
                    (OP, MV, 0.01),
                )
            }
        }
        other => {
            eprintln!("unknown loop {other}");
            std::process::exit(2);
        }
    };
    let ops = op_table();
    let mut sum = 0.0;
    for k in 0..n {
        sum += sample_loop.sample(k, ops[k as usize % ops.len()]);
    }
    black_box(sum);
}
