#![deny(unsafe_code)]
//! StictionValve: a sticky control valve as an FMU for FMI 2.0 and FMI 3.0, Co-Simulation and
//! Model Exchange in one binary.
//!
//! - [`model`], [`batch`], [`closed_loop`]: the valve itself, from the `valve` crate (pure safe
//!   Rust, no FFI), re-exported.
//! - [`variables`]: the one table of FMU variables, from which everything else is derived.
//! - [`description`]: writes `modelDescription.xml` from that table.
//! - [`instance`], [`sampling`], [`state_machine`], [`saved_state`]: the co-simulation logic,
//!   still safe Rust.
//! - `fmi`: the thin C boundary, the only place with `unsafe`.

pub use valve::{batch, closed_loop, model};

pub mod description;
pub mod description3;
pub mod exported_functions;
#[allow(unsafe_code)]
mod fmi;
pub mod instance;
pub mod refusal;
pub mod sampling;
pub mod saved_state;
pub mod state_machine;
pub mod variables;
