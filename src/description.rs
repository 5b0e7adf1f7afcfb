//! Writes `modelDescription.xml` from the variable table with serde + quick-xml.

use serde::Serialize;

use crate::variables::{
    self, Causality, FMI_VERSION, LOG_CATEGORIES, MODEL_IDENTIFIER, MODEL_NAME, Start, VARIABLES,
    VarType, Variable,
};

/// The default experiment: the ISA dynamic test's length, on the ISA communication grid.
pub const DEFAULT_STOP_TIME: f64 = 10.0;
pub const DEFAULT_STEP_SIZE: f64 = 0.01;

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

/// Who made the FMU, when and how: the root attributes both versions' descriptions carry.
#[derive(Serialize)]
pub(crate) struct Provenance {
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@author")]
    author: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@copyright")]
    copyright: &'static str,
    #[serde(rename = "@license")]
    license: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@generationDateAndTime")]
    generation_date_and_time: String,
    #[serde(rename = "@variableNamingConvention")]
    variable_naming_convention: &'static str,
}

pub(crate) fn provenance(generated_at: &str) -> Provenance {
    Provenance {
        description: DESCRIPTION,
        author: AUTHOR,
        version: env!("CARGO_PKG_VERSION"),
        copyright: COPYRIGHT,
        license: env!("CARGO_PKG_LICENSE"),
        generation_tool: format!("stiction_valve {}", env!("CARGO_PKG_VERSION")),
        generation_date_and_time: generated_at.to_string(),
        variable_naming_convention: "flat",
    }
}

/// What every variable element of either version begins with: name, value reference,
/// description, causality, variability.
#[derive(Serialize)]
pub(crate) struct VariableHeader {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
}

pub(crate) fn variable_header(v: &Variable) -> VariableHeader {
    VariableHeader {
        name: v.name,
        value_reference: v.vr,
        description: v.description,
        causality: v.causality.as_str(),
        variability: v.variability.as_str(),
    }
}

/// A variable's start, min and max as the XML writes them (integers without a point).
#[derive(Serialize)]
pub(crate) struct ValueAttributes {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
}

pub(crate) fn value_attributes(v: &Variable) -> ValueAttributes {
    let bound = |b: Option<f64>| match v.var_type {
        VarType::Integer => b.map(|x| format!("{}", x as i64)),
        _ => b.map(|x| format!("{x}")),
    };
    ValueAttributes {
        start: v.start.map(|s| match s {
            Start::Real(x) => format!("{x}"),
            Start::Integer(n) => format!("{n}"),
        }),
        min: bound(v.min),
        max: bound(v.max),
    }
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
pub(crate) struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<Unit>,
}

#[derive(Serialize)]
pub(crate) struct Unit {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "BaseUnit")]
    base_unit: BaseUnit,
}

/// The unit's relation to SI (the same element in FMI 2.0 and FMI 3.0).
#[derive(Serialize)]
pub(crate) struct BaseUnit {
    #[serde(rename = "@s", skip_serializing_if = "Option::is_none")]
    s: Option<i32>,
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none")]
    factor: Option<f64>,
}

#[derive(Serialize)]
pub(crate) struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<Category>,
}

#[derive(Serialize)]
pub(crate) struct Category {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
pub(crate) struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: f64,
    #[serde(rename = "@stopTime")]
    stop_time: f64,
    #[serde(rename = "@stepSize")]
    step_size: f64,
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

/// The parts both versions' descriptions share: units, log categories, default experiment.
pub(crate) fn unit_definitions() -> UnitDefinitions {
    UnitDefinitions {
        units: variables::units()
            .into_iter()
            .map(|name| {
                // Every unit of the table has a base unit (a test reads them back).
                let base = variables::base_unit(name).unwrap_or(variables::BaseUnit {
                    s: None,
                    factor: None,
                });
                Unit {
                    name,
                    base_unit: BaseUnit {
                        s: base.s,
                        factor: base.factor,
                    },
                }
            })
            .collect(),
    }
}

pub(crate) fn log_categories() -> LogCategories {
    LogCategories {
        categories: LOG_CATEGORIES
            .iter()
            .map(|&(name, description)| Category { name, description })
            .collect(),
    }
}

pub(crate) fn default_experiment() -> DefaultExperiment {
    DefaultExperiment {
        start_time: 0.0,
        stop_time: DEFAULT_STOP_TIME,
        step_size: DEFAULT_STEP_SIZE,
    }
}

pub const DESCRIPTION: &str = "A sticky control valve: OP (controller output) in, MV (stem \
                                position) out, with the revised binary-tree stiction model (Li \
                                et al. 2015) or an older published model";
pub const AUTHOR: &str = "The StictionValve developers";
pub const COPYRIGHT: &str = "Copyright (c) 2026 The StictionValve developers";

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
