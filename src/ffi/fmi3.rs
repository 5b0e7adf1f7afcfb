//! The FMI 3.0 C boundary, on the same safe core and the same generic layer (instance checks,
//! call sequence, panic guard, messages) as FMI 2.0: only the signatures and names differ.

mod co_simulation;
mod common;
mod model_exchange;
mod unsupported;
mod values;
