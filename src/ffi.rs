//! The FMI 2.0 and FMI 3.0 C boundary: the only `unsafe` code. Every entry point checks its
//! pointers, then runs on the one guarded path ([`guard`]: the call checked against its
//! version's table of allowed states, panics caught, messages delivered) into the safe
//! [`crate::instance::Instance`]. [`fmi2`] and [`fmi3`] are siblings: only the signatures, the
//! names and the tables differ, and neither calls the other's exports.

mod calls;
mod fmi2;
mod fmi3;
mod fmu_states;
mod guard;
mod lifecycle;
mod logger;
mod step;
mod values;
