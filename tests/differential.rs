//! The differential test of the two FMI versions (`tests/differential/script.rs`): random
//! scripts of calls on an FMI 2.0 and an FMI 3.0 Co-Simulation instance of the valve, in process
//! (`tests/differential/in_process.rs`), every status and output compared after every call.
//! The cargo fuzz target `differential` plays the same scripts from libFuzzer's bytes.

mod common;

#[path = "differential/in_process.rs"]
mod in_process;
#[path = "differential/script.rs"]
mod script;

use common::rng::Rng;

#[test]
fn fmi2_and_fmi3_answer_every_script_alike() {
    let mut steps = 0;
    for seed in 1..=200u64 {
        let (mut fmi2, mut fmi3) = in_process::instances();
        let mut rng = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
        match script::play(&mut || rng.next(), 400, &mut fmi2, &mut fmi3) {
            Ok(n) => steps += n,
            Err(difference) => panic!("seed {seed}: {difference}"),
        }
    }
    // The scripts reach the running valve, not only refusals before it.
    assert!(steps > 2_000, "only {steps} steps taken");
}
