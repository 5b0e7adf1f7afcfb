//! The sample period Ts through the safe instance API: with Ts > 0 MV at the sample instants does
//! not depend on the master's communication steps, OP held or extrapolated with its derivative,
//! and a long step with OP held is counted, not walked.

use stiction_valve::instance::{Instance, StepEvent};
use stiction_valve::interface::variables::vr;

const TS: f64 = 0.01;

/// The revised model, fs = 3, fd = 1, at rest at `op`.
fn valve(ts: f64, op: f64) -> Instance {
    valve_of(1, 3.0, 1.0, ts, op)
}

fn valve_of(model: i32, fs: f64, fd: f64, ts: f64, op: f64) -> Instance {
    let mut instance = Instance::new();
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance
        .set_reals(&[vr::FS, vr::FD, vr::TS, vr::OP], &[fs, fd, ts, op])
        .unwrap();
    instance.set_integers(&[vr::MODEL], &[model]).unwrap();
    instance.exit_initialization_mode().unwrap();
    instance
}

fn mv(instance: &Instance) -> f64 {
    let mut out = [0.0];
    instance.get_reals(&[vr::MV], &mut out).unwrap();
    out[0]
}

/// A staircase that changes at multiples of 0.05 s, as every master below can describe exactly.
fn staircase(t: f64) -> f64 {
    let level = ((t + 1e-9) / 0.05).floor();
    50.0 + 4.0 * (level * 0.7).sin() * (1.0 + level / 10.0)
}

/// Runs the staircase to 2 s with the given step sizes (cycled) and records MV at every 0.05 s.
fn run_staircase(steps: &[f64]) -> Vec<f64> {
    let mut instance = valve(TS, staircase(0.0));
    let mut t = 0.0;
    let mut recorded = Vec::new();
    let mut next_record = 0.05;
    for &h in steps.iter().cycle() {
        if t >= 2.0 - 1e-9 {
            break;
        }
        instance.set_reals(&[vr::OP], &[staircase(t)]).unwrap();
        instance.do_step(t, h, |_| {}).unwrap();
        t += h;
        if (t - next_record).abs() < 1e-9 {
            recorded.push(mv(&instance));
            next_record += 0.05;
        }
    }
    recorded
}

#[test]
fn held_op_gives_the_same_mv_whatever_the_masters_step() {
    let reference = run_staircase(&[0.01]);
    assert_eq!(reference.len(), 40);
    assert!(
        reference.iter().any(|&x| x != reference[0]),
        "the valve moves"
    );
    for steps in [&[0.001][..], &[0.05], &[0.025, 0.005, 0.01, 0.01]] {
        assert_eq!(run_staircase(steps), reference, "steps {steps:?}");
    }
}

/// OP = 10 + 30 t, given as its value and derivative at each communication point.
fn run_ramp(h: f64, until: f64) -> f64 {
    let mut instance = valve(TS, 10.0);
    let mut t = 0.0;
    while t < until - 1e-9 {
        instance.set_reals(&[vr::OP], &[10.0 + 30.0 * t]).unwrap();
        instance
            .set_input_derivatives(&[vr::OP], &[1], &[30.0])
            .unwrap();
        instance.do_step(t, h, |_| {}).unwrap();
        t += h;
    }
    mv(&instance)
}

#[test]
fn a_ramp_given_with_its_derivative_gives_the_same_mv_whatever_the_step() {
    // Breaks away after fs = 3 (0.1 s), then follows fd = 1 behind: MV(t) = 10 + 30 t - 1.
    for until in [0.5, 1.0] {
        let expected = 10.0 + 30.0 * until - 1.0;
        for h in [0.001, 0.01, 0.1, 0.5] {
            let got = run_ramp(h, until);
            assert!(
                (got - expected).abs() < 1e-9,
                "h = {h}: {got} != {expected}"
            );
        }
    }
}

#[test]
fn without_the_derivative_op_is_held_over_the_step() {
    let mut instance = valve(TS, 10.0);
    instance.set_reals(&[vr::OP], &[20.0]).unwrap();
    instance
        .set_input_derivatives(&[vr::OP], &[1], &[100.0])
        .unwrap();
    instance.do_step(0.0, 0.1, |_| {}).unwrap();
    // Extrapolated to 20 + 100 * 0.1 = 30 at the last instant.
    assert!((mv(&instance) - 29.0).abs() < 1e-9);
    // The derivative served one step; the next holds OP at 30 and the valve sticks there.
    instance.set_reals(&[vr::OP], &[30.0]).unwrap();
    instance.do_step(0.1, 0.1, |_| {}).unwrap();
    assert!((mv(&instance) - 29.0).abs() < 1e-9);
}

#[test]
fn a_step_shorter_than_ts_takes_no_sample() {
    let mut instance = valve(TS, 10.0);
    instance.set_reals(&[vr::OP], &[20.0]).unwrap();
    instance.do_step(0.0, 0.004, |_| {}).unwrap();
    assert_eq!(mv(&instance), 10.0, "no instant in (0, 0.004]");
    instance.do_step(0.004, 0.004, |_| {}).unwrap();
    assert_eq!(mv(&instance), 10.0);
    instance.do_step(0.008, 0.004, |_| {}).unwrap();
    assert_eq!(mv(&instance), 19.0, "the instant 0.01 is in (0.008, 0.012]");
}

#[test]
fn an_hour_with_op_held_skips_the_fixed_point() {
    let mut instance = valve(TS, 10.0);
    instance.set_reals(&[vr::OP], &[20.0]).unwrap();
    let mut events = Vec::new();
    instance.do_step(0.0, 3600.0, |e| events.push(e)).unwrap();
    assert_eq!(mv(&instance), 19.0);
    let skipped: Vec<_> = events
        .iter()
        .filter_map(|e| match e {
            StepEvent::FixedPoint { skipped, .. } => Some(*skipped),
            _ => None,
        })
        .collect();
    // Sample 1 breaks away, sample 2 sticks, sample 3 changes nothing: the rest are skipped.
    assert_eq!(skipped, vec![360_000 - 3]);
    assert!((instance.time() - 3600.0).abs() < 1e-9);
}

#[test]
fn ts_zero_keeps_one_sample_per_step() {
    let mut instance = valve(0.0, 10.0);
    instance.set_reals(&[vr::OP], &[20.0]).unwrap();
    instance.do_step(0.0, 3600.0, |_| {}).unwrap();
    assert_eq!(mv(&instance), 19.0);
    instance.do_step(3600.0, 0.001, |_| {}).unwrap();
    assert_eq!(mv(&instance), 19.0, "OP held: stuck");
}

#[test]
fn bad_derivatives_and_periods_are_refused() {
    let mut instance = valve(TS, 10.0);
    assert!(
        instance
            .set_input_derivatives(&[vr::FS], &[1], &[1.0])
            .is_err()
    );
    assert!(
        instance
            .set_input_derivatives(&[vr::OP], &[2], &[1.0])
            .is_err()
    );
    assert!(
        instance
            .set_input_derivatives(&[vr::OP], &[1], &[f64::NAN])
            .is_err()
    );
    assert!(
        instance.set_reals(&[vr::TS], &[0.1]).is_err(),
        "fixed after init"
    );
    let mut fresh = Instance::new();
    for bad in [-0.01, f64::NAN, f64::INFINITY] {
        assert!(fresh.set_reals(&[vr::TS], &[bad]).is_err(), "Ts = {bad}");
    }
}

#[test]
fn every_model_reaches_a_fixed_point_within_three_held_samples() {
    // The skip for a held OP relies on it: a long step must not walk its samples.
    for model in 1..=5 {
        for (fs, fd) in [(3.0, 1.0), (3.0, 3.0), (3.0, -2.0), (0.0, 0.0)] {
            for ops in [[10.0, 20.0, 20.5], [10.0, 4.0, 9.0], [10.0, 120.0, -5.0]] {
                let mut instance = valve_of(model, fs, fd, TS, ops[0]);
                let mut t = 0.0;
                for &op in &ops[1..] {
                    instance.set_reals(&[vr::OP], &[op]).unwrap();
                    instance.do_step(t, TS, |_| {}).unwrap();
                    t += TS;
                }
                let mut skipped = None;
                instance
                    .do_step(t, 1000.0, |e| {
                        if let StepEvent::FixedPoint { time, skipped: n } = e {
                            skipped = Some((time, n));
                        }
                    })
                    .unwrap();
                let (time, n) = skipped.expect("a fixed point");
                assert!(
                    time <= t + 3.0 * TS + 1e-9,
                    "model {model}, fs {fs}, fd {fd}, OP {ops:?}: fixed point only at {time}"
                );
                assert_eq!(n as f64, ((t + 1000.0 - time) / TS).round());
            }
        }
    }
}
