//! Arbitrary bytes into the FMU-state deserialiser: it must refuse or accept without panicking,
//! and whatever it accepts must be exactly the bytes its own serialiser writes for that state.
#![no_main]

use libfuzzer_sys::fuzz_target;
use stiction_valve::saved_state::{from_bytes, to_bytes};

fuzz_target!(|data: &[u8]| {
    if let Ok(slave) = from_bytes(data) {
        assert_eq!(to_bytes(&slave), data, "accepted bytes are canonical");
    }
});
