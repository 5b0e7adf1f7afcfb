//! Arbitrary bytes into the FMU-state deserialiser, raw or (first byte odd) framed with a valid
//! header and check so that the fuzzer reaches the fields behind them. It must refuse or accept
//! without panicking, and whatever it accepts must be exactly the bytes its own serialiser
//! writes for that state.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stiction_valve::instance::saved_state::{frame, from_bytes, to_bytes};

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let bytes = if mode % 2 == 1 {
        frame(rest)
    } else {
        rest.to_vec()
    };
    if let Ok(slave) = from_bytes(&bytes) {
        assert_eq!(to_bytes(&slave), bytes, "accepted bytes are canonical");
    }
});
