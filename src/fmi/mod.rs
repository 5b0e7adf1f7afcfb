//! The FMI 2.0 and FMI 3.0 C boundary: the only `unsafe` code. Every entry checks its pointers and the call
//! sequence (through the safe [`crate::instance::Instance`]), catches panics and answers with an
//! fmi2Status and a log message.

mod component;
mod exports;
mod fmi3;
mod logger;
mod model_exchange;
mod names;
mod states;
mod values;
