//! The differential test of the two FMI versions (`tests/differential/script.rs`), driven by
//! libFuzzer's bytes: one FMI 2.0 and one FMI 3.0 Co-Simulation instance of the valve, in
//! process (`tests/differential/in_process.rs`), play the same script; every status and output
//! must agree (the first difference panics, which libFuzzer reports).
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../tests/differential/in_process.rs"]
mod in_process;
#[path = "../../tests/differential/script.rs"]
mod script;

fuzz_target!(|data: &[u8]| {
    let mut bytes = data.iter().copied();
    // Eight bytes a draw; zeros once the input is used up.
    let mut next = || u64::from_le_bytes(std::array::from_fn(|_| bytes.next().unwrap_or(0)));
    let (mut fmi2, mut fmi3) = in_process::instances();
    if let Err(difference) = script::play(&mut next, data.len() / 8, &mut fmi2, &mut fmi3) {
        panic!("{difference}");
    }
});
