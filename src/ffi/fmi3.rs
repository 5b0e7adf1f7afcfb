//! The FMI 3.0 C boundary, on the same safe instance and the same generic layer (pointer
//! checks, guard, messages) as FMI 2.0: its own signatures, names and table.

pub(crate) mod calls;
mod co_simulation;
mod common;
mod model_exchange;
mod unsupported;
mod values;
