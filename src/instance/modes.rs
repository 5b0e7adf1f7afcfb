//! The call sequence of FMI 2.0 Co-Simulation and Model Exchange: which function may be called
//! in which state (the standard's tables, as in the Reference-FMUs).

use std::fmt;

/// The two FMI interfaces an instance can be made for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    pub fn code(self) -> u8 {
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

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MachineState {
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

impl MachineState {
    pub const ALL: [MachineState; 8] = [
        MachineState::Instantiated,
        MachineState::InitializationMode,
        MachineState::StepComplete,
        MachineState::EventMode,
        MachineState::ContinuousTimeMode,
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
            Self::EventMode => 6,
            Self::ContinuousTimeMode => 7,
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
    Instantiate,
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
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
}

impl Call {
    pub const ALL: [Call; 37] = [
        Call::Instantiate,
        Call::SetDebugLogging,
        Call::SetupExperiment,
        Call::EnterInitializationMode,
        Call::ExitInitializationMode,
        Call::Terminate,
        Call::Reset,
        Call::GetReal,
        Call::GetInteger,
        Call::GetBoolean,
        Call::GetString,
        Call::SetReal,
        Call::SetInteger,
        Call::SetBoolean,
        Call::SetString,
        Call::GetFmuState,
        Call::SetFmuState,
        Call::FreeFmuState,
        Call::SerializedFmuStateSize,
        Call::SerializeFmuState,
        Call::DeSerializeFmuState,
        Call::GetDirectionalDerivative,
        Call::SetRealInputDerivatives,
        Call::GetRealOutputDerivatives,
        Call::DoStep,
        Call::CancelStep,
        Call::GetStatus,
        Call::EnterEventMode,
        Call::NewDiscreteStates,
        Call::EnterContinuousTimeMode,
        Call::CompletedIntegratorStep,
        Call::SetTime,
        Call::SetContinuousStates,
        Call::GetDerivatives,
        Call::GetEventIndicators,
        Call::GetContinuousStates,
        Call::GetNominalsOfContinuousStates,
    ];

    /// The function's name without an FMI version's prefix (the FMI layers add theirs).
    pub fn name(self) -> &'static str {
        match self {
            Self::Instantiate => "Instantiate",
            Self::SetDebugLogging => "SetDebugLogging",
            Self::SetupExperiment => "SetupExperiment",
            Self::EnterInitializationMode => "EnterInitializationMode",
            Self::ExitInitializationMode => "ExitInitializationMode",
            Self::Terminate => "Terminate",
            Self::Reset => "Reset",
            Self::GetReal => "GetReal",
            Self::GetInteger => "GetInteger",
            Self::GetBoolean => "GetBoolean",
            Self::GetString => "GetString",
            Self::SetReal => "SetReal",
            Self::SetInteger => "SetInteger",
            Self::SetBoolean => "SetBoolean",
            Self::SetString => "SetString",
            Self::GetFmuState => "GetFMUstate",
            Self::SetFmuState => "SetFMUstate",
            Self::FreeFmuState => "FreeFMUstate",
            Self::SerializedFmuStateSize => "SerializedFMUstateSize",
            Self::SerializeFmuState => "SerializeFMUstate",
            Self::DeSerializeFmuState => "DeSerializeFMUstate",
            Self::GetDirectionalDerivative => "GetDirectionalDerivative",
            Self::SetRealInputDerivatives => "SetRealInputDerivatives",
            Self::GetRealOutputDerivatives => "GetRealOutputDerivatives",
            Self::DoStep => "DoStep",
            Self::CancelStep => "CancelStep",
            Self::GetStatus => "GetStatus",
            Self::EnterEventMode => "EnterEventMode",
            Self::NewDiscreteStates => "NewDiscreteStates",
            Self::EnterContinuousTimeMode => "EnterContinuousTimeMode",
            Self::CompletedIntegratorStep => "CompletedIntegratorStep",
            Self::SetTime => "SetTime",
            Self::SetContinuousStates => "SetContinuousStates",
            Self::GetDerivatives => "GetDerivatives",
            Self::GetEventIndicators => "GetEventIndicators",
            Self::GetContinuousStates => "GetContinuousStates",
            Self::GetNominalsOfContinuousStates => "GetNominalsOfContinuousStates",
        }
    }

    /// The interface a call belongs to; `None` for the functions both share.
    pub fn interface(self) -> Option<Interface> {
        match self {
            Self::DoStep
            | Self::CancelStep
            | Self::GetStatus
            | Self::SetRealInputDerivatives
            | Self::GetRealOutputDerivatives => Some(Interface::CoSimulation),
            Self::EnterEventMode
            | Self::NewDiscreteStates
            | Self::EnterContinuousTimeMode
            | Self::CompletedIntegratorStep
            | Self::SetTime
            | Self::SetContinuousStates
            | Self::GetDerivatives
            | Self::GetEventIndicators
            | Self::GetContinuousStates
            | Self::GetNominalsOfContinuousStates => Some(Interface::ModelExchange),
            _ => None,
        }
    }

    /// The table of allowed states (FMI 2.0 sections 3.2.3 and 4.2.4). This FMU is never in
    /// StepInProgress, StepFailed or StepCanceled: its steps are synchronous and only fail on
    /// bad input, which is fmi2Error. Calls of the other interface are refused before this
    /// table is asked ([`Call::interface`]).
    pub fn allowed_in(self, state: MachineState) -> bool {
        use MachineState::*;
        let running = matches!(state, StepComplete | EventMode | ContinuousTimeMode);
        match self {
            // On an existing instance, never: instances are made by the FMI layer.
            Self::Instantiate => false,
            Self::SetupExperiment | Self::EnterInitializationMode => state == Instantiated,
            Self::ExitInitializationMode => state == InitializationMode,
            Self::Terminate => running,
            Self::DoStep => state == StepComplete,
            // Every state but these two: running, InitializationMode, Terminated and Error.
            // Said so, it is one range compare on every get (listed, LLVM made it two and a
            // bit test); a test holds it to the list.
            Self::GetReal | Self::GetInteger | Self::GetBoolean | Self::GetString => {
                !matches!(state, Instantiated | Fatal)
            }
            Self::GetDirectionalDerivative => {
                running || matches!(state, InitializationMode | Terminated)
            }
            Self::SetReal => running || matches!(state, Instantiated | InitializationMode),
            // Integers, Booleans and Strings are discrete: not while the master integrates.
            Self::SetInteger | Self::SetBoolean | Self::SetString => {
                matches!(
                    state,
                    Instantiated | InitializationMode | StepComplete | EventMode
                )
            }
            Self::SetRealInputDerivatives => {
                matches!(state, Instantiated | InitializationMode | StepComplete)
            }
            Self::GetRealOutputDerivatives => matches!(state, StepComplete | Terminated),
            Self::GetStatus => matches!(state, StepComplete | Terminated | Error),
            Self::CancelStep => false,
            Self::EnterEventMode => matches!(state, EventMode | ContinuousTimeMode),
            Self::NewDiscreteStates | Self::EnterContinuousTimeMode => state == EventMode,
            Self::CompletedIntegratorStep | Self::SetContinuousStates => {
                state == ContinuousTimeMode
            }
            Self::SetTime => matches!(state, EventMode | ContinuousTimeMode),
            Self::GetEventIndicators | Self::GetContinuousStates => {
                matches!(
                    state,
                    InitializationMode | EventMode | ContinuousTimeMode | Terminated | Error
                )
            }
            Self::GetDerivatives => {
                matches!(state, EventMode | ContinuousTimeMode | Terminated | Error)
            }
            Self::GetNominalsOfContinuousStates => {
                matches!(
                    state,
                    Instantiated | EventMode | ContinuousTimeMode | Terminated | Error
                )
            }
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

    /// The gets' short form against FMI 2.0's list (section 3.2.3: initialisation, between
    /// steps and events, terminated, error).
    #[test]
    fn values_may_be_read_in_exactly_the_listed_states() {
        use MachineState::*;
        let listed = |state| {
            let running = matches!(state, StepComplete | EventMode | ContinuousTimeMode);
            running || matches!(state, InitializationMode | Terminated | Error)
        };
        for call in [
            Call::GetReal,
            Call::GetInteger,
            Call::GetBoolean,
            Call::GetString,
        ] {
            for state in MachineState::ALL {
                assert_eq!(
                    call.allowed_in(state),
                    listed(state),
                    "{call:?} in {state:?}"
                );
            }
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

    #[test]
    fn model_exchange_modes() {
        use MachineState::*;
        assert!(Call::NewDiscreteStates.allowed_in(EventMode));
        assert!(!Call::NewDiscreteStates.allowed_in(ContinuousTimeMode));
        assert!(Call::SetTime.allowed_in(ContinuousTimeMode));
        assert!(
            Call::SetReal.allowed_in(ContinuousTimeMode),
            "inputs while integrating"
        );
        assert!(
            !Call::SetInteger.allowed_in(ContinuousTimeMode),
            "discrete: events only"
        );
        assert!(Call::Terminate.allowed_in(EventMode));
        assert!(!Call::DoStep.allowed_in(EventMode));
        assert_eq!(Call::DoStep.interface(), Some(Interface::CoSimulation));
        assert_eq!(Call::SetTime.interface(), Some(Interface::ModelExchange));
        assert_eq!(Call::GetReal.interface(), None);
    }
}
