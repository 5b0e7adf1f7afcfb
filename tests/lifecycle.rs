//! Thousands of instances created, used and freed, each with saved and serialised FMU states,
//! and one instance per thread stepped concurrently. Run normally it checks behaviour; run by
//! `scripts/leak-check.sh` under valgrind memcheck it shows that nothing leaks.

mod common;

use std::ptr;

use common::*;
use fmi_sys::fmi2::fmi2FMUstate;

/// Instances in the loop; the leak check shortens it (valgrind is ~50x slower).
fn instances() -> usize {
    std::env::var("LIFECYCLE_INSTANCES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(10_000)
}

#[test]
fn thousands_of_instances_are_created_used_and_freed() {
    let fmu = load();
    for k in 0..instances() {
        let valve = Instance::running(&fmu, "lifecycle", 2.0, 1.0, 1 + (k % 5) as i32, 50.0);
        assert_eq!(valve.sample(0.0, 0.01, 53.0), OK);
        let mut state: fmi2FMUstate = ptr::null_mut();
        let mut size = 0;
        // SAFETY: a live instance; the state is freed below, the buffer has the size asked for.
        unsafe {
            assert_eq!(fmu.fmi2GetFMUstate(valve.c, &mut state), OK);
            assert_eq!(
                fmu.fmi2SerializedFMUstateSize(valve.c, state, &mut size),
                OK
            );
            let mut bytes = vec![0; size];
            assert_eq!(
                fmu.fmi2SerializeFMUstate(valve.c, state, bytes.as_mut_ptr(), size),
                OK
            );
            let mut copy: fmi2FMUstate = ptr::null_mut();
            assert_eq!(
                fmu.fmi2DeSerializeFMUstate(valve.c, bytes.as_ptr(), size, &mut copy),
                OK
            );
            assert_eq!(fmu.fmi2FreeFMUstate(valve.c, &mut copy), OK);
            assert_eq!(fmu.fmi2FreeFMUstate(valve.c, &mut state), OK);
            assert_eq!(fmu.fmi2Terminate(valve.c), OK);
        }
        // Every model breaks away from rest when the 3 % step exceeds fs = 2: MV = 53 - fd.
        assert_eq!(valve.mv(), 52.0);
    }
}

#[test]
fn instances_step_concurrently_one_per_thread() {
    let fmu = load();
    std::thread::scope(|scope| {
        for thread in 0..16 {
            let fmu = &fmu;
            scope.spawn(move || {
                let valve = Instance::running(fmu, &format!("thread-{thread}"), 4.0, 3.0, 1, 50.0);
                for n in 0..2_000 {
                    let op = 50.0 + 20.0 * ((n as f64) / 50.0).sin();
                    assert_eq!(valve.sample(n as f64 * 0.01, 0.01, op), OK);
                }
                let mv = valve.mv();
                assert!((30.0..=70.0).contains(&mv), "MV = {mv}");
            });
        }
    });
}
