//! FMI 2.0's table of allowed calls (sections 3.2.3 and 4.2.4 of the standard), one row per
//! function of the core, in FMI 2.0's names of the states. This FMU is never in
//! stepInProgress, stepFailed or stepCanceled: its steps are synchronous and fail only on bad
//! input, which is fmi2Error. Error and Fatal are this FMU's own: after fmi2Error only
//! diagnosis, fmi2SetFMUstate, fmi2Reset and fmi2FreeInstance; after a caught panic
//! (fmi2Fatal) only fmi2FreeInstance, which needs no row.

use crate::ffi::calls::{Function, bit};
use crate::instance::modes::{Interface, Mode};

const INSTANTIATED: u16 = bit(Mode::Instantiated);
const INITIALIZATION_MODE: u16 = bit(Mode::InitializationMode);
const STEP_COMPLETE: u16 = bit(Mode::StepComplete);
const EVENT_MODE: u16 = bit(Mode::EventMode);
const CONTINUOUS_TIME_MODE: u16 = bit(Mode::ContinuousTimeMode);
const TERMINATED: u16 = bit(Mode::Terminated);
const ERROR: u16 = bit(Mode::Error);

/// Between steps (Co-Simulation) or events and integration (Model Exchange).
const RUNNING: u16 = STEP_COMPLETE | EVENT_MODE | CONTINUOUS_TIME_MODE;
/// Every state but Fatal.
const ALIVE: u16 = INSTANTIATED | INITIALIZATION_MODE | RUNNING | TERMINATED | ERROR;
/// Where values may be read: initialisation, running, terminated, and Error for diagnosis.
const READABLE: u16 = INITIALIZATION_MODE | RUNNING | TERMINATED | ERROR;
/// Integers, Booleans and Strings are discrete: not while the master integrates.
const DISCRETE_SETTABLE: u16 = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE | EVENT_MODE;

/// FMI 2.0's names of the states are the modes' own.
fn state_name(mode: Mode) -> &'static str {
    mode.name()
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
pub static INSTANTIATE: Function = common("fmi2Instantiate", 0);
pub static SET_DEBUG_LOGGING: Function = common("fmi2SetDebugLogging", ALIVE);
pub static SETUP_EXPERIMENT: Function = common("fmi2SetupExperiment", INSTANTIATED);
pub static ENTER_INITIALIZATION_MODE: Function =
    common("fmi2EnterInitializationMode", INSTANTIATED);
pub static EXIT_INITIALIZATION_MODE: Function =
    common("fmi2ExitInitializationMode", INITIALIZATION_MODE);
pub static TERMINATE: Function = common("fmi2Terminate", RUNNING);
pub static RESET: Function = common("fmi2Reset", ALIVE);
pub static GET_REAL: Function = common("fmi2GetReal", READABLE);
pub static GET_INTEGER: Function = common("fmi2GetInteger", READABLE);
pub static GET_BOOLEAN: Function = common("fmi2GetBoolean", READABLE);
pub static GET_STRING: Function = common("fmi2GetString", READABLE);
pub static SET_REAL: Function = common("fmi2SetReal", INSTANTIATED | INITIALIZATION_MODE | RUNNING);
pub static SET_INTEGER: Function = common("fmi2SetInteger", DISCRETE_SETTABLE);
pub static SET_BOOLEAN: Function = common("fmi2SetBoolean", DISCRETE_SETTABLE);
pub static SET_STRING: Function = common("fmi2SetString", DISCRETE_SETTABLE);
/// A state saved in Error would only restore the error.
pub static GET_FMU_STATE: Function = common("fmi2GetFMUstate", ALIVE & !ERROR);
pub static SET_FMU_STATE: Function = common("fmi2SetFMUstate", ALIVE);
pub static FREE_FMU_STATE: Function = common("fmi2FreeFMUstate", ALIVE);
pub static SERIALIZED_FMU_STATE_SIZE: Function = common("fmi2SerializedFMUstateSize", ALIVE);
pub static SERIALIZE_FMU_STATE: Function = common("fmi2SerializeFMUstate", ALIVE);
pub static DESERIALIZE_FMU_STATE: Function = common("fmi2DeSerializeFMUstate", ALIVE);
pub static GET_DIRECTIONAL_DERIVATIVE: Function = common(
    "fmi2GetDirectionalDerivative",
    INITIALIZATION_MODE | RUNNING | TERMINATED,
);

// Co-Simulation (section 4.2.4).
pub static SET_REAL_INPUT_DERIVATIVES: Function = co_simulation(
    "fmi2SetRealInputDerivatives",
    INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE,
);
pub static GET_REAL_OUTPUT_DERIVATIVES: Function =
    co_simulation("fmi2GetRealOutputDerivatives", STEP_COMPLETE | TERMINATED);
pub static DO_STEP: Function = co_simulation("fmi2DoStep", STEP_COMPLETE);
/// Only in stepInProgress, which this FMU is never in.
pub static CANCEL_STEP: Function = co_simulation("fmi2CancelStep", 0);
const STATUS_QUERY: u16 = STEP_COMPLETE | TERMINATED | ERROR;
pub static GET_STATUS: Function = co_simulation("fmi2GetStatus", STATUS_QUERY);
pub static GET_REAL_STATUS: Function = co_simulation("fmi2GetRealStatus", STATUS_QUERY);
pub static GET_INTEGER_STATUS: Function = co_simulation("fmi2GetIntegerStatus", STATUS_QUERY);
pub static GET_BOOLEAN_STATUS: Function = co_simulation("fmi2GetBooleanStatus", STATUS_QUERY);
pub static GET_STRING_STATUS: Function = co_simulation("fmi2GetStringStatus", STATUS_QUERY);

// Model Exchange (section 3.2.3).
pub static ENTER_EVENT_MODE: Function =
    model_exchange("fmi2EnterEventMode", EVENT_MODE | CONTINUOUS_TIME_MODE);
pub static NEW_DISCRETE_STATES: Function = model_exchange("fmi2NewDiscreteStates", EVENT_MODE);
pub static ENTER_CONTINUOUS_TIME_MODE: Function =
    model_exchange("fmi2EnterContinuousTimeMode", EVENT_MODE);
pub static COMPLETED_INTEGRATOR_STEP: Function =
    model_exchange("fmi2CompletedIntegratorStep", CONTINUOUS_TIME_MODE);
pub static SET_TIME: Function = model_exchange("fmi2SetTime", EVENT_MODE | CONTINUOUS_TIME_MODE);
pub static SET_CONTINUOUS_STATES: Function =
    model_exchange("fmi2SetContinuousStates", CONTINUOUS_TIME_MODE);
pub static GET_DERIVATIVES: Function = model_exchange(
    "fmi2GetDerivatives",
    EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED | ERROR,
);
pub static GET_EVENT_INDICATORS: Function = model_exchange(
    "fmi2GetEventIndicators",
    INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED | ERROR,
);
pub static GET_CONTINUOUS_STATES: Function = model_exchange(
    "fmi2GetContinuousStates",
    INITIALIZATION_MODE | EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED | ERROR,
);
pub static GET_NOMINALS_OF_CONTINUOUS_STATES: Function = model_exchange(
    "fmi2GetNominalsOfContinuousStates",
    INSTANTIATED | EVENT_MODE | CONTINUOUS_TIME_MODE | TERMINATED | ERROR,
);

/// Every row, for the tests.
#[cfg(test)]
pub static TABLE: [&Function; 41] = [
    &INSTANTIATE,
    &SET_DEBUG_LOGGING,
    &SETUP_EXPERIMENT,
    &ENTER_INITIALIZATION_MODE,
    &EXIT_INITIALIZATION_MODE,
    &TERMINATE,
    &RESET,
    &GET_REAL,
    &GET_INTEGER,
    &GET_BOOLEAN,
    &GET_STRING,
    &SET_REAL,
    &SET_INTEGER,
    &SET_BOOLEAN,
    &SET_STRING,
    &GET_FMU_STATE,
    &SET_FMU_STATE,
    &FREE_FMU_STATE,
    &SERIALIZED_FMU_STATE_SIZE,
    &SERIALIZE_FMU_STATE,
    &DESERIALIZE_FMU_STATE,
    &GET_DIRECTIONAL_DERIVATIVE,
    &SET_REAL_INPUT_DERIVATIVES,
    &GET_REAL_OUTPUT_DERIVATIVES,
    &DO_STEP,
    &CANCEL_STEP,
    &GET_STATUS,
    &GET_REAL_STATUS,
    &GET_INTEGER_STATUS,
    &GET_BOOLEAN_STATUS,
    &GET_STRING_STATUS,
    &ENTER_EVENT_MODE,
    &NEW_DISCRETE_STATES,
    &ENTER_CONTINUOUS_TIME_MODE,
    &COMPLETED_INTEGRATOR_STEP,
    &SET_TIME,
    &SET_CONTINUOUS_STATES,
    &GET_DERIVATIVES,
    &GET_EVENT_INDICATORS,
    &GET_CONTINUOUS_STATES,
    &GET_NOMINALS_OF_CONTINUOUS_STATES,
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::modes::Mode::*;
    use crate::interface::exported_functions::FMI2_FUNCTIONS;

    /// Every exported function that takes an instance has its row, and every row is exported.
    #[test]
    fn the_table_has_a_row_for_every_exported_function_on_an_instance() {
        let rows: Vec<&str> = TABLE.iter().map(|f| f.name).collect();
        for name in FMI2_FUNCTIONS {
            let without_instance = ["fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2FreeInstance"];
            assert_eq!(
                rows.contains(&name),
                !without_instance.contains(&name),
                "{name}"
            );
        }
        assert!(rows.iter().all(|name| FMI2_FUNCTIONS.contains(name)));
    }

    #[test]
    fn error_allows_diagnosis_and_recovery_only() {
        for f in [
            &GET_REAL,
            &RESET,
            &SET_FMU_STATE,
            &GET_STATUS,
            &FREE_FMU_STATE,
        ] {
            assert!(f.allows(Error), "{}", f.name);
        }
        for f in [
            &DO_STEP,
            &SET_REAL,
            &GET_FMU_STATE,
            &TERMINATE,
            &NEW_DISCRETE_STATES,
        ] {
            assert!(!f.allows(Error), "{}", f.name);
        }
    }

    #[test]
    fn parameters_steps_and_events() {
        assert!(SET_REAL.allows(Instantiated));
        assert!(!GET_REAL.allows(Instantiated));
        assert!(!DO_STEP.allows(InitializationMode));
        assert!(DO_STEP.allows(StepComplete));
        assert!(!SET_REAL.allows(Terminated));
        assert!(NEW_DISCRETE_STATES.allows(EventMode));
        assert!(!NEW_DISCRETE_STATES.allows(ContinuousTimeMode));
        assert!(SET_TIME.allows(ContinuousTimeMode));
        assert!(
            SET_REAL.allows(ContinuousTimeMode),
            "inputs while integrating"
        );
        assert!(
            !SET_INTEGER.allows(ContinuousTimeMode),
            "discrete: events only"
        );
        assert!(TERMINATE.allows(EventMode));
        assert_eq!(DO_STEP.interface, Some(Interface::CoSimulation));
        assert_eq!(SET_TIME.interface, Some(Interface::ModelExchange));
        assert_eq!(GET_REAL.interface, None);
    }

    #[test]
    fn a_refusal_names_the_state_or_the_other_interface() {
        let out_of_sequence = DO_STEP.check(Interface::CoSimulation, Instantiated);
        assert_eq!(
            out_of_sequence.map_err(|r| r.to_string()),
            Err("not allowed in state Instantiated (illegal call sequence)".into())
        );
        let other = DO_STEP.check(Interface::ModelExchange, StepComplete);
        assert!(matches!(
            other,
            Err(crate::instance::refusal::Refusal::OtherInterface { .. })
        ));
    }

    /// Every row against its states written out one by one (the letters of
    /// `assert_rows_allow_exactly`; the getters' NSECTR is section 3.2.3's list).
    #[test]
    fn every_row_allows_exactly_its_listed_states() {
        let rows: [(&Function, &str); 41] = [
            (&INSTANTIATE, ""),
            (&SET_DEBUG_LOGGING, "INSECTR"),
            (&SETUP_EXPERIMENT, "I"),
            (&ENTER_INITIALIZATION_MODE, "I"),
            (&EXIT_INITIALIZATION_MODE, "N"),
            (&TERMINATE, "SEC"),
            (&RESET, "INSECTR"),
            (&GET_REAL, "NSECTR"),
            (&GET_INTEGER, "NSECTR"),
            (&GET_BOOLEAN, "NSECTR"),
            (&GET_STRING, "NSECTR"),
            (&SET_REAL, "INSEC"),
            (&SET_INTEGER, "INSE"),
            (&SET_BOOLEAN, "INSE"),
            (&SET_STRING, "INSE"),
            (&GET_FMU_STATE, "INSECT"),
            (&SET_FMU_STATE, "INSECTR"),
            (&FREE_FMU_STATE, "INSECTR"),
            (&SERIALIZED_FMU_STATE_SIZE, "INSECTR"),
            (&SERIALIZE_FMU_STATE, "INSECTR"),
            (&DESERIALIZE_FMU_STATE, "INSECTR"),
            (&GET_DIRECTIONAL_DERIVATIVE, "NSECT"),
            (&SET_REAL_INPUT_DERIVATIVES, "INS"),
            (&GET_REAL_OUTPUT_DERIVATIVES, "ST"),
            (&DO_STEP, "S"),
            (&CANCEL_STEP, ""),
            (&GET_STATUS, "STR"),
            (&GET_REAL_STATUS, "STR"),
            (&GET_INTEGER_STATUS, "STR"),
            (&GET_BOOLEAN_STATUS, "STR"),
            (&GET_STRING_STATUS, "STR"),
            (&ENTER_EVENT_MODE, "EC"),
            (&NEW_DISCRETE_STATES, "E"),
            (&ENTER_CONTINUOUS_TIME_MODE, "E"),
            (&COMPLETED_INTEGRATOR_STEP, "C"),
            (&SET_TIME, "EC"),
            (&SET_CONTINUOUS_STATES, "C"),
            (&GET_DERIVATIVES, "ECTR"),
            (&GET_EVENT_INDICATORS, "NECTR"),
            (&GET_CONTINUOUS_STATES, "NECTR"),
            (&GET_NOMINALS_OF_CONTINUOUS_STATES, "IECTR"),
        ];
        crate::ffi::calls::assert_rows_allow_exactly(&rows, &TABLE);
    }
}
