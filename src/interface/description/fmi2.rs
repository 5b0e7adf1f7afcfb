//! FMI 2.0's `modelDescription.xml`, written from the variable table with serde + quick-xml.

use serde::Serialize;

use super::{
    DefaultExperiment, LogCategories, Provenance, UnitDefinitions, ValueAttributes, VariableHeader,
    default_experiment, log_categories, provenance, unit_definitions, value_attributes,
    variable_header,
};
use crate::interface::variables::{
    self, Causality, FMI_VERSION, MODEL_IDENTIFIER, MODEL_NAME, VARIABLES, VarType, Variable,
};

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(flatten)]
    provenance: Provenance,
    #[serde(rename = "@numberOfEventIndicators")]
    number_of_event_indicators: u32,
    #[serde(rename = "ModelExchange")]
    model_exchange: ModelExchange,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: UnitDefinitions,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure,
}

/// The capability flags both interfaces declare, with the same values (one binary serves both).
#[derive(Serialize, Clone, Copy)]
struct Capabilities {
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: bool,
}

const CAPABILITIES: Capabilities = Capabilities {
    can_be_instantiated_only_once_per_process: false,
    can_not_use_memory_management_functions: true,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    provides_directional_derivative: false,
};

#[derive(Serialize)]
struct ModelExchange {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@completedIntegratorStepNotNeeded")]
    completed_integrator_step_not_needed: bool,
    #[serde(flatten)]
    common: Capabilities,
}

#[derive(Serialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs")]
    can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    can_run_asynchronuously: bool,
    #[serde(flatten)]
    common: Capabilities,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariable>,
}

#[derive(Serialize)]
struct ScalarVariable {
    #[serde(flatten)]
    header: VariableHeader,
    #[serde(rename = "Real", skip_serializing_if = "Option::is_none")]
    real: Option<TypeAttributes>,
    #[serde(rename = "Integer", skip_serializing_if = "Option::is_none")]
    integer: Option<TypeAttributes>,
    #[serde(rename = "Boolean", skip_serializing_if = "Option::is_none")]
    boolean: Option<TypeAttributes>,
}

/// The attributes of `<Real>`, `<Integer>` or `<Boolean>`; absent ones are left out.
#[derive(Serialize)]
struct TypeAttributes {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    #[serde(flatten)]
    values: ValueAttributes,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs")]
    outputs: Unknowns,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: Unknowns,
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies")]
    dependencies: String,
}

fn scalar_variable(v: &Variable) -> ScalarVariable {
    let attributes = TypeAttributes {
        unit: v.unit,
        values: value_attributes(v),
    };
    let (mut real, mut integer, mut boolean) = (None, None, None);
    match v.var_type {
        VarType::Real => real = Some(attributes),
        VarType::Integer => integer = Some(attributes),
        VarType::Boolean => boolean = Some(attributes),
    }
    ScalarVariable {
        header: variable_header(v),
        real,
        integer,
        boolean,
    }
}

fn indices(vrs: &[u32]) -> String {
    vrs.iter()
        .filter_map(|&vr| variables::index_of(vr))
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

fn model_structure() -> ModelStructure {
    let outputs = || {
        VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Output)
    };
    ModelStructure {
        outputs: Unknowns {
            unknowns: outputs()
                .filter_map(|v| variables::index_of(v.vr))
                .map(|index| Unknown {
                    index,
                    dependencies: String::new(),
                })
                .collect(),
        },
        initial_unknowns: Unknowns {
            unknowns: outputs()
                .filter_map(|v| {
                    variables::index_of(v.vr).map(|index| Unknown {
                        index,
                        dependencies: indices(v.initial_depends_on),
                    })
                })
                .collect(),
        },
    }
}

/// The complete `modelDescription.xml` text. `generated_at` is an xs:dateTime (the packager
/// passes the commit's date, so the same commit gives the same bytes).
pub fn model_description_xml(generated_at: &str) -> Result<String, quick_xml::SeError> {
    let description = ModelDescription {
        fmi_version: FMI_VERSION,
        model_name: MODEL_NAME,
        guid: variables::guid().to_string(),
        provenance: provenance(generated_at),
        number_of_event_indicators: 0,
        model_exchange: ModelExchange {
            model_identifier: MODEL_IDENTIFIER,
            // Nothing happens between the time events.
            completed_integrator_step_not_needed: true,
            common: CAPABILITIES,
        },
        co_simulation: CoSimulation {
            model_identifier: MODEL_IDENTIFIER,
            can_handle_variable_communication_step_size: true,
            // OP's first derivative extrapolates it between sample instants (Ts > 0).
            can_interpolate_inputs: true,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            common: CAPABILITIES,
        },
        unit_definitions: unit_definitions(),
        log_categories: log_categories(),
        default_experiment: default_experiment(),
        model_variables: ModelVariables {
            variables: VARIABLES.iter().map(scalar_variable).collect(),
        },
        model_structure: model_structure(),
    };
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    // The root holds flattened attributes, which serde writes as a map: the tag is given here.
    let mut serializer =
        quick_xml::se::Serializer::with_root(&mut xml, Some("fmiModelDescription"))?;
    serializer.indent(' ', 2);
    description.serialize(serializer)?;
    xml.push('\n');
    Ok(xml)
}
