#![deny(unsafe_code)]
//! StictionValve: a sticky control valve as an FMU for FMI 2.0 and FMI 3.0, Co-Simulation and
//! Model Exchange in one binary. Three layers, each a folder (ARCHITECTURE.md walks through them):
//!
//! - [`model`], [`batch`], [`closed_loop`]: the valve itself, from the `valve` crate (pure safe
//!   Rust, no FFI), re-exported.
//! - [`interface`]: the one table of FMU variables, and the `modelDescription.xml` of each FMI
//!   version written from it.
//! - [`instance`]: one valve instance in safe Rust, for either interface and either FMI version:
//!   its state, the samples of a step or an event, its refusals, its saved state.
//! - `ffi`: the thin C boundary of FMI 2.0 and FMI 3.0, the only place with `unsafe`.

pub use valve::{batch, closed_loop, model};

#[allow(unsafe_code)]
mod ffi;
pub mod instance;
pub mod interface;
