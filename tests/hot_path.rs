//! The calls masters make every step (get, set, step): every kind of refusal of the three, on a
//! running valve, must leave one message (named for the function) and the valve's values as
//! they were.

mod common;

use common::*;

/// The valve's visible values: OP, MV, stuck, fs, fd, Ts.
fn values(valve: &Instance) -> Vec<f64> {
    let mut seen: Vec<f64> = [OP, MV, FS, FD, TS]
        .iter()
        .map(|&vr| valve.get_real(vr).expect("readable in every state"))
        .collect();
    seen.push(f64::from(u8::from(
        valve.get_bool(STUCK).expect("readable"),
    )));
    seen
}

/// A running valve that has broken away once, with logging on.
fn moving_valve<'a>(fmu: &'a fmi_sys::fmi2::Fmi2Binding, name: &str, ts: f64) -> Instance<'a> {
    let valve = Instance::try_new(
        fmu,
        name,
        fmi_sys::fmi2::fmi2Type_fmi2CoSimulation,
        &guid(),
        true,
    )
    .expect("instantiates");
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(
            valve.fmu.fmi2SetupExperiment(valve.c, 0, 0.0, 0.0, 0, 0.0),
            OK
        );
        assert_eq!(valve.fmu.fmi2EnterInitializationMode(valve.c), OK);
    }
    assert_eq!(
        valve.set_reals(&[FS, FD, OP, TS], &[4.0, 3.0, 50.0, ts]),
        OK
    );
    // SAFETY: a live instance.
    assert_eq!(unsafe { valve.fmu.fmi2ExitInitializationMode(valve.c) }, OK);
    let h = if ts > 0.0 { ts } else { 0.01 };
    assert_eq!(valve.sample(0.0, h, 55.0), OK);
    valve
}

type BadCall = fn(&Instance) -> fmi_sys::fmi2::fmi2Status;

#[test]
fn a_refused_hot_call_says_so_once_and_changes_nothing() {
    let fmu = load();
    let h = 0.01;
    let bad_calls: [(&str, &str, BadCall); 12] = [
        ("fmi2SetReal", "unknown value reference 99", |v| {
            v.set_reals(&[99], &[1.0])
        }),
        ("fmi2SetReal", "MV is an output", |v| {
            v.set_reals(&[MV], &[1.0])
        }),
        ("fmi2SetReal", "fs is a fixed parameter", |v| {
            v.set_reals(&[OP, FS], &[60.0, 1.0])
        }),
        ("fmi2SetReal", "vr or value is a NULL pointer", |v| {
            // SAFETY: NULL arrays, which the FMU must refuse.
            unsafe {
                v.fmu
                    .fmi2SetReal(v.c, std::ptr::null(), 1, std::ptr::null())
            }
        }),
        ("fmi2GetReal", "unknown value reference 42", |v| {
            let mut out = [0.0; 2];
            // SAFETY: two references, two values.
            unsafe {
                v.fmu
                    .fmi2GetReal(v.c, [MV, 42].as_ptr(), 2, out.as_mut_ptr())
            }
        }),
        ("fmi2GetReal", "vr or value is a NULL pointer", |v| {
            // SAFETY: NULL arrays, which the FMU must refuse.
            unsafe {
                v.fmu
                    .fmi2GetReal(v.c, std::ptr::null(), 1, std::ptr::null_mut())
            }
        }),
        ("fmi2DoStep", "communicationStepSize = 0", |v| {
            v.step(0.01, 0.0)
        }),
        ("fmi2DoStep", "communicationStepSize = NaN", |v| {
            v.step(0.01, f64::NAN)
        }),
        ("fmi2DoStep", "does not match the FMU's time", |v| {
            v.step(0.5, 0.01)
        }),
        ("fmi2DoStep", "communicationStepSize = inf", |v| {
            v.step(0.01, f64::INFINITY)
        }),
        ("fmi2DoStep", "OP = NaN at t = 0.01", |v| {
            v.sample(0.01, 0.01, f64::NAN)
        }),
        ("fmi2DoStep", "is not finite", |v| {
            // SAFETY: a live instance; OP is fine, the slope makes the sampled OP infinite.
            unsafe {
                v.fmu
                    .fmi2SetRealInputDerivatives(v.c, &OP, 1, &1, &f64::MAX);
            }
            v.step(0.01, 2.0)
        }),
    ];
    for ts in [0.0, h] {
        for (k, (function, fragment, call)) in bad_calls.iter().enumerate() {
            let name = format!("hot-{k}-{ts}");
            let valve = moving_valve(&fmu, &name, ts);
            let before = values(&valve);
            let logged_before = valve.messages().len();
            let status = call(&valve);
            if *fragment == "is not finite" && ts == 0.0 {
                // With Ts = 0 the slope is never used: the step is fine.
                assert_eq!(status, OK, "{function} with Ts = 0");
                continue;
            }
            assert_eq!(status, ERROR, "{function}: {fragment} (Ts = {ts})");
            let new: Vec<String> = valve.messages()[logged_before..].to_vec();
            assert_eq!(new.len(), 1, "one message, not two: {new:?}");
            assert!(
                new[0].starts_with(function) && new[0].contains(fragment),
                "{function} / {fragment}: {}",
                new[0]
            );
            // The NaN OP case sets OP (accepted: inputs are checked when sampled) before
            // the step refuses it; everything else must be exactly as it was, OP included.
            let op_set_before_the_step = *fragment == "OP = NaN at t = 0.01";
            let bits = |values: &[f64]| -> Vec<u64> {
                let skip = usize::from(op_set_before_the_step);
                values[skip..].iter().map(|v| v.to_bits()).collect()
            };
            assert_eq!(
                bits(&values(&valve)),
                bits(&before),
                "{function}: {fragment}: nothing changed"
            );
        }
    }
}
