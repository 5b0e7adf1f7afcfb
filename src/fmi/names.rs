//! The FMI 2.0 names of the calls the core knows: the FMI layer puts them in front of every
//! message, so the core's messages never name a function of one FMI version.

use crate::state_machine::Call;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exported_functions::FMI2_FUNCTIONS;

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
