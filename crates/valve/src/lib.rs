#![forbid(unsafe_code)]
//! The sticky valve, apart from any FMI: what the FMU crate and the Python package share.
//!
//! - [`model`]: the five published stiction models, one file each behind `StictionModel`.
//! - [`batch`]: a whole OP record through one model (`stictionvalve.simulate`).
//! - [`closed_loop`]: a PI loop around the valve (the sweep's native engine).

pub mod batch;
pub mod closed_loop;
pub mod model;
