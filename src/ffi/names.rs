//! The FMI 2.0 and FMI 3.0 names of the calls the core knows: the FMI layer puts them in front
//! of every message, so the core's messages never name a function of one FMI version.

use crate::instance::modes::Call;

/// The FMI version an instance was made through: which names its messages use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    Fmi2,
    Fmi3,
}

pub fn name(version: FmiVersion, call: Call) -> &'static str {
    match version {
        FmiVersion::Fmi2 => fmi2_name(call),
        FmiVersion::Fmi3 => fmi3_name(call),
    }
}

pub fn fmi2_name(call: Call) -> &'static str {
    match call {
        Call::Instantiate => "fmi2Instantiate",
        Call::SetDebugLogging => "fmi2SetDebugLogging",
        Call::SetupExperiment => "fmi2SetupExperiment",
        Call::EnterInitializationMode => "fmi2EnterInitializationMode",
        Call::ExitInitializationMode => "fmi2ExitInitializationMode",
        Call::Terminate => "fmi2Terminate",
        Call::Reset => "fmi2Reset",
        Call::GetReal => "fmi2GetReal",
        Call::GetInteger => "fmi2GetInteger",
        Call::GetBoolean => "fmi2GetBoolean",
        Call::GetString => "fmi2GetString",
        Call::SetReal => "fmi2SetReal",
        Call::SetInteger => "fmi2SetInteger",
        Call::SetBoolean => "fmi2SetBoolean",
        Call::SetString => "fmi2SetString",
        Call::GetFmuState => "fmi2GetFMUstate",
        Call::SetFmuState => "fmi2SetFMUstate",
        Call::FreeFmuState => "fmi2FreeFMUstate",
        Call::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
        Call::SerializeFmuState => "fmi2SerializeFMUstate",
        Call::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
        Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
        Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
        Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
        Call::DoStep => "fmi2DoStep",
        Call::CancelStep => "fmi2CancelStep",
        Call::GetStatus => "fmi2GetStatus",
        Call::EnterEventMode => "fmi2EnterEventMode",
        Call::NewDiscreteStates => "fmi2NewDiscreteStates",
        Call::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
        Call::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
        Call::SetTime => "fmi2SetTime",
        Call::SetContinuousStates => "fmi2SetContinuousStates",
        Call::GetDerivatives => "fmi2GetDerivatives",
        Call::GetEventIndicators => "fmi2GetEventIndicators",
        Call::GetContinuousStates => "fmi2GetContinuousStates",
        Call::GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
    }
}

/// FMI 3.0 merges some FMI 2.0 calls (fmi3EnterInitializationMode takes the experiment) and
/// has none for others; those keep a name that says what they stand for.
pub fn fmi3_name(call: Call) -> &'static str {
    match call {
        Call::Instantiate => "fmi3Instantiate",
        Call::SetDebugLogging => "fmi3SetDebugLogging",
        Call::SetupExperiment => "fmi3EnterInitializationMode",
        Call::EnterInitializationMode => "fmi3EnterInitializationMode",
        Call::ExitInitializationMode => "fmi3ExitInitializationMode",
        Call::Terminate => "fmi3Terminate",
        Call::Reset => "fmi3Reset",
        Call::GetReal => "fmi3GetFloat64",
        Call::GetInteger => "fmi3GetInt32",
        Call::GetBoolean => "fmi3GetBoolean",
        Call::GetString => "fmi3GetString",
        Call::SetReal => "fmi3SetFloat64",
        Call::SetInteger => "fmi3SetInt32",
        Call::SetBoolean => "fmi3SetBoolean",
        Call::SetString => "fmi3SetString",
        Call::GetFmuState => "fmi3GetFMUState",
        Call::SetFmuState => "fmi3SetFMUState",
        Call::FreeFmuState => "fmi3FreeFMUState",
        Call::SerializedFmuStateSize => "fmi3SerializedFMUStateSize",
        Call::SerializeFmuState => "fmi3SerializeFMUState",
        Call::DeSerializeFmuState => "fmi3DeserializeFMUState",
        Call::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
        Call::SetRealInputDerivatives => "fmi3SetRealInputDerivatives (not in FMI 3.0)",
        Call::GetRealOutputDerivatives => "fmi3GetOutputDerivatives",
        Call::DoStep => "fmi3DoStep",
        Call::CancelStep => "fmi3CancelStep (not in FMI 3.0)",
        Call::GetStatus => "fmi3GetStatus (not in FMI 3.0)",
        Call::EnterEventMode => "fmi3EnterEventMode",
        Call::NewDiscreteStates => "fmi3UpdateDiscreteStates",
        Call::EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
        Call::CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
        Call::SetTime => "fmi3SetTime",
        Call::SetContinuousStates => "fmi3SetContinuousStates",
        Call::GetDerivatives => "fmi3GetContinuousStateDerivatives",
        Call::GetEventIndicators => "fmi3GetEventIndicators",
        Call::GetContinuousStates => "fmi3GetContinuousStates",
        Call::GetNominalsOfContinuousStates => "fmi3GetNominalsOfContinuousStates",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interface::exported_functions::FMI2_FUNCTIONS;

    #[test]
    fn every_name_is_an_exported_function_with_the_core_name_in_it() {
        for call in Call::ALL {
            let name = fmi2_name(call);
            assert!(FMI2_FUNCTIONS.contains(&name), "{name}");
            assert!(
                name.to_lowercase().ends_with(&call.name().to_lowercase()),
                "{name} / {}",
                call.name()
            );
        }
    }
}
