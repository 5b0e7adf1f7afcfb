//! The cost of one valve sample through the FMU's C API (fmi2SetReal, fmi2DoStep, fmi2GetReal
//! on the built library, loaded as a master loads it) beside the same loop on a minimal
//! implementation of the revised model (the floor), and an hour in one fmi2DoStep at
//! Ts = 0.01 s with OP held and with OP varying (input derivative). `scripts/bench.sh` runs it
//! and reports the ratio.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;

use common::*;
use criterion::{Criterion, criterion_group, criterion_main};

/// The revised model and nothing else: no call-order checks, no validation, no FFI.
struct MinimalValve {
    fs: f64,
    fd: f64,
    op: f64,
    u_prev: f64,
    x: f64,
    cum_u: f64,
    d_prev: f64,
    slipping: bool,
}

impl MinimalValve {
    fn new(fs: f64, fd: f64, op: f64) -> Self {
        let u = op.clamp(0.0, 100.0);
        Self {
            fs,
            fd,
            op,
            u_prev: u,
            x: u,
            cum_u: 0.0,
            d_prev: 0.0,
            slipping: false,
        }
    }

    // Not inlined: a master calls the FMU through function pointers, so the floor pays calls too.
    #[inline(never)]
    fn set_op(&mut self, op: f64) {
        self.op = op;
    }

    #[inline(never)]
    fn step(&mut self) {
        let u = self.op.clamp(0.0, 100.0);
        let du = u - self.u_prev;
        let d = if du > 0.0 {
            1.0
        } else if du < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.cum_u += du;
        if self.slipping && d * self.d_prev > 0.0 {
            self.x = u - d * self.fd;
            self.cum_u = d * self.fd;
        } else if self.cum_u.abs() > self.fs {
            let s = self.cum_u.signum();
            self.x = u - s * self.fd;
            self.cum_u = s * self.fd;
            self.slipping = true;
        } else {
            self.slipping = false;
        }
        self.x = self.x.clamp(0.0, 100.0);
        self.u_prev = u;
        self.d_prev = d;
    }

    #[inline(never)]
    fn mv(&self) -> f64 {
        self.x
    }
}

/// One period of OP, a slow sine the valve sticks and slips on, read from a table so that both
/// loops pay the same few instructions for their input.
fn op_table() -> Vec<f64> {
    (0..2000)
        .map(|k| 50.0 + 40.0 * (k as f64 * std::f64::consts::TAU / 2000.0).sin())
        .collect()
}

fn one_sample(c: &mut Criterion) {
    let mut group = c.benchmark_group("sample");
    let ops = op_table();
    group.bench_function("floor", |b| {
        let mut valve = MinimalValve::new(4.0, 3.0, 50.0);
        let mut k = 0;
        b.iter(|| {
            valve.set_op(black_box(ops[k % ops.len()]));
            valve.step();
            k += 1;
            black_box(valve.mv())
        })
    });
    group.bench_function("fmu_c_api", |b| {
        let fmu = load();
        let valve = Instance::running(&fmu, "bench", 4.0, 3.0, 1, 50.0);
        let (op_ref, mv_ref) = (OP, MV);
        let h = 0.01;
        let mut k = 0;
        b.iter(|| {
            let op = black_box(ops[k % ops.len()]);
            let mut mv = 0.0;
            // SAFETY: a live instance, one reference and one value per call.
            unsafe {
                fmu.fmi2SetReal(valve.c, &op_ref, 1, &op);
                fmu.fmi2DoStep(valve.c, k as f64 * h, h, 1);
                fmu.fmi2GetReal(valve.c, &mv_ref, 1, &mut mv);
            }
            k += 1;
            black_box(mv)
        })
    });
    group.finish();
    // Each call alone, to show where the C API's time goes.
    let mut calls = c.benchmark_group("call");
    let fmu = load();
    let valve = Instance::running(&fmu, "calls", 4.0, 3.0, 1, 50.0);
    calls.bench_function("fmi2SetReal", |b| {
        // SAFETY: a live instance, one reference and one value.
        b.iter(|| unsafe { fmu.fmi2SetReal(valve.c, &OP, 1, &black_box(50.0)) })
    });
    calls.bench_function("fmi2GetReal", |b| {
        let mut mv = 0.0;
        // SAFETY: as above.
        b.iter(|| unsafe { fmu.fmi2GetReal(valve.c, &MV, 1, &mut mv) })
    });
    // Criterion calls this closure more than once: the step count lives outside it, so that
    // every call meets the FMU's own time.
    let steps = std::cell::Cell::new(0u64);
    calls.bench_function("fmi2DoStep", |b| {
        b.iter(|| {
            let k = steps.replace(steps.get() + 1);
            // SAFETY: a live instance.
            unsafe { fmu.fmi2DoStep(valve.c, k as f64 * 0.01, 0.01, 1) }
        })
    });
    calls.finish();
}

fn hour_in_one_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("hour_at_ts_0.01");
    group.sample_size(20);
    let fmu = load();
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
