//! One valve instance in safe Rust, for either interface and either FMI version. An
//! [`Instance`] is its [`State`] (exactly what an FMU state saves, restores and serialises)
//! and the caches that restoring and serialising cannot carry by mistake. The FMI layer checks
//! the call sequence against its version's table before any method here runs; the methods
//! refuse bad arguments, naming the variable and the reason, and the FMI layer adds the
//! function's name.
//!
//! - `lifecycle.rs`: the experiment, initialisation, terminate and reset;
//! - `values.rs`: get and set through the variable table;
//! - `step.rs`: the samples of a Co-Simulation step; `model_exchange.rs`: those of a time
//!   event; `sampling.rs`: which sample instants a step or an event holds;
//! - `refusal.rs`: why a call was refused; `saved_state.rs`: the bytes of a serialised state;
//!   `modes.rs`: the interface and the modes, which neither FMI version owns.

use crate::instance::modes::{Interface, Mode};
use crate::instance::refusal::{CallResult, Refusal};
use crate::instance::sampling::SampleCache;
use crate::interface::variables::{DEFAULT_FD, DEFAULT_FS, DEFAULT_MODEL, DEFAULT_OP, DEFAULT_TS};

mod lifecycle;
mod model_exchange;
pub mod modes;
pub mod refusal;
pub mod sampling;
pub mod saved_state;
mod step;
mod stop_time;
#[cfg(test)]
mod tests;
mod values;

pub use model_exchange::EventInfo;
pub use step::{InitialisedValve, StepEvent};
use stop_time::StopTime;

/// Everything an FMU state holds, and nothing else: a saved state is a clone, compared whole.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    mode: Mode,
    interface: Interface,
    fs: f64,
    fd: f64,
    model: i32,
    op: f64,
    /// dOP/dt as the master gave it (input derivatives), for the next step only.
    op_slope: f64,
    ts: f64,
    time: f64,
    stop_time: StopTime,
    running: Option<InitialisedValve>,
    /// Model Exchange: the sample instants up to this time have been taken.
    sampled_until: f64,
}

/// The state and its caches. Not comparable: two instances in the same state are equal
/// whatever their caches hold, so compare [`Instance::snapshot`]s.
#[derive(Clone, Debug)]
pub struct Instance {
    state: State,
    /// Where the next step's samples start: made afresh after a restore.
    samples: SampleCache,
}

impl Default for Instance {
    fn default() -> Self {
        Self::new()
    }
}

/// Relative tolerance for matching the master's communication point to the FMU's time.
const TIME_TOLERANCE: f64 = 1e-9;

fn time_tolerance(t: f64) -> f64 {
    TIME_TOLERANCE * t.abs().max(1.0)
}

impl Instance {
    pub fn new() -> Self {
        Self::for_interface(Interface::CoSimulation)
    }

    pub fn for_interface(interface: Interface) -> Self {
        Self {
            state: State {
                mode: Mode::Instantiated,
                interface,
                fs: DEFAULT_FS,
                fd: DEFAULT_FD,
                model: DEFAULT_MODEL,
                op: DEFAULT_OP,
                op_slope: 0.0,
                ts: DEFAULT_TS,
                time: 0.0,
                stop_time: StopTime::new(None),
                running: None,
                sampled_until: 0.0,
            },
            samples: SampleCache::default(),
        }
    }

    pub fn interface(&self) -> Interface {
        self.state.interface
    }

    pub fn mode(&self) -> Mode {
        self.state.mode
    }

    /// The sample period Ts in seconds (0: one sample per step).
    pub fn ts(&self) -> f64 {
        self.state.ts
    }

    pub fn time(&self) -> f64 {
        self.state.time
    }

    pub fn running(&self) -> Option<&InitialisedValve> {
        self.state.running.as_ref()
    }

    /// Marks the instance as unusable after an internal failure.
    pub fn set_fatal(&mut self) {
        self.state.mode = Mode::Fatal;
    }

    /// After a refused call: everything else is kept as it was, for diagnosis and for a
    /// restored FMU state or a reset to go on from.
    pub fn set_error(&mut self) {
        if self.state.mode != Mode::Fatal {
            self.state.mode = Mode::Error;
        }
    }

    /// Everything an FMU state must hold.
    pub fn snapshot(&self) -> State {
        self.state.clone()
    }

    /// Puts a saved state back, its mode with it, and starts the caches afresh. A state of the
    /// other interface is refused: its modes mean nothing here.
    pub fn restore(&mut self, saved: &State) -> CallResult<()> {
        if saved.interface != self.state.interface {
            return Err(Refusal::StateOfOtherInterface {
                saved: saved.interface,
                instance: self.state.interface,
            });
        }
        *self = Self {
            state: saved.clone(),
            samples: SampleCache::default(),
        };
        Ok(())
    }
}
