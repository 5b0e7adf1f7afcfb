//! The FMI 2.0 C boundary: the common and Co-Simulation functions, and Model Exchange.

mod co_simulation;
pub(crate) mod common;
pub(crate) mod model_exchange;
