//! The FMI 2.0 C boundary: the common functions, Co-Simulation and Model Exchange, with its
//! own table of allowed calls.

pub(crate) mod calls;
mod co_simulation;
mod common;
mod model_exchange;
