//! Model Exchange through the C API (SPEC sections 4 and 6): the event loop, the ME call
//! sequence, bad input at an event, and FMU states saved, serialised and restored in ME.

mod common;

use std::ptr;

use common::*;
use fmi_sys::fmi2::fmi2FMUstate;

/// Enters Continuous-Time Mode after the initial event iteration; the first event is at Ts.
fn started(valve: &Instance) {
    assert_eq!(valve.new_discrete_states(), Ok(0.01));
    // SAFETY: a live instance in Event Mode.
    assert_eq!(
        unsafe { valve.fmu.fmi2EnterContinuousTimeMode(valve.c) },
        OK
    );
}

#[test]
fn the_valve_samples_at_each_time_event_and_only_there() {
    let fmu = load();
    let valve = Instance::model_exchange(&fmu, "me-events", 4.0, 3.0, 1, 50.0);
    assert_eq!(valve.mv(), 50.0, "at rest at the initial OP");
    started(&valve);
    // Between events OP may change; MV does not.
    assert_eq!(valve.set_reals(&[OP], &[55.0]), OK);
    // SAFETY: a live instance in Continuous-Time Mode.
    unsafe {
        assert_eq!(fmu.fmi2SetTime(valve.c, 0.005), OK);
        let (mut enter, mut terminate) = (1, 1);
        assert_eq!(
            fmu.fmi2CompletedIntegratorStep(valve.c, 1, &mut enter, &mut terminate),
            OK
        );
        assert_eq!((enter, terminate), (0, 0));
    }
    assert_eq!(valve.mv(), 50.0);
    // At the event, 55 - 50 > fs breaks away to 55 - fd.
    assert_eq!(valve.event(0.01, 55.0), Ok(0.02));
    assert_eq!(valve.mv(), 52.0);
    assert_eq!(valve.get_bool(STUCK), Ok(false));
    assert_eq!(valve.event(0.02, 55.0), Ok(0.03));
    assert_eq!(valve.mv(), 52.0);
    assert_eq!(valve.get_bool(STUCK), Ok(true));
}

#[test]
fn a_nan_op_at_an_event_fails_and_keeps_the_valve() {
    let fmu = load();
    let valve = Instance::model_exchange(&fmu, "me-nan", 4.0, 3.0, 1, 50.0);
    started(&valve);
    assert_eq!(valve.event(0.01, 55.0), Ok(0.02));
    let mut saved: fmi2FMUstate = ptr::null_mut();
    // SAFETY: a live instance and a NULL slot.
    assert_eq!(unsafe { fmu.fmi2GetFMUstate(valve.c, &mut saved) }, OK);
    assert_eq!(valve.event(0.02, f64::NAN), Err(ERROR));
    assert!(
        valve.logged("fmi2NewDiscreteStates: OP = NaN"),
        "{:?}",
        valve.messages()
    );
    assert_eq!(valve.mv(), 52.0, "the valve state is unchanged");
    // Recovery as FMI 2.0 prescribes: back to the saved state, then on.
    // SAFETY: a state of this instance.
    unsafe {
        assert_eq!(fmu.fmi2SetFMUstate(valve.c, saved), OK);
        assert_eq!(fmu.fmi2FreeFMUstate(valve.c, &mut saved), OK);
    }
    assert_eq!(valve.event(0.02, 60.0), Ok(0.03));
    assert_eq!(valve.mv(), 57.0);
}

#[test]
fn model_exchange_refuses_what_does_not_belong() {
    let fmu = load();
    let valve = Instance::model_exchange(&fmu, "me-refusals", 4.0, 3.0, 1, 50.0);
    // A fixed parameter in Event Mode, after initialisation.
    assert_eq!(valve.set_reals(&[FS], &[5.0]), ERROR);
    assert!(valve.logged("fs is a fixed parameter"));
    // SAFETY: a live instance; each refusal is followed by fmi2Reset and a fresh start.
    unsafe {
        assert_eq!(fmu.fmi2Reset(valve.c), OK);
    }
    let valve = Instance::model_exchange(&fmu, "me-refusals-2", 4.0, 3.0, 1, 50.0);
    started(&valve);
    assert_eq!(valve.event(0.01, 55.0), Ok(0.02));
    // Time may not go back before the last event, nor be NaN.
    assert_eq!(valve.event(0.005, 55.0), Err(ERROR));
    assert!(valve.logged("not before the last event"));
    let valve = Instance::model_exchange(&fmu, "me-refusals-3", 4.0, 3.0, 1, 50.0);
    started(&valve);
    let mut x = [0.0];
    // SAFETY: a live instance and a one-element buffer.
    unsafe {
        assert_eq!(fmu.fmi2GetDerivatives(valve.c, x.as_mut_ptr(), 0), OK);
        assert_eq!(fmu.fmi2GetDerivatives(valve.c, x.as_mut_ptr(), 1), ERROR);
    }
    assert!(valve.logged("no continuous states"));
    // Co-Simulation's calls are refused by name.
    let valve = Instance::model_exchange(&fmu, "me-refusals-4", 4.0, 3.0, 1, 50.0);
    assert_eq!(valve.step(0.0, 0.01), ERROR);
    assert!(valve.logged("fmi2DoStep: a Co-Simulation function"));
    // And a Co-Simulation instance refuses Model Exchange's.
    let cs = Instance::running(&fmu, "cs-refuses-me", 4.0, 3.0, 1, 50.0);
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmu.fmi2SetTime(cs.c, 0.01) }, ERROR);
    assert!(cs.logged("fmi2SetTime: a Model Exchange function"));
}

#[test]
fn zero_sample_period_is_refused_at_initialisation() {
    let fmu = load();
    let valve = Instance::try_new(&fmu, "me-ts0", 0, &guid(), false).expect("instantiates");
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmu.fmi2SetupExperiment(valve.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmu.fmi2EnterInitializationMode(valve.c), OK);
        assert_eq!(valve.set_reals(&[TS], &[0.0]), OK);
        assert_eq!(fmu.fmi2ExitInitializationMode(valve.c), ERROR);
    }
    assert!(valve.logged("set Ts > 0"), "{:?}", valve.messages());
}

fn run_events(valve: &Instance, from: usize, ops: &[f64]) -> Vec<f64> {
    ops.iter()
        .enumerate()
        .map(|(k, &op)| {
            let t = (from + k + 1) as f64 * 0.01;
            valve.event(t, op).expect("event");
            valve.mv()
        })
        .collect()
}

#[test]
fn states_replay_in_model_exchange_and_stay_with_their_interface() {
    let fmu = load();
    let ops: Vec<f64> = (0..300)
        .map(|k| 50.0 + 30.0 * (k as f64 / 25.0).sin())
        .collect();
    for model in 1..=5 {
        let valve =
            Instance::model_exchange(&fmu, &format!("me-state-{model}"), 4.0, 3.0, model, 50.0);
        started(&valve);
        run_events(&valve, 0, &ops[..100]);
        let mut state: fmi2FMUstate = ptr::null_mut();
        // SAFETY: a live instance and a NULL slot.
        assert_eq!(unsafe { fmu.fmi2GetFMUstate(valve.c, &mut state) }, OK);
        let first = run_events(&valve, 100, &ops[100..]);
        // SAFETY: a state of this instance.
        assert_eq!(unsafe { fmu.fmi2SetFMUstate(valve.c, state) }, OK);
        assert_eq!(
            run_events(&valve, 100, &ops[100..]),
            first,
            "model {model}: replay"
        );
        // Serialised, into a fresh ME instance: the same again.
        let mut size = 0usize;
        // SAFETY: a state of this instance and a size slot; then a buffer of that size.
        let bytes = unsafe {
            assert_eq!(
                fmu.fmi2SerializedFMUstateSize(valve.c, state, &mut size),
                OK
            );
            let mut bytes = vec![0 as std::ffi::c_char; size];
            assert_eq!(
                fmu.fmi2SerializeFMUstate(valve.c, state, bytes.as_mut_ptr(), size),
                OK
            );
            bytes
        };
        let other = Instance::model_exchange(&fmu, &format!("me-copy-{model}"), 1.0, 0.5, 2, 0.0);
        let mut copy: fmi2FMUstate = ptr::null_mut();
        // SAFETY: the serialised bytes.
        unsafe {
            assert_eq!(
                fmu.fmi2DeSerializeFMUstate(other.c, bytes.as_ptr(), size, &mut copy),
                OK
            );
            assert_eq!(fmu.fmi2SetFMUstate(other.c, copy), OK);
        }
        assert_eq!(
            run_events(&other, 100, &ops[100..]),
            first,
            "model {model}: copy"
        );
        // A Co-Simulation instance refuses the Model Exchange state.
        let cs = Instance::running(
            &fmu,
            &format!("cs-refuses-me-state-{model}"),
            4.0,
            3.0,
            1,
            50.0,
        );
        let mut foreign: fmi2FMUstate = ptr::null_mut();
        // SAFETY: the serialised bytes, then the state made from them.
        unsafe {
            assert_eq!(
                fmu.fmi2DeSerializeFMUstate(cs.c, bytes.as_ptr(), size, &mut foreign),
                OK
            );
            assert_eq!(fmu.fmi2SetFMUstate(cs.c, foreign), ERROR);
        }
        assert!(
            cs.logged("saved by a Model Exchange instance"),
            "{:?}",
            cs.messages()
        );
        // SAFETY: states of their instances, freed once.
        unsafe {
            assert_eq!(fmu.fmi2FreeFMUstate(valve.c, &mut state), OK);
            assert_eq!(fmu.fmi2FreeFMUstate(other.c, &mut copy), OK);
            assert_eq!(fmu.fmi2Reset(cs.c), OK);
            assert_eq!(fmu.fmi2FreeFMUstate(cs.c, &mut foreign), OK);
        }
    }
}
