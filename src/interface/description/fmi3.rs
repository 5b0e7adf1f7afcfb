//! Writes the FMI 3.0 `modelDescription.xml` from the same variable table as the FMI 2.0 one,
//! with serde + quick-xml. FMI 3.0 names variables by type element (`<Float64>`, `<Int32>`,
//! `<Boolean>`), wants exactly one independent variable (time, value reference 0), refers to
//! variables by value reference in `<ModelStructure>`, and carries the GUID as the
//! instantiation token.

use serde::Serialize;

use crate::interface::description::{
    DefaultExperiment, LogCategories, Provenance, UnitDefinitions, ValueAttributes, VariableHeader,
    default_experiment, log_categories, provenance, unit_definitions, value_attributes,
    variable_header,
};
use crate::interface::variables::{
    self, Causality, INDEPENDENT, MODEL_IDENTIFIER, MODEL_NAME, PERCENT, SECOND, VARIABLES,
    VarType, Variable,
};

pub const FMI3_VERSION: &str = "3.0";

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@instantiationToken")]
    instantiation_token: String,
    #[serde(flatten)]
    provenance: Provenance,
    #[serde(rename = "ModelExchange")]
    model_exchange: ModelExchange,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: UnitDefinitions,
    #[serde(rename = "TypeDefinitions")]
    type_definitions: TypeDefinitions,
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
    #[serde(rename = "@canGetAndSetFMUState")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivatives")]
    provides_directional_derivatives: bool,
    #[serde(rename = "@providesAdjointDerivatives")]
    provides_adjoint_derivatives: bool,
}

const CAPABILITIES: Capabilities = Capabilities {
    can_be_instantiated_only_once_per_process: false,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    provides_directional_derivatives: false,
    provides_adjoint_derivatives: false,
};

#[derive(Serialize)]
struct ModelExchange {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(flatten)]
    common: Capabilities,
    #[serde(rename = "@needsCompletedIntegratorStep")]
    needs_completed_integrator_step: bool,
}

#[derive(Serialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(flatten)]
    common: Capabilities,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@hasEventMode")]
    has_event_mode: bool,
    #[serde(rename = "@providesIntermediateUpdate")]
    provides_intermediate_update: bool,
}

/// One Float64 type per unit: the variables name their unit through `declaredType`, the way
/// the Reference FMUs do (and some importers read it only that way: rust-fmi's schema has no
/// `unit` on a variable).
#[derive(Serialize)]
struct TypeDefinitions {
    #[serde(rename = "Float64Type")]
    float64_types: Vec<Float64Type>,
}

#[derive(Serialize)]
struct Float64Type {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@unit")]
    unit: &'static str,
}

/// The type that carries `unit`.
pub fn declared_type(unit: &str) -> &'static str {
    match unit {
        PERCENT => "Percent",
        SECOND => "Time",
        _ => "Unknown unit: add it to description3::declared_type",
    }
}

/// FMI 3.0 lists each variable as an element named after its type.
#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "$value")]
    variables: Vec<TypedVariable>,
}

#[derive(Serialize)]
enum TypedVariable {
    Float64(VariableAttributes),
    Int32(VariableAttributes),
    Boolean(VariableAttributes),
}

#[derive(Serialize)]
struct VariableAttributes {
    #[serde(flatten)]
    header: VariableHeader,
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    declared_type: Option<&'static str>,
    #[serde(flatten)]
    values: ValueAttributes,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Output")]
    outputs: Vec<Unknown>,
    #[serde(rename = "InitialUnknown")]
    initial_unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@dependencies")]
    dependencies: String,
}

fn typed_variable(v: &Variable) -> TypedVariable {
    let attributes = VariableAttributes {
        header: variable_header(v),
        declared_type: v.unit.map(declared_type),
        values: value_attributes(v),
    };
    match v.var_type {
        VarType::Real => TypedVariable::Float64(attributes),
        VarType::Integer => TypedVariable::Int32(attributes),
        VarType::Boolean => TypedVariable::Boolean(attributes),
    }
}

/// Value references, space-separated (FMI 3.0 refers to variables by value reference).
fn references(vrs: &[u32]) -> String {
    vrs.iter().map(u32::to_string).collect::<Vec<_>>().join(" ")
}

fn model_structure() -> ModelStructure {
    let outputs = || {
        VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Output)
    };
    ModelStructure {
        // While running, no output depends on an input at the same instant.
        outputs: outputs()
            .map(|v| Unknown {
                value_reference: v.vr,
                dependencies: String::new(),
            })
            .collect(),
        initial_unknowns: outputs()
            .map(|v| Unknown {
                value_reference: v.vr,
                dependencies: references(v.initial_depends_on),
            })
            .collect(),
    }
}

/// The FMI 3.0 variables: the independent variable, then the table.
pub fn fmi3_variables() -> impl Iterator<Item = &'static Variable> {
    std::iter::once(&INDEPENDENT).chain(VARIABLES)
}

/// The complete FMI 3.0 `modelDescription.xml` text; `generated_at` as for FMI 2.0.
pub fn model_description_xml(generated_at: &str) -> Result<String, quick_xml::SeError> {
    let description = ModelDescription {
        fmi_version: FMI3_VERSION,
        model_name: MODEL_NAME,
        instantiation_token: variables::guid().to_string(),
        provenance: provenance(generated_at),
        model_exchange: ModelExchange {
            model_identifier: MODEL_IDENTIFIER,
            common: CAPABILITIES,
            // Nothing happens between the time events.
            needs_completed_integrator_step: false,
        },
        co_simulation: CoSimulation {
            model_identifier: MODEL_IDENTIFIER,
            common: CAPABILITIES,
            can_handle_variable_communication_step_size: true,
            max_output_derivative_order: 0,
            // A step of a sampled valve has nothing to report between its instants.
            has_event_mode: false,
            provides_intermediate_update: false,
        },
        unit_definitions: unit_definitions(),
        type_definitions: TypeDefinitions {
            float64_types: variables::units()
                .into_iter()
                .map(|unit| Float64Type {
                    name: declared_type(unit),
                    unit,
                })
                .collect(),
        },
        log_categories: log_categories(),
        default_experiment: default_experiment(),
        model_variables: ModelVariables {
            variables: fmi3_variables().map(typed_variable).collect(),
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
