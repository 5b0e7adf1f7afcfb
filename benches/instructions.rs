//! Instructions per sample, for callgrind: `instructions floor|checked_floor_ts_0|
//! checked_floor_ts_default|fmu_ts_0|fmu_ts_default|fmu3_ts_0|fmu3_ts_default|fmu_me_event N`
//! runs N samples of that loop (`benches/sample_loop.rs`) and nothing else worth counting.
//! `scripts/bench.sh` runs it under `valgrind --tool=callgrind` for two N and takes the
//! difference over the difference of N, so that loading and set-up cancel out. With a third
//! argument `timed` it prints the loop's own nanoseconds per sample (for
//! `python/bench/interleaved.py`, which runs the loops in turn on a noisy machine).

#[path = "../tests/common/mod.rs"]
mod common;
#[path = "sample_loop.rs"]
mod sample_loop;

use std::hint::black_box;

use common::*;
use sample_loop::{FMU_NAMES, Sample3Loop, SampleLoop, Sampler, op_table};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let timed = args.get(3).is_some_and(|a| a == "timed");
    let (Some(which), Some(n)) = (args.get(1), args.get(2).and_then(|n| n.parse::<u64>().ok()))
    else {
        eprintln!(
            "usage: instructions floor|checked_floor_ts_0|checked_floor_ts_default|fmu_ts_0|fmu_ts_default|fmu3_ts_0|fmu3_ts_default|fmu_me_event N [timed]"
        );
        std::process::exit(2);
    };
    let shipped = sample_loop::shipped_library(&library_path());
    let fmu = load_from(&shipped);
    let valve = Instance::initialising(&fmu, "instructions");
    let fmu3 = common::fmi3::load3_from(&shipped);
    // Each arm runs its loop through `run`, monomorphised: the count holds no dynamic call.
    match which.as_str() {
        "floor" => run(timed, &sample_loop::floor(&library_path(), 0.01), n),
        "checked_floor_ts_0" => run(timed, &sample_loop::checked_floor(&library_path(), 0.0), n),
        "checked_floor_ts_default" => {
            run(timed, &sample_loop::checked_floor(&library_path(), 0.01), n)
        }
        "fmu_me_event" => {
            let valve = Instance::model_exchange(&fmu, "instructions-me", 4.0, 3.0, 1, 50.0);
            valve
                .new_discrete_states()
                .expect("the first event iteration");
            // SAFETY: a live instance in Event Mode, then the shipped library's ME instance.
            unsafe {
                fmu.fmi2EnterContinuousTimeMode(valve.c);
                let component = valve.c;
                std::mem::forget(valve);
                run(
                    timed,
                    &sample_loop::EventLoop::new(&shipped, component, 0.01),
                    n,
                )
            }
        }
        "fmu3_ts_0" | "fmu3_ts_default" => {
            let ts = if which == "fmu3_ts_0" { 0.0 } else { 0.01 };
            let valve = common::fmi3::Instance3::running(
                &fmu3,
                common::fmi3::Kind::CoSimulation,
                4.0,
                3.0,
                ts,
                1,
                50.0,
            );
            // Logging off, as the FMI 2.0 instances are (the helper instantiates with it on).
            // SAFETY: a live instance; no categories.
            unsafe { fmu3.fmi3SetDebugLogging(valve.c, false, 0, std::ptr::null()) };
            // The instance lives as long as the run: the process ends after the loop.
            let instance = valve.c;
            std::mem::forget(valve);
            // SAFETY: an FMI 3.0 instance of the shipped library.
            run(
                timed,
                &unsafe { Sample3Loop::new(&shipped, instance, 0.01) },
                n,
            )
        }
        "fmu_ts_0" | "fmu_ts_default" => {
            let ts = if which == "fmu_ts_0" { 0.0 } else { 0.01 };
            valve.set_reals(&[FS, FD, OP, TS], &[4.0, 3.0, 50.0, ts]);
            // SAFETY: a live instance in initialisation mode; the library exports the three.
            unsafe {
                fmu.fmi2ExitInitializationMode(valve.c);
                let fmu_loop = SampleLoop::new(
                    &sample_loop::shipped_library(&library_path()),
                    FMU_NAMES,
                    valve.c,
                    (OP, MV, 0.01),
                );
                run(timed, &fmu_loop, n)
            }
        }
        other => {
            eprintln!("unknown loop {other}");
            std::process::exit(2);
        }
    }
}

/// N samples of one loop, and nothing else worth counting; timed, it prints the loop's
/// nanoseconds per sample. Inlined into its caller, as the loop was before it was timed: out of
/// line it reloads the loop's fields, two instructions a sample more.
#[inline(always)]
fn run(timed: bool, sample_loop: &impl Sampler, n: u64) {
    let ops = op_table();
    let mut sum = 0.0;
    let start = std::time::Instant::now();
    for k in 0..n {
        sum += sample_loop.sample(k, ops[k as usize % ops.len()]);
    }
    let elapsed = start.elapsed();
    black_box(sum);
    if timed {
        println!("{}", elapsed.as_nanos() as f64 / n.max(1) as f64);
    }
}
