//! The instance's own tests: every variable of the table stored and read, bad calls refused
//! without a change.

use super::*;
use crate::interface::variables::{self, Causality, VarType, vr};

#[test]
fn every_variable_of_the_table_is_read_and_every_settable_one_stored() {
    let mut instance = initialised(40.0);
    for var in variables::VARIABLES {
        let readable = match var.var_type {
            VarType::Real => instance.real(var.vr).is_some(),
            VarType::Integer => instance.integer(var.vr).is_some(),
            VarType::Boolean => instance.boolean(var.vr).is_some(),
        };
        assert!(readable, "{} has no getter", var.name);
        if var.causality != Causality::Output {
            let stored = match var.var_type {
                VarType::Real => instance.real_slot(var.vr).is_some(),
                VarType::Integer => instance.integer_slot(var.vr).is_some(),
                VarType::Boolean => false,
            };
            assert!(stored, "{} can be set but has no storage", var.name);
        }
    }
}

#[test]
fn the_real_inputs_take_any_value_whenever_a_set_is_allowed() {
    // A step refuses a non-finite OP; the set itself does not.
    for vr in 0..=variables::VARIABLES.len() as u32 + 2 {
        let input =
            variables::find(vr, VarType::Real).is_some_and(|var| var.causality == Causality::Input);
        if input {
            let mut instance = initialised(40.0);
            for value in [0.0, -5.0, 1e300, f64::NAN, f64::INFINITY] {
                assert!(
                    instance.set_reals(&[vr], &[value]).is_ok(),
                    "vr {vr} = {value}"
                );
            }
        }
    }
}

#[test]
fn parameter_ranges_come_from_the_table() {
    let mut instance = Instance::new();
    let err = instance
        .set_reals(&[vr::TS], &[-0.5])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("Ts = -0.5 is invalid") && err.contains(">= 0"),
        "{err}"
    );
    let err = instance
        .set_integers(&[vr::MODEL], &[6])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains(">= 1 and <= 5") && err.contains("5 choudhury"),
        "{err}"
    );
    assert!(instance.set_integers(&[vr::MODEL], &[5]).is_ok());
    assert!(
        instance.set_reals(&[vr::FD], &[f64::NAN]).is_err(),
        "finite parameters"
    );
    assert!(
        instance.set_reals(&[vr::OP], &[f64::NAN]).is_ok(),
        "inputs: refused at the sample"
    );
}

fn initialised(op: f64) -> Instance {
    let mut instance = Instance::new();
    instance.setup_experiment(0.0, None).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.set_reals(&[vr::OP], &[op]).unwrap();
    instance.exit_initialization_mode().unwrap();
    instance
}

fn mv(instance: &Instance) -> f64 {
    let mut out = [0.0];
    instance.get_reals(&[vr::MV], &mut out).unwrap();
    out[0]
}

#[test]
fn rests_at_initial_op_and_samples_op_of_t() {
    let mut instance = initialised(120.0);
    assert_eq!(mv(&instance), 100.0);
    instance.set_reals(&[vr::OP], &[50.0]).unwrap();
    instance.do_step(0.0, 0.01, |_| {}).unwrap();
    // 100 -> 50 is a pent-up 50 > fs = 32.22: slips to 50 + fd.
    assert!((mv(&instance) - (50.0 + DEFAULT_FD)).abs() < 1e-12);
    assert!((instance.time() - 0.01).abs() < 1e-15);
}

#[test]
fn bad_calls_are_refused_and_change_nothing() {
    let mut instance = initialised(10.0);
    let before = instance.clone();
    assert!(
        instance.set_reals(&[vr::FS], &[1.0]).is_err(),
        "fixed after init"
    );
    assert!(instance.set_reals(&[vr::MV], &[1.0]).is_err(), "output");
    assert!(instance.set_reals(&[99], &[1.0]).is_err(), "unknown");
    assert!(
        instance.set_reals(&[vr::OP, vr::FS], &[5.0, 1.0]).is_err(),
        "all or nothing"
    );
    assert!(instance.do_step(0.0, 0.0, |_| {}).is_err());
    assert!(instance.do_step(0.0, f64::NAN, |_| {}).is_err());
    assert!(instance.do_step(1.0, 0.01, |_| {}).is_err(), "wrong time");
    assert_eq!(instance.snapshot(), before.snapshot());
    instance.set_reals(&[vr::OP], &[f64::NAN]).unwrap();
    // NaN != NaN, so compare the printed state.
    let with_nan = format!("{:?}", instance.snapshot());
    let message = instance.do_step(0.0, 0.01, |_| {}).unwrap_err().to_string();
    assert!(message.contains("OP = NaN"), "{message}");
    assert_eq!(format!("{:?}", instance.snapshot()), with_nan);
}

#[test]
fn parameters_are_checked() {
    let mut instance = Instance::new();
    assert!(instance.set_reals(&[vr::FS], &[-1.0]).is_err());
    assert!(instance.set_reals(&[vr::FD], &[f64::INFINITY]).is_err());
    assert!(instance.set_integers(&[vr::MODEL], &[6]).is_err());
    instance.set_reals(&[vr::FS, vr::FD], &[1.0, 2.0]).unwrap();
    instance.enter_initialization_mode().unwrap();
    let message = instance.exit_initialization_mode().unwrap_err().to_string();
    assert!(message.contains("exceeds fs"), "{message}");
    assert_eq!(instance.mode(), Mode::InitializationMode);
    instance.set_reals(&[vr::FD], &[0.5]).unwrap();
    instance.exit_initialization_mode().unwrap();
}

#[test]
fn stop_time_is_enforced() {
    let mut instance = Instance::new();
    instance.setup_experiment(0.0, Some(0.02)).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance.do_step(0.0, 0.01, |_| {}).unwrap();
    instance.do_step(0.01, 0.01, |_| {}).unwrap();
    assert!(instance.do_step(0.02, 0.01, |_| {}).is_err());
}
