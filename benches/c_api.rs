//! The cost of one valve sample through the FMU's C API (fmi2SetReal, fmi2DoStep, fmi2GetReal
//! on the built library, called through function pointers as a master calls them) beside the
//! same loop on the floor (`benches/floor`: the revised model alone behind three functions of
//! the same signatures, in its own library, called the same way), with Ts = 0 and with the
//! default Ts = 0.01 s at h = Ts; and an hour in one fmi2DoStep at Ts = 0.01 s with OP held
//! and with OP varying (input derivative). `scripts/bench.sh` runs it and reports the ratios.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use common::*;
use criterion::{Criterion, criterion_group, criterion_main};

#[path = "sample_loop.rs"]
mod sample_loop;

use sample_loop::{FMU_NAMES, Sample3Loop, SampleLoop, Sampler, op_table};

/// The FMU's instance (fs = 4, fd = 3, at rest at 50 %) with the given sample period, behind
/// the same kind of loop as the floor.
fn fmu_loop<'a>(
    fmu: &'a fmi_sys::fmi2::Fmi2Binding,
    name: &str,
    ts: f64,
) -> (Instance<'a>, SampleLoop) {
    let valve = Instance::initialising(fmu, name);
    valve.set_reals(&[FS, FD, OP, TS], &[4.0, 3.0, 50.0, ts]);
    // SAFETY: a live instance in initialisation mode.
    unsafe { fmu.fmi2ExitInitializationMode(valve.c) };
    // SAFETY: the FMU's library exports the three functions; `valve.c` is its instance.
    let sample_loop = unsafe {
        SampleLoop::new(
            &sample_loop::shipped_library(&library_path()),
            FMU_NAMES,
            valve.c,
            (OP, MV, 0.01),
        )
    };
    (valve, sample_loop)
}

/// The FMI 3.0 Co-Simulation instance (fs = 4, fd = 3, at rest at 50 %) with the given Ts.
fn fmu3_loop<'a>(
    fmu: &'a fmi_sys::fmi3::Fmi3Binding,
    ts: f64,
) -> (fmi3::Instance3<'a>, Sample3Loop) {
    let valve = fmi3::Instance3::running(fmu, fmi3::Kind::CoSimulation, 4.0, 3.0, ts, 1, 50.0);
    // Logging off, as the FMI 2.0 instances are (the helper instantiates with it on).
    // SAFETY: a live instance; no categories.
    unsafe { fmu.fmi3SetDebugLogging(valve.c, false, 0, std::ptr::null()) };
    // SAFETY: the FMU's library exports the FMI 3.0 functions; `valve.c` is its instance.
    let sample_loop = unsafe {
        Sample3Loop::new(
            &sample_loop::shipped_library(&library_path()),
            valve.c,
            0.01,
        )
    };
    (valve, sample_loop)
}

/// A Model Exchange instance (fs = 4, fd = 3, Ts = 0.01 s) in Continuous-Time Mode at t = 0.
fn event_loop(fmu: &fmi_sys::fmi2::Fmi2Binding) -> (Instance<'_>, sample_loop::EventLoop) {
    let valve = Instance::model_exchange(fmu, "bench-me", 4.0, 3.0, 1, 50.0);
    valve
        .new_discrete_states()
        .expect("the first event iteration");
    // SAFETY: a live instance in Event Mode.
    unsafe { fmu.fmi2EnterContinuousTimeMode(valve.c) };
    // SAFETY: the shipped library; a Model Exchange instance of it in Continuous-Time Mode.
    let events = unsafe {
        sample_loop::EventLoop::new(
            &sample_loop::shipped_library(&library_path()),
            valve.c,
            0.01,
        )
    };
    (valve, events)
}

fn bench_loop(
    group: &mut criterion::BenchmarkGroup<criterion::measurement::WallTime>,
    name: &str,
    sample_loop: &impl Sampler,
) {
    let ops = op_table();
    // Criterion calls the closure more than once: the sample count lives outside it, so that
    // every step meets the FMU's own time.
    let k = std::cell::Cell::new(0u64);
    group.bench_function(name, |b| {
        b.iter(|| {
            let n = k.replace(k.get() + 1);
            black_box(sample_loop.sample(n, black_box(ops[n as usize % ops.len()])))
        })
    });
}

fn one_sample(c: &mut Criterion) {
    let shipped = sample_loop::shipped_library(&library_path());
    let fmu = load_from(&shipped);
    let mut group = c.benchmark_group("sample");
    let floor = sample_loop::floor(&library_path(), 0.01);
    bench_loop(&mut group, "floor", &floor);
    // Ts = 0: one sample per step; Ts = 0.01 s (the default) at h = Ts: one sample per step too.
    let (_valve, ts0) = fmu_loop(&fmu, "bench-ts0", 0.0);
    bench_loop(&mut group, "fmu_ts_0", &ts0);
    let (_valve, ts_default) = fmu_loop(&fmu, "bench-ts-default", 0.01);
    bench_loop(&mut group, "fmu_ts_default", &ts_default);
    // The same through the FMI 3.0 functions of the same library.
    let fmu3 = fmi3::load3_from(&shipped);
    let (_valve3, fmi3_ts0) = fmu3_loop(&fmu3, 0.0);
    bench_loop(&mut group, "fmu3_ts_0", &fmi3_ts0);
    let (_valve3, fmi3_ts_default) = fmu3_loop(&fmu3, 0.01);
    bench_loop(&mut group, "fmu3_ts_default", &fmi3_ts_default);
    // One Model Exchange time event (six calls), for scale beside the three calls above.
    let (_valve_me, events) = event_loop(&fmu);
    bench_loop(&mut group, "fmu_me_event", &events);
    group.finish();
    // Each call alone, to show where the C API's time goes.
    let mut calls = c.benchmark_group("call");
    let (valve, sample_loop) = fmu_loop(&fmu, "calls", 0.01);
    calls.bench_function("fmi2SetReal", |b| {
        // SAFETY: a live instance, one reference and one value.
        b.iter(|| unsafe { (sample_loop.set_real)(valve.c, &OP, 1, &black_box(50.0)) })
    });
    calls.bench_function("fmi2GetReal", |b| {
        let mut mv = 0.0;
        // SAFETY: as above.
        b.iter(|| unsafe { (sample_loop.get_real)(valve.c, &MV, 1, &mut mv) })
    });
    let steps = std::cell::Cell::new(0u64);
    calls.bench_function("fmi2DoStep", |b| {
        b.iter(|| {
            let k = steps.replace(steps.get() + 1);
            // SAFETY: a live instance.
            unsafe { (sample_loop.do_step)(valve.c, k as f64 * 0.01, 0.01, 1) }
        })
    });
    calls.finish();
}

fn hour_in_one_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("hour_at_ts_0.01");
    group.sample_size(20);
    let shipped = sample_loop::shipped_library(&library_path());
    let fmu = load_from(&shipped);
    for (name, slope) in [("op_held", 0.0), ("op_varying", 0.02)] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let valve = Instance::initialising(&fmu, "hour");
                valve.set_reals(&[FS, FD, TS, OP], &[4.0, 3.0, 0.01, 10.0]);
                // SAFETY: a live instance; one reference, order and value.
                unsafe {
                    fmu.fmi2ExitInitializationMode(valve.c);
                    valve.set_reals(&[OP], &[20.0]);
                    // 0.02 %/s: from 20 % to 92 % over the hour, sticking and slipping.
                    fmu.fmi2SetRealInputDerivatives(valve.c, &OP, 1, &1, &slope);
                    fmu.fmi2DoStep(valve.c, 0.0, 3600.0, 1);
                }
                black_box(valve.mv())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, one_sample, hour_in_one_step);
criterion_main!(benches);
