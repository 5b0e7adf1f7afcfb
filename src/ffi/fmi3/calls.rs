//! FMI 3.0's table of allowed calls (the state machines of sections 3.2 and 4.2 of the
//! standard, and each function's "allowed in" text), one row per function of the core, in
//! FMI 3.0's names of the states. Configuration Mode, Reconfiguration Mode, Clock Activation
//! Mode and Intermediate Update Mode have their names here but no bit: the valve has no
//! structural parameters, no clocks and no early return, so it never enters them; a row
//! that lists them reads as the standard does and would take their bits the day it does.
//! Error and Fatal are this FMU's own, as in FMI 2.0: after fmi3Error only diagnosis,
//! fmi3SetFMUState, fmi3Reset and fmi3FreeInstance; after a caught panic only
//! fmi3FreeInstance. The functions of the missing features are outside the table
//! (`unsupported.rs`): any state gets the same refusal.

use crate::ffi::calls::{Function, bit};
use crate::instance::modes::{Interface, Mode};

const INSTANTIATED: u16 = bit(Mode::Instantiated);
const CONFIGURATION_MODE: u16 = 0;
const INITIALIZATION_MODE: u16 = bit(Mode::InitializationMode);
const STEP_MODE: u16 = bit(Mode::StepComplete);
const EVENT_MODE: u16 = bit(Mode::EventMode);
const CONTINUOUS_TIME_MODE: u16 = bit(Mode::ContinuousTimeMode);
const CLOCK_ACTIVATION_MODE: u16 = 0;
const INTERMEDIATE_UPDATE_MODE: u16 = 0;
const RECONFIGURATION_MODE: u16 = 0;
const TERMINATED: u16 = bit(Mode::Terminated);
const ERROR: u16 = bit(Mode::Error);

/// Step Mode (Co-Simulation), or Event and Continuous-Time Mode (Model Exchange).
const RUNNING: u16 = STEP_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | CLOCK_ACTIVATION_MODE;
/// Every state but Fatal.
const ALIVE: u16 = INSTANTIATED
    | CONFIGURATION_MODE
    | INITIALIZATION_MODE
    | RUNNING
    | INTERMEDIATE_UPDATE_MODE
    | RECONFIGURATION_MODE
    | TERMINATED
    | ERROR;
/// Where values may be read; Error for diagnosis.
const READABLE: u16 = INITIALIZATION_MODE | RUNNING | INTERMEDIATE_UPDATE_MODE | TERMINATED | ERROR;
/// Discrete variables are set between steps and at events, never while the master
/// integrates (and the valve's have no causality of structural parameters).
const DISCRETE_SETTABLE: u16 = INSTANTIATED
    | CONFIGURATION_MODE
    | INITIALIZATION_MODE
    | STEP_MODE
    | EVENT_MODE
    | CLOCK_ACTIVATION_MODE
    | RECONFIGURATION_MODE;

/// FMI 3.0 names the state between steps Step Mode; the others as FMI 2.0 does.
fn state_name(mode: Mode) -> &'static str {
    match mode {
        Mode::StepComplete => "StepMode",
        other => other.name(),
    }
}

const fn common(name: &'static str, allowed: u16) -> Function {
    Function::common(name, allowed, state_name)
}

const fn co_simulation(name: &'static str, allowed: u16) -> Function {
    common(name, allowed).only_for(Interface::CoSimulation)
}

const fn model_exchange(name: &'static str, allowed: u16) -> Function {
    common(name, allowed).only_for(Interface::ModelExchange)
}

// Common functions.
/// Names a refused instantiation's messages; on an existing instance, never.
pub static INSTANTIATE: Function = common("fmi3Instantiate", 0);
pub static SET_DEBUG_LOGGING: Function = common("fmi3SetDebugLogging", ALIVE);
pub static ENTER_INITIALIZATION_MODE: Function =
    common("fmi3EnterInitializationMode", INSTANTIATED);
pub static EXIT_INITIALIZATION_MODE: Function =
    common("fmi3ExitInitializationMode", INITIALIZATION_MODE);
pub static TERMINATE: Function = common("fmi3Terminate", RUNNING);
pub static RESET: Function = common("fmi3Reset", ALIVE);
pub static GET_FLOAT64: Function = common("fmi3GetFloat64", READABLE);
pub static GET_INT32: Function = common("fmi3GetInt32", READABLE);
pub static GET_BOOLEAN: Function = common("fmi3GetBoolean", READABLE);
pub static SET_FLOAT64: Function = common(
    "fmi3SetFloat64",
    DISCRETE_SETTABLE | CONTINUOUS_TIME_MODE | INTERMEDIATE_UPDATE_MODE,
);
pub static SET_INT32: Function = common("fmi3SetInt32", DISCRETE_SETTABLE);
pub static SET_BOOLEAN: Function = common("fmi3SetBoolean", DISCRETE_SETTABLE);
/// A state saved in Error would only restore the error.
pub static GET_FMU_STATE: Function = common("fmi3GetFMUState", ALIVE & !ERROR);
pub static SET_FMU_STATE: Function = common("fmi3SetFMUState", ALIVE);
pub static FREE_FMU_STATE: Function = common("fmi3FreeFMUState", ALIVE);
pub static SERIALIZED_FMU_STATE_SIZE: Function = common("fmi3SerializedFMUStateSize", ALIVE);
pub static SERIALIZE_FMU_STATE: Function = common("fmi3SerializeFMUState", ALIVE);
pub static DESERIALIZE_FMU_STATE: Function = common("fmi3DeserializeFMUState", ALIVE);

// Co-Simulation (section 4.2).
pub static DO_STEP: Function = co_simulation("fmi3DoStep", STEP_MODE);

// Model Exchange (section 3.2). Event Mode is entered from Continuous-Time Mode (Step Mode
// too, for Co-Simulation with event mode, which this FMU does not offer).
pub static ENTER_EVENT_MODE: Function = model_exchange("fmi3EnterEventMode", CONTINUOUS_TIME_MODE);
pub static UPDATE_DISCRETE_STATES: Function =
    model_exchange("fmi3UpdateDiscreteStates", EVENT_MODE);
pub static ENTER_CONTINUOUS_TIME_MODE: Function =
    model_exchange("fmi3EnterContinuousTimeMode", EVENT_MODE);
pub static COMPLETED_INTEGRATOR_STEP: Function =
    model_exchange("fmi3CompletedIntegratorStep", CONTINUOUS_TIME_MODE);
pub static SET_TIME: Function = model_exchange("fmi3SetTime", EVENT_MODE | CONTINUOUS_TIME_MODE);
pub static SET_CONTINUOUS_STATES: Function =
    model_exchange("fmi3SetContinuousStates", CONTINUOUS_TIME_MODE);
pub static GET_CONTINUOUS_STATE_DERIVATIVES: Function = model_exchange(
    "fmi3GetContinuousStateDerivatives",
    EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED | ERROR,
);
pub static GET_EVENT_INDICATORS: Function = model_exchange(
    "fmi3GetEventIndicators",
    INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED | ERROR,
);
pub static GET_CONTINUOUS_STATES: Function = model_exchange(
    "fmi3GetContinuousStates",
    INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED | ERROR,
);
pub static GET_NOMINALS_OF_CONTINUOUS_STATES: Function = model_exchange(
    "fmi3GetNominalsOfContinuousStates",
    INSTANTIATED | EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED | ERROR,
);

/// Every row, for the tests.
#[cfg(test)]
pub static TABLE: [&Function; 29] = [
    &INSTANTIATE,
    &SET_DEBUG_LOGGING,
    &ENTER_INITIALIZATION_MODE,
    &EXIT_INITIALIZATION_MODE,
    &TERMINATE,
    &RESET,
    &GET_FLOAT64,
    &GET_INT32,
    &GET_BOOLEAN,
    &SET_FLOAT64,
    &SET_INT32,
    &SET_BOOLEAN,
    &GET_FMU_STATE,
    &SET_FMU_STATE,
    &FREE_FMU_STATE,
    &SERIALIZED_FMU_STATE_SIZE,
    &SERIALIZE_FMU_STATE,
    &DESERIALIZE_FMU_STATE,
    &DO_STEP,
    &ENTER_EVENT_MODE,
    &UPDATE_DISCRETE_STATES,
    &ENTER_CONTINUOUS_TIME_MODE,
    &COMPLETED_INTEGRATOR_STEP,
    &SET_TIME,
    &SET_CONTINUOUS_STATES,
    &GET_CONTINUOUS_STATE_DERIVATIVES,
    &GET_EVENT_INDICATORS,
    &GET_CONTINUOUS_STATES,
    &GET_NOMINALS_OF_CONTINUOUS_STATES,
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ffi::fmi2::calls as fmi2;
    use crate::instance::modes::Mode::*;
    use crate::interface::exported_functions::FMI3_FUNCTIONS;

    #[test]
    fn every_row_is_an_exported_function() {
        for f in TABLE.iter().skip(1) {
            assert!(FMI3_FUNCTIONS.contains(&f.name), "{}", f.name);
        }
    }

    /// Where FMI 3.0's text and FMI 2.0's differ, and where they agree.
    #[test]
    fn fmi3_states_and_rows_against_fmi2() {
        assert_eq!(
            DO_STEP
                .check(Interface::CoSimulation, Instantiated)
                .map_err(|r| r.to_string()),
            Err("not allowed in state Instantiated (illegal call sequence)".into())
        );
        assert_eq!(
            ENTER_INITIALIZATION_MODE
                .check(Interface::CoSimulation, StepComplete)
                .map_err(|r| r.to_string()),
            Err("not allowed in state StepMode (illegal call sequence)".into())
        );
        assert!(fmi2::ENTER_EVENT_MODE.allows(EventMode));
        assert!(
            !ENTER_EVENT_MODE.allows(EventMode),
            "FMI 3.0: from Continuous-Time Mode"
        );
        assert!(ENTER_EVENT_MODE.allows(ContinuousTimeMode));
        for (three, two) in [
            (&GET_FLOAT64, &fmi2::GET_REAL),
            (&SET_FLOAT64, &fmi2::SET_REAL),
            (&SET_INT32, &fmi2::SET_INTEGER),
            (&DO_STEP, &fmi2::DO_STEP),
            (&GET_FMU_STATE, &fmi2::GET_FMU_STATE),
            (&SET_TIME, &fmi2::SET_TIME),
        ] {
            assert_eq!(three.allowed, two.allowed, "{} / {}", three.name, two.name);
        }
    }

    /// Every row against its states written out one by one (the letters of
    /// `assert_rows_allow_exactly`; S is Step Mode, R this FMU's own Error state).
    #[test]
    fn every_row_allows_exactly_its_listed_states() {
        let rows: [(&Function, &str); 29] = [
            (&INSTANTIATE, ""),
            (&SET_DEBUG_LOGGING, "INSECTR"),
            (&ENTER_INITIALIZATION_MODE, "I"),
            (&EXIT_INITIALIZATION_MODE, "N"),
            (&TERMINATE, "SEC"),
            (&RESET, "INSECTR"),
            (&GET_FLOAT64, "NSECTR"),
            (&GET_INT32, "NSECTR"),
            (&GET_BOOLEAN, "NSECTR"),
            (&SET_FLOAT64, "INSEC"),
            (&SET_INT32, "INSE"),
            (&SET_BOOLEAN, "INSE"),
            (&GET_FMU_STATE, "INSECT"),
            (&SET_FMU_STATE, "INSECTR"),
            (&FREE_FMU_STATE, "INSECTR"),
            (&SERIALIZED_FMU_STATE_SIZE, "INSECTR"),
            (&SERIALIZE_FMU_STATE, "INSECTR"),
            (&DESERIALIZE_FMU_STATE, "INSECTR"),
            (&DO_STEP, "S"),
            (&ENTER_EVENT_MODE, "C"),
            (&UPDATE_DISCRETE_STATES, "E"),
            (&ENTER_CONTINUOUS_TIME_MODE, "E"),
            (&COMPLETED_INTEGRATOR_STEP, "C"),
            (&SET_TIME, "EC"),
            (&SET_CONTINUOUS_STATES, "C"),
            (&GET_CONTINUOUS_STATE_DERIVATIVES, "ECTR"),
            (&GET_EVENT_INDICATORS, "NECTR"),
            (&GET_CONTINUOUS_STATES, "NECTR"),
            (&GET_NOMINALS_OF_CONTINUOUS_STATES, "IECTR"),
        ];
        crate::ffi::calls::assert_rows_allow_exactly(&rows, &TABLE);
    }
}
