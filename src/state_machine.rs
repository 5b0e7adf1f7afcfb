//! The FMI 2.0 Co-Simulation call sequence: which function may be called in which state.

use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MachineState {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    /// A call returned fmi2Error (FMI 2.0 section 2.1.3): the simulation cannot go on until
    /// fmi2SetFMUstate restores an earlier state or fmi2Reset starts again; outputs stay
    /// readable for diagnosis.
    Error,
    /// A panic was caught inside the FMU: only fmi2FreeInstance is allowed.
    Fatal,
}

impl MachineState {
    pub const ALL: [MachineState; 6] = [
        MachineState::Instantiated,
        MachineState::InitializationMode,
        MachineState::StepComplete,
        MachineState::Terminated,
        MachineState::Error,
        MachineState::Fatal,
    ];

    pub fn code(self) -> u8 {
        match self {
            Self::Instantiated => 0,
            Self::InitializationMode => 1,
            Self::StepComplete => 2,
            Self::Terminated => 3,
            Self::Fatal => 4,
            Self::Error => 5,
        }
    }

    pub fn from_code(code: u8) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.code() == code)
    }
}

impl fmt::Display for MachineState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

/// The FMI functions whose use depends on the state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

impl Call {
    pub fn name(self) -> &'static str {
        match self {
            Self::SetDebugLogging => "fmi2SetDebugLogging",
            Self::SetupExperiment => "fmi2SetupExperiment",
            Self::EnterInitializationMode => "fmi2EnterInitializationMode",
            Self::ExitInitializationMode => "fmi2ExitInitializationMode",
            Self::Terminate => "fmi2Terminate",
            Self::Reset => "fmi2Reset",
            Self::GetReal => "fmi2GetReal",
            Self::GetInteger => "fmi2GetInteger",
            Self::GetBoolean => "fmi2GetBoolean",
            Self::GetString => "fmi2GetString",
            Self::SetReal => "fmi2SetReal",
            Self::SetInteger => "fmi2SetInteger",
            Self::SetBoolean => "fmi2SetBoolean",
            Self::SetString => "fmi2SetString",
            Self::GetFmuState => "fmi2GetFMUstate",
            Self::SetFmuState => "fmi2SetFMUstate",
            Self::FreeFmuState => "fmi2FreeFMUstate",
            Self::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Self::SerializeFmuState => "fmi2SerializeFMUstate",
            Self::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Self::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Self::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Self::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Self::DoStep => "fmi2DoStep",
            Self::CancelStep => "fmi2CancelStep",
            Self::GetStatus => "fmi2GetStatus",
        }
    }

    /// The table of allowed states (FMI 2.0 section 4.2.4). This FMU is never in
    /// StepInProgress, StepFailed or StepCanceled: its steps are synchronous and only fail on
    /// bad input, which is fmi2Error.
    pub fn allowed_in(self, state: MachineState) -> bool {
        use MachineState::*;
        match self {
            Self::SetupExperiment | Self::EnterInitializationMode => state == Instantiated,
            Self::ExitInitializationMode => state == InitializationMode,
            Self::Terminate | Self::DoStep => state == StepComplete,
            Self::GetReal | Self::GetInteger | Self::GetBoolean | Self::GetString => {
                matches!(
                    state,
                    InitializationMode | StepComplete | Terminated | Error
                )
            }
            Self::GetDirectionalDerivative => {
                matches!(state, InitializationMode | StepComplete | Terminated)
            }
            Self::SetReal
            | Self::SetInteger
            | Self::SetBoolean
            | Self::SetString
            | Self::SetRealInputDerivatives => {
                matches!(state, Instantiated | InitializationMode | StepComplete)
            }
            Self::GetRealOutputDerivatives => matches!(state, StepComplete | Terminated),
            Self::GetStatus => matches!(state, StepComplete | Terminated | Error),
            Self::CancelStep => false,
            // A state saved in error would only restore the error.
            Self::GetFmuState => !matches!(state, Error | Fatal),
            Self::SetDebugLogging
            | Self::Reset
            | Self::SetFmuState
            | Self::FreeFmuState
            | Self::SerializedFmuStateSize
            | Self::SerializeFmuState
            | Self::DeSerializeFmuState => state != Fatal,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_codes_round_trip() {
        for s in MachineState::ALL {
            assert_eq!(MachineState::from_code(s.code()), Some(s));
        }
        assert_eq!(MachineState::from_code(9), None);
    }

    #[test]
    fn fatal_allows_nothing_but_free() {
        for call in [Call::Reset, Call::GetReal, Call::SetFmuState, Call::DoStep] {
            assert!(!call.allowed_in(MachineState::Fatal));
        }
    }

    #[test]
    fn error_allows_diagnosis_and_recovery_only() {
        let e = MachineState::Error;
        for call in [
            Call::GetReal,
            Call::Reset,
            Call::SetFmuState,
            Call::GetStatus,
        ] {
            assert!(call.allowed_in(e), "{call:?}");
        }
        for call in [
            Call::DoStep,
            Call::SetReal,
            Call::GetFmuState,
            Call::Terminate,
        ] {
            assert!(!call.allowed_in(e), "{call:?}");
        }
    }

    #[test]
    fn parameters_and_steps() {
        assert!(Call::SetReal.allowed_in(MachineState::Instantiated));
        assert!(!Call::GetReal.allowed_in(MachineState::Instantiated));
        assert!(!Call::DoStep.allowed_in(MachineState::InitializationMode));
        assert!(Call::DoStep.allowed_in(MachineState::StepComplete));
        assert!(!Call::SetReal.allowed_in(MachineState::Terminated));
    }
}
