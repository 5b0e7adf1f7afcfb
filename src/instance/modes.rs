//! The instance's interface and its modes, which neither FMI version owns: each version's
//! table of allowed calls names them its own way (`src/ffi/fmi2/calls.rs`, `src/ffi/fmi3/calls.rs`).

use std::fmt;

/// The two FMI interfaces an instance can be made for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    pub const fn code(self) -> u8 {
        match self {
            Self::CoSimulation => 0,
            Self::ModelExchange => 1,
        }
    }

    pub fn from_code(code: u8) -> Option<Self> {
        [Self::CoSimulation, Self::ModelExchange]
            .into_iter()
            .find(|i| i.code() == code)
    }
}

impl fmt::Display for Interface {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::CoSimulation => "Co-Simulation",
            Self::ModelExchange => "Model Exchange",
        })
    }
}

/// Where an instance stands in its life: FMI 2.0's states and FMI 3.0's under one name each
/// (FMI 3.0's Step Mode is FMI 2.0's stepComplete).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Instantiated,
    InitializationMode,
    /// Co-Simulation: between steps.
    StepComplete,
    /// Model Exchange: time stands still; the valve samples at a time event.
    EventMode,
    /// Model Exchange: the master integrates (this FMU has no continuous states).
    ContinuousTimeMode,
    Terminated,
    /// A call was refused with an error: the simulation cannot go on until an earlier FMU
    /// state is restored or the instance is reset; outputs stay
    /// readable for diagnosis.
    Error,
    /// A panic was caught inside the FMU: only freeing the instance is allowed.
    Fatal,
}

impl Mode {
    pub const ALL: [Mode; 8] = [
        Mode::Instantiated,
        Mode::InitializationMode,
        Mode::StepComplete,
        Mode::EventMode,
        Mode::ContinuousTimeMode,
        Mode::Terminated,
        Mode::Error,
        Mode::Fatal,
    ];

    pub const fn code(self) -> u8 {
        match self {
            Self::Instantiated => 0,
            Self::InitializationMode => 1,
            Self::StepComplete => 2,
            Self::Terminated => 3,
            Self::Fatal => 4,
            Self::Error => 5,
            Self::EventMode => 6,
            Self::ContinuousTimeMode => 7,
        }
    }

    pub fn from_code(code: u8) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.code() == code)
    }

    /// The mode's name, which is FMI 2.0's name of the state (FMI 3.0's table renames one).
    pub const fn name(self) -> &'static str {
        match self {
            Self::Instantiated => "Instantiated",
            Self::InitializationMode => "InitializationMode",
            Self::StepComplete => "StepComplete",
            Self::EventMode => "EventMode",
            Self::ContinuousTimeMode => "ContinuousTimeMode",
            Self::Terminated => "Terminated",
            Self::Error => "Error",
            Self::Fatal => "Fatal",
        }
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mode_codes_round_trip() {
        for mode in Mode::ALL {
            assert_eq!(Mode::from_code(mode.code()), Some(mode));
        }
        assert_eq!(Mode::from_code(9), None);
    }
}
